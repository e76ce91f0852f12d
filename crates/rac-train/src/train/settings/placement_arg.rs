//! `auto|host|device`: where a part of training runs, as the `optimizer` and `replay` settings
//! choose it (`rac_agent::learner::config::Placement`).
//! - `optimizer`: the update's Adam, Polyak and lambda steps. `auto` (the default) is `host` on
//!   the CPU backends (flex, ndarray), where the fused host Adam is the faster, and `device` on
//!   the GPU backends (wgpu, cuda), where every read back to the host is a synchronization.
//! - `replay`: the replay buffer's rows (`rac_agent::replay::DeviceRows`). `auto` is `host` on every
//!   backend: on flex the device copy measured no faster (docs/benchmarks.md), and no GPU has
//!   measured it yet.

use crate::train::settings::device::DeviceArg;
use rac_agent::learner::config::Placement;
use serde::{Deserialize, Serialize};

/// The `optimizer` and `replay` settings.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum PlacementArg {
    /// The measured choice per backend (see the module).
    #[default]
    Auto,
    /// On the host.
    Host,
    /// On the backend's device.
    Device,
}

impl PlacementArg {
    /// Where the optimizer runs on backend `device`: the fused host Adam (every update read back
    /// and checked) or device tensor ops (a check every `sync_every` updates).
    pub fn optimizer(self, device: DeviceArg) -> Placement {
        match (self, device) {
            (PlacementArg::Auto, d) if d.is_cpu() => Placement::Host,
            (PlacementArg::Auto, _) => Placement::Device,
            (given, _) => given.given(),
        }
    }

    /// Where the replay buffer's minibatches are drawn: the host sample uploaded with the
    /// update's noise, or the device copy's gather.
    pub fn replay(self) -> Placement {
        match self {
            PlacementArg::Auto => Placement::Host,
            given => given.given(),
        }
    }

    fn given(self) -> Placement {
        match self {
            PlacementArg::Device => Placement::Device,
            _ => Placement::Host,
        }
    }
}

impl std::str::FromStr for PlacementArg {
    type Err = String;
    fn from_str(text: &str) -> Result<Self, String> {
        match text.trim() {
            "auto" => Ok(PlacementArg::Auto),
            "host" => Ok(PlacementArg::Host),
            "device" => Ok(PlacementArg::Device),
            t => Err(format!(
                "'{t}' is not one of auto (the measured choice per backend), host, device"
            )),
        }
    }
}

impl std::fmt::Display for PlacementArg {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            PlacementArg::Auto => "auto",
            PlacementArg::Host => "host",
            PlacementArg::Device => "device",
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn auto_is_the_measured_choice_and_the_others_are_as_given() {
        let auto = PlacementArg::Auto;
        assert_eq!(auto.optimizer(DeviceArg::Flex), Placement::Host);
        assert_eq!(auto.optimizer(DeviceArg::Ndarray), Placement::Host);
        assert_eq!(auto.optimizer(DeviceArg::Wgpu), Placement::Device);
        assert_eq!(auto.optimizer(DeviceArg::Cuda(1)), Placement::Device);
        assert_eq!(auto.replay(), Placement::Host);
        for arg in [PlacementArg::Host, PlacementArg::Device] {
            for dev in [DeviceArg::Flex, DeviceArg::Cuda(0)] {
                assert_eq!(arg.optimizer(dev).to_string(), arg.to_string());
            }
            assert_eq!(arg.replay().to_string(), arg.to_string());
        }
        for text in ["auto", "host", "device"] {
            assert_eq!(text.parse::<PlacementArg>().unwrap().to_string(), text);
        }
        let err = "gpu".parse::<PlacementArg>().unwrap_err();
        assert!(err.contains("'gpu'") && err.contains("auto"), "{err}");
    }
}
