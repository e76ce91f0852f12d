//! Adam (Kingma and Ba, 2015) as PyTorch and Burn compute it, fused into one pass over each
//! parameter on the host:
//! `m <- b1 m + (1 - b1) g`, `v <- b2 v + (1 - b2) g^2`,
//! `theta <- theta - lr * (m / (1 - b1^t)) / (sqrt(v / (1 - b2^t)) + eps)`,
//! with `t` counted per parameter (a parameter without a gradient keeps its state, as in Burn).
//! One difference, on purpose: moments below `f32::MIN_POSITIVE` (1.2e-38) are flushed to zero.
//! A weight whose gradient is exactly 0 for long (a dead ReLU unit) has its moments decay
//! geometrically into subnormal floats, and arithmetic on subnormals is ~100x slower on x86:
//! in a 90k-step Hopper run Burn's Adam spent 12.8% of the time in one scalar op (perf).
//!
//! Why not Burn's `Adam`: it runs ~10 separate tensor ops per parameter, each a full pass and an
//! allocation; at SAC sizes (~210k parameters) that was ~24% of an update on flex (perf, this
//! machine). On a CPU backend the host round-trip is a memcpy; on a GPU backend it is a
//! transfer per parameter per step (see the README's wgpu note).

use burn::module::{Module, ModuleMapper, ModuleVisitor, Param, ParamId};
use burn::optim::GradientsParams;
use burn::tensor::{Device, Int, Tensor};
use std::path::Path;

/// Adam's constants (PyTorch's defaults; `eps` from the config).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AdamConstants {
    /// First-moment decay `b1` (0.9).
    pub beta_1: f32,
    /// Second-moment decay `b2` (0.999).
    pub beta_2: f32,
    /// `eps` of the denominator.
    pub epsilon: f32,
}

impl AdamConstants {
    /// `b1 = 0.9`, `b2 = 0.999` and the given `eps`.
    pub fn new(epsilon: f64) -> Self {
        AdamConstants {
            beta_1: 0.9,
            beta_2: 0.999,
            epsilon: epsilon as f32,
        }
    }

    /// The bias corrections of step `t` folded into two numbers:
    /// `lr * m_hat / (sqrt(v_hat) + eps) = step * m / (sqrt(v) + eps')` with
    /// `step = lr sqrt(1 - b2^t) / (1 - b1^t)` and `eps' = eps sqrt(1 - b2^t)`.
    pub(crate) fn step_and_eps(&self, lr: f64, time: i64) -> (f32, f32) {
        let t = time as i32;
        let bc1 = 1.0 - (self.beta_1 as f64).powi(t);
        let bc2_sqrt = (1.0 - (self.beta_2 as f64).powi(t)).sqrt();
        (
            (lr * bc2_sqrt / bc1) as f32,
            (self.epsilon as f64 * bc2_sqrt) as f32,
        )
    }
}

/// One parameter's moments and step count.
#[derive(Debug, Clone, PartialEq)]
struct Moments {
    m: Vec<f32>,
    v: Vec<f32>,
    time: i64,
}

/// The fused Adam of one module: one `Moments` per float parameter, in visiting order.
#[derive(Debug, Clone)]
pub struct FusedAdam {
    constants: AdamConstants,
    moments: Vec<Moments>,
}

/// Collects the sizes of a module's float parameters.
struct Sizes(Vec<usize>);

impl ModuleVisitor for Sizes {
    fn visit_float<const D: usize>(&mut self, param: &Param<Tensor<D>>) {
        self.0.push(param.shape().num_elements());
    }
}

fn host(t: Tensor<1>) -> Vec<f32> {
    crate::learner::update::count_host_read();
    t.into_data()
        .convert::<f32>()
        .try_into_vec::<f32>()
        .expect("a float tensor converts to f32")
}

impl Moments {
    /// One Adam step on `w` with gradient `g` (the formula of the module doc).
    fn step(&mut self, c: AdamConstants, lr: f64, w: &mut [f32], g: &[f32]) {
        self.time += 1;
        let (step, eps) = c.step_and_eps(lr, self.time);
        let (b1, b2) = (c.beta_1, c.beta_2);
        let (a1, a2) = (1.0 - b1, 1.0 - b2);
        for (((w, &g), m), v) in w
            .iter_mut()
            .zip(g)
            .zip(self.m.iter_mut())
            .zip(self.v.iter_mut())
        {
            *m = flush(b1 * *m + a1 * g);
            *v = flush(b2 * *v + a2 * g * g);
            *w -= step * *m / (v.sqrt() + eps);
        }
    }
}

/// `x`, or 0 if it is subnormal (see the module doc).
#[inline]
fn flush(x: f32) -> f32 {
    if x.abs() < f32::MIN_POSITIVE {
        0.0
    } else {
        x
    }
}

/// Maps each float parameter that has a gradient through `step(index, w, g)` (its weights and
/// gradient, flattened, on the plain device; `index` in visiting order), keeping its id, shape
/// and autodiff state; a parameter without a gradient is left as it is. The host and the device
/// Adam both step through it.
pub(crate) struct StepMapper<F> {
    pub grads: GradientsParams,
    pub step: F,
    pub index: usize,
}

impl<F: FnMut(usize, Tensor<1>, Tensor<1>) -> Tensor<1>> ModuleMapper for StepMapper<F> {
    fn map_float<const D: usize>(&mut self, param: Param<Tensor<D>>) -> Param<Tensor<D>> {
        let (id, tensor, mapper) = param.consume();
        let index = self.index;
        self.index += 1;
        let Some(grad) = self.grads.remove::<D>(id) else {
            return Param::from_mapped_value(id, tensor, mapper);
        };
        let (autodiff, require_grad) = (tensor.is_autodiff(), tensor.is_require_grad());
        let dims = tensor.dims();
        let w = tensor.inner().reshape([-1]);
        let g = grad.inner().reshape([-1]);
        let mut updated: Tensor<D> = (self.step)(index, w, g).reshape(dims);
        if autodiff {
            updated = Tensor::from_inner(updated);
        }
        if require_grad {
            updated = updated.require_grad();
        }
        Param::from_mapped_value(id, updated, mapper)
    }
}

/// The moments as a module, to be written and read as a burnpack file (the same file for the
/// host and the device Adam, so that a checkpoint moves between them).
#[derive(Module, Debug)]
pub(crate) struct MomentsRecord {
    pub m: Vec<Param<Tensor<1>>>,
    pub v: Vec<Param<Tensor<1>>>,
    pub time: Param<Tensor<1, Int>>,
}

impl MomentsRecord {
    /// A record of these moments (flattened) and step counts, on `device`.
    pub fn new(m: Vec<Tensor<1>>, v: Vec<Tensor<1>>, times: &[i64], device: &Device) -> Self {
        MomentsRecord {
            m: m.into_iter().map(Param::from_tensor).collect(),
            v: v.into_iter().map(Param::from_tensor).collect(),
            time: Param::initialized(ParamId::new(), Tensor::<1, Int>::from_ints(times, device)),
        }
    }

    /// Each parameter's `(m, v, time)`, in order (none if the step counts cannot be read).
    pub fn into_parts(self) -> Vec<(Tensor<1>, Tensor<1>, i64)> {
        let times: Vec<i64> = self
            .time
            .val()
            .into_data()
            .convert::<i64>()
            .try_into_vec()
            .unwrap_or_default();
        let moments = self.m.into_iter().zip(self.v);
        moments
            .zip(times)
            .map(|((m, v), time)| (m.val(), v.val(), time))
            .collect()
    }
}

impl FusedAdam {
    /// Zero moments for every float parameter of `module`.
    pub fn new<M: Module>(module: &M, constants: AdamConstants) -> Self {
        let mut sizes = Sizes(Vec::new());
        module.visit(&mut sizes);
        let moments = sizes
            .0
            .into_iter()
            .map(|n| Moments {
                m: vec![0.0; n],
                v: vec![0.0; n],
                time: 0,
            })
            .collect();
        FusedAdam { constants, moments }
    }

    /// Steps done on the first parameter (all parameters get gradients in RAC's losses).
    pub fn time(&self) -> i64 {
        self.moments.first().map_or(0, |m| m.time)
    }

    /// Returns `module` after one Adam step with learning rate `lr` along `grads`. `module` must
    /// be the one this optimizer was built for (same parameters in the same order).
    pub fn step<M: Module>(&mut self, lr: f64, module: M, grads: GradientsParams) -> M {
        let (constants, moments) = (self.constants, &mut self.moments);
        module.map(&mut StepMapper {
            grads,
            index: 0,
            step: |i: usize, w: Tensor<1>, g: Tensor<1>| {
                let device = w.device();
                let (mut w, g) = (host(w), host(g));
                moments[i].step(constants, lr, &mut w, &g);
                crate::learner::update::upload(&w, &device)
            },
        })
    }

    fn record(&self, device: &Device) -> MomentsRecord {
        let tensors = |f: fn(&Moments) -> &Vec<f32>| {
            let t = |s: &Moments| Tensor::<1>::from_floats(f(s).as_slice(), device);
            self.moments.iter().map(t).collect()
        };
        let times: Vec<i64> = self.moments.iter().map(|m| m.time).collect();
        MomentsRecord::new(tensors(|s| &s.m), tensors(|s| &s.v), &times, device)
    }

    /// Writes the moments to `dir/name.bpk`.
    pub fn save(
        &self,
        dir: &Path,
        name: &str,
    ) -> Result<(), crate::learner::checkpoint::CheckpointError> {
        crate::learner::checkpoint::save_module(&self.record(&Device::flex()), dir, name)
    }

    /// Loads what [`Self::save`] wrote (for the same module architecture).
    pub fn load(
        &mut self,
        dir: &Path,
        name: &str,
    ) -> Result<(), crate::learner::checkpoint::CheckpointError> {
        let record =
            crate::learner::checkpoint::load_module(self.record(&Device::flex()), dir, name)?;
        self.set_parts(record.into_parts());
        Ok(())
    }

    /// Each parameter's `(m, v, time)`, flattened, in visiting order (on the flex device).
    pub(crate) fn parts(&self) -> Vec<(Tensor<1>, Tensor<1>, i64)> {
        self.record(&Device::flex()).into_parts()
    }

    /// Replaces the moments with `parts` (as [`Self::parts`] gives them, of the same sizes).
    pub(crate) fn set_parts(&mut self, parts: Vec<(Tensor<1>, Tensor<1>, i64)>) {
        for (i, (m, v, time)) in parts.into_iter().enumerate() {
            let (m, v) = (host(m), host(v));
            self.moments[i] = Moments { m, v, time };
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn moments_of_a_zero_gradient_reach_zero_without_passing_through_subnormals() {
        let c = AdamConstants::new(1e-8);
        let mut s = Moments {
            m: vec![1.0],
            v: vec![1.0],
            time: 0,
        };
        let mut w = [0.5f32];
        let normal_or_zero = |x: f32| x == 0.0 || x.abs() >= f32::MIN_POSITIVE;
        // m decays by 0.9 per step (subnormal after ~840 steps), v by 0.999 (~88k steps).
        for step in 0..100_000 {
            s.step(c, 1e-3, &mut w, &[0.0]);
            assert!(
                normal_or_zero(s.m[0]) && normal_or_zero(s.v[0]),
                "step {step}: m {:e}, v {:e}",
                s.m[0],
                s.v[0]
            );
        }
        assert_eq!((s.m[0], s.v[0]), (0.0, 0.0));
        assert!(w[0].is_finite());
    }
}
