//! `--device flex|ndarray|wgpu|cuda[:N]`: the Burn backend, picked at run time. `flex` (the CPU
//! backend, fastest here) is always built; `ndarray`, `wgpu` and `cuda` need the cargo features
//! of the same name (`cargo run -p rac-train --features cuda -- ...`), because building them is
//! slow. A GPU backend that cannot start (no GPU, no driver) is a one-line error, not a panic.

use anyhow::{bail, Result};
use burn::tensor::Device;
use serde::{Deserialize, Serialize};

/// The Burn backend of `--device`.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(into = "String", try_from = "String")]
pub enum DeviceArg {
    /// burn-flex on the CPU (the default).
    #[default]
    Flex,
    /// burn-ndarray on the CPU (deprecated in Burn 0.22; feature `ndarray`).
    Ndarray,
    /// The default wgpu adapter, e.g. a GPU through Vulkan (feature `wgpu`).
    Wgpu,
    /// NVIDIA GPU number `.0` through CUDA (feature `cuda`; `cuda` is `cuda:0`).
    Cuda(usize),
}

impl std::str::FromStr for DeviceArg {
    type Err = String;
    fn from_str(text: &str) -> Result<Self, String> {
        match text.trim() {
            "flex" => Ok(DeviceArg::Flex),
            "ndarray" => Ok(DeviceArg::Ndarray),
            "wgpu" => Ok(DeviceArg::Wgpu),
            "cuda" => Ok(DeviceArg::Cuda(0)),
            t => match t.strip_prefix("cuda:").map(str::parse::<usize>) {
                Some(Ok(n)) => Ok(DeviceArg::Cuda(n)),
                _ => Err(format!(
                    "device '{t}' is not one of flex, ndarray, wgpu, cuda, cuda:N"
                )),
            },
        }
    }
}

impl std::fmt::Display for DeviceArg {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            DeviceArg::Flex => f.write_str("flex"),
            DeviceArg::Ndarray => f.write_str("ndarray"),
            DeviceArg::Wgpu => f.write_str("wgpu"),
            DeviceArg::Cuda(0) => f.write_str("cuda"),
            DeviceArg::Cuda(n) => write!(f, "cuda:{n}"),
        }
    }
}

impl From<DeviceArg> for String {
    fn from(d: DeviceArg) -> String {
        d.to_string()
    }
}

impl TryFrom<String> for DeviceArg {
    type Error = String;
    fn try_from(s: String) -> Result<Self, String> {
        s.parse()
    }
}

impl DeviceArg {
    /// True for the CPU backends (flex, ndarray), whose device memory is this machine's.
    pub fn is_cpu(self) -> bool {
        matches!(self, DeviceArg::Flex | DeviceArg::Ndarray)
    }

    /// The plain (non-autodiff) device; a backend this binary was built without, or a GPU that
    /// does not start, is an error that says what is missing.
    pub fn device(self) -> Result<Device> {
        match self {
            DeviceArg::Flex => Ok(Device::flex()),
            DeviceArg::Ndarray => ndarray(),
            DeviceArg::Wgpu => wgpu(),
            DeviceArg::Cuda(n) => cuda(n),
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

/// wgpu pinned to Vulkan: without a Vulkan driver wgpu's automatic choice falls back to
/// OpenGL ES, whose first update panics in a wgpu thread and hangs the process (SIGTERM
/// included); pinned, a machine without one gets an error before any tensor exists.
#[cfg(feature = "wgpu")]
fn wgpu() -> Result<Device> {
    const NEEDS: &str = "a GPU and its Vulkan driver (on a CPU-only machine, Mesa's lavapipe: apt-get install mesa-vulkan-drivers)";
    let dev = Device::wgpu_options()
        .graphics_api(burn::tensor::wgpu::WgpuBackend::Vulkan)
        .init()
        .map_err(|e| {
            let e = e.to_string();
            let first = e.lines().next().unwrap_or("").trim().to_string();
            anyhow::anyhow!("--device wgpu does not start here (no Vulkan adapter: {first}): it needs {NEEDS}; use --device flex on this machine")
        })?;
    started("wgpu", NEEDS, move || dev.clone())
}

#[cfg(not(feature = "wgpu"))]
fn wgpu() -> Result<Device> {
    bail!("--device wgpu: this rac-train was built without the wgpu backend; rebuild with `cargo run -p rac-train --features wgpu -- ...` (a GPU and its Vulkan driver are needed at run time)")
}

#[cfg(feature = "cuda")]
fn cuda(n: usize) -> Result<Device> {
    started(
        &format!("cuda:{n}"),
        "an NVIDIA GPU with its driver (libcuda) and NVRTC (libnvrtc)",
        || Device::cuda(n),
    )
}

#[cfg(not(feature = "cuda"))]
fn cuda(n: usize) -> Result<Device> {
    bail!("--device cuda:{n}: this rac-train was built without the CUDA backend; rebuild with `cargo run -p rac-train --features cuda -- ...` (an NVIDIA GPU, its driver and NVRTC are needed at run time)")
}

/// The device `make` gives, once a first tensor op on it has run; a backend that panics while
/// starting (no GPU, no driver: the GPU runtimes load their libraries at first use) is an error
/// naming `what` is needed, with the panic message, and no panic output.
#[cfg(any(feature = "wgpu", feature = "cuda"))]
fn started(
    name: &str,
    what: &str,
    make: impl Fn() -> Device + std::panic::RefUnwindSafe,
) -> Result<Device> {
    let hook = std::panic::take_hook();
    std::panic::set_hook(Box::new(|_| {}));
    let probe = std::panic::catch_unwind(|| {
        let dev = make();
        let sum = burn::tensor::Tensor::<1>::ones([4], &dev)
            .sum()
            .into_scalar::<f32>();
        (dev, sum)
    });
    std::panic::set_hook(hook);
    match probe {
        Ok((dev, sum)) if sum == 4.0 => Ok(dev),
        Ok((_, sum)) => bail!("--device {name}: a first sum of four ones gave {sum}, not 4"),
        Err(panic) => {
            let msg = panic
                .downcast_ref::<String>()
                .cloned()
                .or_else(|| panic.downcast_ref::<&str>().map(|s| s.to_string()))
                .unwrap_or_default();
            let first = msg.lines().next().unwrap_or("").trim();
            bail!("--device {name} does not start here ({first}): it needs {what}; use --device flex on this machine")
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn devices_parse_print_and_survive_json() {
        for (text, d) in [
            ("flex", DeviceArg::Flex),
            ("wgpu", DeviceArg::Wgpu),
            ("cuda", DeviceArg::Cuda(0)),
            ("cuda:3", DeviceArg::Cuda(3)),
        ] {
            assert_eq!(text.parse::<DeviceArg>().unwrap(), d);
            let json = serde_json::to_string(&d).unwrap();
            assert_eq!(json, format!("\"{text}\""));
            assert_eq!(serde_json::from_str::<DeviceArg>(&json).unwrap(), d);
        }
        assert!("cuda:x"
            .parse::<DeviceArg>()
            .unwrap_err()
            .contains("cuda:N"));
        assert!("tpu".parse::<DeviceArg>().is_err());
    }

    #[cfg(not(feature = "cuda"))]
    #[test]
    fn cuda_without_the_feature_says_how_to_rebuild() {
        let msg = format!("{:#}", DeviceArg::Cuda(0).device().unwrap_err());
        assert!(msg.contains("--features cuda"), "{msg}");
    }
}
