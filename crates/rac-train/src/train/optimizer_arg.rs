//! `--optimizer auto|host|device`: where the update's Adam, Polyak and lambda steps run
//! (`rac_agent::config::Placement`). `auto` (the default) is `host` on the CPU backends (flex,
//! ndarray), where the fused host Adam is the faster, and `device` on the GPU backends (wgpu,
//! cuda), where every read back to the host is a synchronization.

use super::device::DeviceArg;
use rac_agent::config::Placement;
use serde::{Deserialize, Serialize};

/// The `optimizer` setting.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum OptimizerArg {
    /// `host` on CPU backends, `device` on GPU backends.
    #[default]
    Auto,
    /// The fused host Adam; every update read back and checked.
    Host,
    /// Device tensor ops; a check every `sync_every` updates.
    Device,
}

impl OptimizerArg {
    /// The placement on backend `device`.
    pub fn placement(self, device: DeviceArg) -> Placement {
        match (self, device) {
            (OptimizerArg::Host, _) => Placement::Host,
            (OptimizerArg::Device, _) => Placement::Device,
            (OptimizerArg::Auto, DeviceArg::Flex | DeviceArg::Ndarray) => Placement::Host,
            (OptimizerArg::Auto, DeviceArg::Wgpu | DeviceArg::Cuda(_)) => Placement::Device,
        }
    }
}

impl std::str::FromStr for OptimizerArg {
    type Err = String;
    fn from_str(text: &str) -> Result<Self, String> {
        match text.trim() {
            "auto" => Ok(OptimizerArg::Auto),
            "host" => Ok(OptimizerArg::Host),
            "device" => Ok(OptimizerArg::Device),
            t => Err(format!(
                "optimizer '{t}' is not one of auto (host on CPU backends, device on GPUs), host, device"
            )),
        }
    }
}

impl std::fmt::Display for OptimizerArg {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            OptimizerArg::Auto => "auto",
            OptimizerArg::Host => "host",
            OptimizerArg::Device => "device",
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn auto_is_host_on_cpu_backends_and_device_on_gpus() {
        let auto = OptimizerArg::Auto;
        assert_eq!(auto.placement(DeviceArg::Flex), Placement::Host);
        assert_eq!(auto.placement(DeviceArg::Ndarray), Placement::Host);
        assert_eq!(auto.placement(DeviceArg::Wgpu), Placement::Device);
        assert_eq!(auto.placement(DeviceArg::Cuda(1)), Placement::Device);
        for arg in [OptimizerArg::Host, OptimizerArg::Device] {
            for dev in [DeviceArg::Flex, DeviceArg::Cuda(0)] {
                assert_eq!(arg.placement(dev).to_string(), arg.to_string());
            }
        }
        for text in ["auto", "host", "device"] {
            assert_eq!(text.parse::<OptimizerArg>().unwrap().to_string(), text);
        }
        let err = "gpu".parse::<OptimizerArg>().unwrap_err();
        assert!(err.contains("'gpu'") && err.contains("auto"), "{err}");
    }
}
