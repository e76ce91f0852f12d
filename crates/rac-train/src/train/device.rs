//! `--device flex|ndarray|wgpu`: the Burn backend, picked at run time. `flex` (the CPU backend,
//! fastest here) is always built; `ndarray` and `wgpu` need the cargo features of the same name
//! (`cargo run -p rac-train --features wgpu -- ...`), because building them is slow.

use anyhow::{bail, Result};
use burn::tensor::Device;
use serde::{Deserialize, Serialize};

/// The Burn backend of `--device`.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "lowercase")]
pub enum DeviceArg {
    /// burn-flex on the CPU (the default).
    #[default]
    Flex,
    /// burn-ndarray on the CPU (deprecated in Burn 0.22; feature `ndarray`).
    Ndarray,
    /// The default wgpu adapter, e.g. a GPU through Vulkan (feature `wgpu`).
    Wgpu,
}

impl DeviceArg {
    /// The plain (non-autodiff) device; a backend this binary was built without is an error that
    /// says how to rebuild.
    pub fn device(self) -> Result<Device> {
        match self {
            DeviceArg::Flex => Ok(Device::flex()),
            DeviceArg::Ndarray => ndarray(),
            DeviceArg::Wgpu => wgpu(),
        }
    }
}

#[cfg(feature = "ndarray")]
fn ndarray() -> Result<Device> {
    #[allow(deprecated)]
    Ok(Device::ndarray())
}

#[cfg(not(feature = "ndarray"))]
fn ndarray() -> Result<Device> {
    bail!("--device ndarray: this rac-train was built without the ndarray backend; rebuild with `cargo run -p rac-train --features ndarray -- ...` (or use --device flex)")
}

#[cfg(feature = "wgpu")]
fn wgpu() -> Result<Device> {
    Ok(Device::wgpu(Default::default()))
}

#[cfg(not(feature = "wgpu"))]
fn wgpu() -> Result<Device> {
    bail!("--device wgpu: this rac-train was built without the wgpu backend; rebuild with `cargo run -p rac-train --features wgpu -- ...` (a GPU and its Vulkan driver are needed at run time)")
}
