//! The learners' Adam, where [`Placement`] puts it: fused on the host ([`FusedAdam`]) or as
//! device tensor ops ([`DeviceAdam`]). Both do the same arithmetic and write the same
//! checkpoint file, so a run can move between them.

use crate::learner::checkpoint::CheckpointError;
use crate::learner::config::Placement;
use crate::optim::adam::{AdamConstants, FusedAdam};
use crate::optim::adam_device::DeviceAdam;
use burn::module::Module;
use burn::optim::GradientsParams;
use burn::tensor::Device;
use std::path::Path;

/// Adam on the host or on the device.
#[derive(Debug, Clone)]
pub enum Optimizer {
    /// One fused host pass per parameter (`crate::optim::adam`).
    Host(FusedAdam),
    /// Device tensor ops (`crate::optim::adam_device`).
    Device(DeviceAdam),
}

impl Optimizer {
    /// Zero moments for every float parameter of `module` (on `device`), placed as `placement`
    /// says.
    pub fn new<M: Module>(
        module: &M,
        constants: AdamConstants,
        placement: Placement,
        device: &Device,
    ) -> Self {
        match placement {
            Placement::Host => Optimizer::Host(FusedAdam::new(module, constants)),
            Placement::Device => Optimizer::Device(DeviceAdam::new(module, constants, device)),
        }
    }

    /// Returns `module` after one Adam step with learning rate `lr` along `grads`.
    pub fn step<M: Module>(&mut self, lr: f64, module: M, grads: GradientsParams) -> M {
        match self {
            Optimizer::Host(adam) => adam.step(lr, module, grads),
            Optimizer::Device(adam) => adam.step(lr, module, grads),
        }
    }

    /// Steps done on the first parameter.
    pub fn time(&self) -> i64 {
        match self {
            Optimizer::Host(adam) => adam.time(),
            Optimizer::Device(adam) => adam.time(),
        }
    }

    /// Writes the moments to `dir/name.bpk`.
    pub fn save(&self, dir: &Path, name: &str) -> Result<(), CheckpointError> {
        match self {
            Optimizer::Host(adam) => adam.save(dir, name),
            Optimizer::Device(adam) => adam.save(dir, name),
        }
    }

    /// Loads what either placement's `save` wrote.
    pub fn load(&mut self, dir: &Path, name: &str) -> Result<(), CheckpointError> {
        match self {
            Optimizer::Host(adam) => adam.load(dir, name),
            Optimizer::Device(adam) => adam.load(dir, name),
        }
    }
}
