//! The regularization coefficient lambda: fixed, as in the paper, or learned (`--lambda auto`)
//! so that the policy's expected regularizer `H_phi(pi) = E[phi(pi(a|s))]` tracks a target,
//! SAC's automatic temperature generalized to any phi:
//! `J(lambda) = lambda (H_phi - target)` with `H_phi` measured on the batch (a constant), so
//! lambda grows when the policy's `H_phi` falls below the target and shrinks above it. For
//! shannon `H_phi` is the entropy and this is SAC's rule exactly.
//!
//! Targets (documented choices, see [`continuous_target`] and [`discrete_target`]):
//! continuous actions use `E[phi(p(a))]` under the Gaussian `N(0, s^2 I)` whose differential
//! entropy is `-dim(A)` (SAC's target entropy), so shannon gets `-dim(A)`; discrete actions use
//! `kappa * phi(1/|A|)`, a fraction of the largest possible `H_phi` (uniform policy; the proof
//! of Theorem 4), which is `kappa * log|A|` for shannon.

use crate::adam::{AdamConstants, FusedAdam};
use crate::continuous::scalar;
use burn::module::{Module, Param};
use burn::optim::GradientsParams;
use burn::tensor::{Device, Tensor};
use rac_core::Regularizer;
use serde::{Deserialize, Serialize};

/// `log lambda`, the learned parameter (positivity by construction).
#[derive(Module, Debug)]
pub struct LogLambda {
    value: Param<Tensor<1>>,
}

/// How lambda is set.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum LambdaSetting {
    Fixed(f64),
    /// Learned from `init` towards keeping `H_phi` at `target`.
    Auto {
        init: f64,
        target: f64,
    },
}

impl From<f64> for LambdaSetting {
    fn from(lambda: f64) -> Self {
        LambdaSetting::Fixed(lambda)
    }
}

/// Lambda and, when learned, its parameter and optimizer.
pub struct Temperature {
    learned: Option<(LogLambda, FusedAdam, f64)>,
    value: f64,
}

impl Temperature {
    pub fn new(setting: LambdaSetting, device: &Device) -> Self {
        match setting {
            LambdaSetting::Fixed(lambda) => Temperature {
                learned: None,
                value: lambda,
            },
            LambdaSetting::Auto { init, target } => {
                let value = Param::from_tensor(Tensor::from_floats([init.ln() as f32], device));
                let log_lambda = LogLambda { value };
                // SAC's temperature Adam: PyTorch's defaults (eps 1e-8).
                let opt = FusedAdam::new(&log_lambda, AdamConstants::new(1e-8));
                Temperature {
                    learned: Some((log_lambda, opt, target)),
                    value: init,
                }
            }
        }
    }

    /// Writes `dir/temperature.json` (lambda and target) and, if learned, `log_lambda.bpk` and
    /// `lambda_opt.bpk`.
    pub fn save(&self, dir: &std::path::Path) -> Result<(), crate::checkpoint::CheckpointError> {
        let path = dir.join("temperature.json");
        let text = format!(
            "{{\"lambda\": {:?}, \"target\": {:?}}}\n",
            self.value,
            self.target()
        );
        std::fs::write(&path, text).map_err(|e| crate::checkpoint::CheckpointError {
            path: path.display().to_string(),
            reason: e.to_string(),
        })?;
        if let Some((param, opt, _)) = &self.learned {
            crate::checkpoint::save_module(param, dir, "log_lambda")?;
            opt.save(dir, "lambda_opt")?;
        }
        Ok(())
    }

    /// Loads what [`Self::save`] wrote; a fixed lambda stays as configured.
    pub fn load(
        mut self,
        dir: &std::path::Path,
    ) -> Result<Self, crate::checkpoint::CheckpointError> {
        if let Some((param, opt, target)) = self.learned.take() {
            let param = crate::checkpoint::load_module(param, dir, "log_lambda")?;
            let mut opt = opt;
            opt.load(dir, "lambda_opt")?;
            self.value = finite_or(scalar(param.value.val().exp()), self.value);
            self.learned = Some((param, opt, target));
        }
        Ok(self)
    }

    /// The current lambda.
    pub fn value(&self) -> f64 {
        self.value
    }

    /// The target of `H_phi`, if lambda is learned.
    pub fn target(&self) -> Option<f64> {
        self.learned.as_ref().map(|(_, _, t)| *t)
    }

    /// One Adam step on `J(lambda) = lambda (h_phi - target)`; a no-op for a fixed lambda.
    pub fn update(&mut self, h_phi: f64, lr: f64) {
        let Some((param, opt, target)) = self.learned.as_mut() else {
            return;
        };
        let lambda = param.value.val().exp(); // [1]
        let loss = lambda.mul_scalar(h_phi - *target).sum();
        let grads = GradientsParams::from_grads(loss.backward(), &*param);
        let updated = opt.step(lr, param.clone(), grads);
        self.value = finite_or(scalar(updated.value.val().exp()), self.value);
        *param = updated;
    }
}

/// The continuous target: `E[phi(p(a))]` for `a ~ N(0, s^2 I_d)`, `s = exp(-1) / sqrt(2 pi e)`
/// (differential entropy `-d`, SAC's target), by Monte Carlo with a fixed seed (8192 samples)
/// through the same tensor face the losses use (so saturation, e.g. of the exp family at huge
/// densities, is the same). Shannon gives `-d` up to Monte-Carlo error.
pub fn continuous_target(reg: &dyn Regularizer, act_dim: usize) -> f64 {
    use rand::{Rng, SeedableRng};
    use rand_distr::StandardNormal;
    let s = (-1.0f64).exp() / (2.0 * std::f64::consts::PI * std::f64::consts::E).sqrt();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(0);
    let n = 8192;
    let log_p: Vec<f32> = (0..n)
        .map(|_| {
            (0..act_dim)
                .map(|_| {
                    let z: f64 = rng.sample(StandardNormal);
                    -0.5 * z * z - s.ln() - 0.5 * (2.0 * std::f64::consts::PI).ln()
                })
                .sum::<f64>() as f32
        })
        .collect();
    let dev = Device::flex();
    let phi = reg.phi_from_log_prob(Tensor::from_floats(log_p.as_slice(), &dev));
    scalar(phi.mean())
}

/// `value` unless it is NaN (a value that cannot be read back), else `fallback`.
fn finite_or(value: f64, fallback: f64) -> f64 {
    if value.is_nan() {
        fallback
    } else {
        value
    }
}

/// The discrete target `kappa * phi(1/|A|)`: a fraction of the largest `H_phi` (the uniform
/// policy's).
pub fn discrete_target(reg: &dyn Regularizer, n_actions: usize, kappa: f64) -> f64 {
    kappa * reg.phi_uniform(n_actions)
}
