//! Adam as device tensor ops: the arithmetic of the host [`crate::optim::adam::FusedAdam`], operation
//! for operation (`m <- b1 m + (1 - b1) g`, `v <- b2 v + ((1 - b2) g) g`, moments below
//! `f32::MIN_POSITIVE` flushed to zero, `theta <- theta - (step m) / (sqrt(v) + eps')` with the
//! bias corrections folded into `step` and `eps'`, [`crate::optim::adam::AdamConstants`]), on
//! tensors that stay where the parameters are. Nothing is read back to the host: the step
//! counts live on the host and the moments on the device. On flex it gives the host Adam's
//! numbers bit for bit (tested); on a GPU it saves the two transfers per parameter per step
//! that the host Adam makes.

use crate::optim::adam::{AdamConstants, MomentsRecord, StepMapper};
use burn::module::{Module, ModuleVisitor, Param};
use burn::optim::GradientsParams;
use burn::tensor::{Device, Tensor};
use std::path::Path;

/// One parameter's moments (flattened, on the parameter's device) and step count.
#[derive(Debug, Clone)]
struct Moments {
    m: Tensor<1>,
    v: Tensor<1>,
    time: i64,
}

/// The device Adam of one module: one `Moments` per float parameter, in visiting order.
#[derive(Debug, Clone)]
pub struct DeviceAdam {
    constants: AdamConstants,
    moments: Vec<Moments>,
    device: Device,
}

/// Zero moments shaped like each float parameter, on its (plain) device.
struct Zeros(Vec<Moments>);

impl ModuleVisitor for Zeros {
    fn visit_float<const D: usize>(&mut self, param: &Param<Tensor<D>>) {
        let n = param.shape().num_elements();
        let device = param.val().inner().device();
        self.0.push(Moments {
            m: Tensor::zeros([n], &device),
            v: Tensor::zeros([n], &device),
            time: 0,
        });
    }
}

/// `x`, with the entries of magnitude below `f32::MIN_POSITIVE` set to 0 (see `crate::optim::adam`).
fn flush(x: Tensor<1>) -> Tensor<1> {
    let tiny = x.clone().abs().lower_elem(f32::MIN_POSITIVE);
    x.mask_fill(tiny, 0.0)
}

impl Moments {
    /// One Adam step of `w` along `g` (both flattened); returns the new `w`.
    fn step(&mut self, c: AdamConstants, lr: f64, w: Tensor<1>, g: Tensor<1>) -> Tensor<1> {
        self.time += 1;
        let (step, eps) = c.step_and_eps(lr, self.time);
        let (a1, a2) = (1.0 - c.beta_1, 1.0 - c.beta_2);
        self.m = flush(self.m.clone().mul_scalar(c.beta_1) + g.clone().mul_scalar(a1));
        self.v = flush(self.v.clone().mul_scalar(c.beta_2) + g.clone().mul_scalar(a2) * g);
        w - self.m.clone().mul_scalar(step) / self.v.clone().sqrt().add_scalar(eps)
    }
}

impl DeviceAdam {
    /// Zero moments for every float parameter of `module`, where its parameters are.
    pub fn new<M: Module>(module: &M, constants: AdamConstants, device: &Device) -> Self {
        let mut zeros = Zeros(Vec::new());
        module.visit(&mut zeros);
        DeviceAdam {
            constants,
            moments: zeros.0,
            device: device.clone().inner(),
        }
    }

    /// Steps done on the first parameter.
    pub fn time(&self) -> i64 {
        self.moments.first().map_or(0, |m| m.time)
    }

    /// Returns `module` after one Adam step with learning rate `lr` along `grads` (the module
    /// this optimizer was built for).
    pub fn step<M: Module>(&mut self, lr: f64, module: M, grads: GradientsParams) -> M {
        let (constants, moments) = (self.constants, &mut self.moments);
        module.map(&mut StepMapper {
            grads,
            index: 0,
            step: |i: usize, w: Tensor<1>, g: Tensor<1>| moments[i].step(constants, lr, w, g),
        })
    }

    fn record(&self) -> MomentsRecord {
        let times: Vec<i64> = self.moments.iter().map(|m| m.time).collect();
        MomentsRecord::new(
            self.moments.iter().map(|s| s.m.clone()).collect(),
            self.moments.iter().map(|s| s.v.clone()).collect(),
            &times,
            &self.device,
        )
    }

    /// Writes the moments to `dir/name.bpk` (the host Adam's format).
    pub fn save(
        &self,
        dir: &Path,
        name: &str,
    ) -> Result<(), crate::learner::checkpoint::CheckpointError> {
        crate::learner::checkpoint::save_module(&self.record(), dir, name)
    }

    /// Loads what [`Self::save`] or the host Adam's `save` wrote.
    pub fn load(
        &mut self,
        dir: &Path,
        name: &str,
    ) -> Result<(), crate::learner::checkpoint::CheckpointError> {
        let record = crate::learner::checkpoint::load_module(self.record(), dir, name)?;
        self.set_parts(record.into_parts());
        Ok(())
    }

    /// Each parameter's `(m, v, time)`, flattened, in visiting order (on this optimizer's
    /// device).
    pub(crate) fn parts(&self) -> Vec<(Tensor<1>, Tensor<1>, i64)> {
        self.record().into_parts()
    }

    /// Replaces the moments with `parts` (as [`Self::parts`] gives them, of the same sizes),
    /// moved to this optimizer's device.
    pub(crate) fn set_parts(&mut self, parts: Vec<(Tensor<1>, Tensor<1>, i64)>) {
        for (i, (m, v, time)) in parts.into_iter().enumerate() {
            let (m, v) = (m.to_device(&self.device), v.to_device(&self.device));
            self.moments[i] = Moments { m, v, time };
        }
    }
}
