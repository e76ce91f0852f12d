//! The learners' Adam, where [`Placement`] puts it: fused on the host ([`FusedAdam`]) or as
//! device tensor ops ([`DeviceAdam`]). Both do the same arithmetic and write the same
//! checkpoint file, so a run can move between them.

use crate::learner::checkpoint::CheckpointError;
use crate::learner::config::Placement;
use crate::optim::adam::{AdamConstants, FusedAdam};
use crate::optim::adam_device::DeviceAdam;
use burn::module::Module;
use burn::optim::GradientsParams;
use burn::tensor::{Device, Tensor};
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

    /// Each parameter's `(m, v, time)`, flattened, in visiting order.
    fn parts(&self) -> Vec<(Tensor<1>, Tensor<1>, i64)> {
        match self {
            Optimizer::Host(adam) => adam.parts(),
            Optimizer::Device(adam) => adam.parts(),
        }
    }

    fn set_parts(&mut self, parts: Vec<(Tensor<1>, Tensor<1>, i64)>) {
        match self {
            Optimizer::Host(adam) => adam.set_parts(parts),
            Optimizer::Device(adam) => adam.set_parts(parts),
        }
    }

    /// The optimizer of a stack of modules (`stacked`, whose every parameter is the members'
    /// parameters stacked along a new first axis, as `crate::nets::stacked` builds them) from
    /// the members' optimizers, in member order: each parameter's moments are the members'
    /// moments concatenated. Adam is elementwise, so the stack steps each member as its own
    /// optimizer would. `None` where the members' step counts differ.
    pub fn stack<M: Module>(
        stacked: &M,
        members: &[&Optimizer],
        constants: AdamConstants,
        placement: Placement,
        device: &Device,
    ) -> Option<Self> {
        let parts: Vec<_> = members.iter().map(|m| m.parts()).collect();
        let first = parts.first()?;
        let mut joined = Vec::with_capacity(first.len());
        for i in 0..first.len() {
            let time = first[i].2;
            if parts.iter().any(|p| p[i].2 != time) {
                return None;
            }
            let cat = |f: fn(&(Tensor<1>, Tensor<1>, i64)) -> &Tensor<1>| {
                Tensor::cat(parts.iter().map(|p| f(&p[i]).clone()).collect(), 0)
            };
            joined.push((cat(|p| &p.0), cat(|p| &p.1), time));
        }
        let mut opt = Optimizer::new(stacked, constants, placement, device);
        opt.set_parts(joined);
        Some(opt)
    }

    /// Member `k`'s optimizer, of `count` stacked by [`Self::stack`], for `member` (member
    /// `k`'s module as the stack cuts it out).
    pub fn member<M: Module>(
        &self,
        k: usize,
        count: usize,
        member: &M,
        constants: AdamConstants,
        placement: Placement,
        device: &Device,
    ) -> Self {
        let cut = |t: Tensor<1>| {
            let n = t.dims()[0] / count;
            t.narrow(0, k * n, n)
        };
        let parts = self
            .parts()
            .into_iter()
            .map(|(m, v, time)| (cut(m), cut(v), time))
            .collect();
        let mut opt = Optimizer::new(member, constants, placement, device);
        opt.set_parts(parts);
        opt
    }

    /// Loads what either placement's `save` wrote.
    pub fn load(&mut self, dir: &Path, name: &str) -> Result<(), CheckpointError> {
        match self {
            Optimizer::Host(adam) => adam.load(dir, name),
            Optimizer::Device(adam) => adam.load(dir, name),
        }
    }
}
