//! The regularization coefficient lambda: fixed, as in the paper, or learned (`--lambda auto`)
//! so that the policy's expected regularizer `H_phi(pi) = E[phi(pi(a|s))]` tracks a target,
//! SAC's automatic temperature generalized to any phi:
//! `J(lambda) = lambda (H_phi - target)` with `H_phi` measured on the batch (a constant), so
//! lambda grows when the policy's `H_phi` falls below the target and shrinks above it. For
//! shannon `H_phi` is the entropy and this is SAC's rule exactly.
//!
//! Targets (documented choices, see [`continuous_target`] and [`discrete_target`]):
//! continuous actions use `E[phi~(p(a))]` on the continuous face `phi~` (the paper's `phi`
//! extended beyond density 1, `rac_core::regularizer::density`) under the Gaussian
//! `N(0, s^2 I)` whose differential entropy is `-dim(A)` (SAC's target entropy), so shannon
//! gets exactly `-dim(A)`; discrete actions use
//! `kappa * phi(1/|A|)`, a fraction of the largest possible `H_phi` (uniform policy; the proof
//! of Theorem 4), which is `kappa * log|A|` for shannon.

use crate::learner::config::Placement;
use crate::learner::losses::Lambda;
use crate::learner::update::scalar;
use crate::optim::adam::AdamConstants;
use crate::optim::optimizer::Optimizer;
use burn::module::{Module, Param};
use burn::optim::GradientsParams;
use burn::tensor::{Device, Tensor};
use rac_core::{DensityPhi, Regularizer};
use serde::{Deserialize, Serialize};

/// `log lambda`, the learned parameter (positivity by construction).
#[derive(Module, Debug)]
pub struct LogLambda {
    value: Param<Tensor<1>>,
}

/// How lambda is set.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum LambdaSetting {
    /// A fixed lambda (as in the paper).
    Fixed(f64),
    /// Learned from `init` towards keeping `H_phi` at `target`.
    Auto {
        /// Initial lambda.
        init: f64,
        /// Target of `H_phi = E[phi(pi(a|s))]`.
        target: f64,
    },
}

impl From<f64> for LambdaSetting {
    fn from(lambda: f64) -> Self {
        LambdaSetting::Fixed(lambda)
    }
}

/// Lambda and, when learned, its parameter and optimizer. With [`Placement::Device`] a learned
/// lambda stays a device tensor: the losses take it as one ([`Temperature::lambda`]) and its
/// step reads nothing back ([`Temperature::update_tensor`]).
#[derive(Clone)]
pub struct Temperature {
    learned: Option<(LogLambda, Optimizer, f64)>,
    value: f64,
    placement: Placement,
}

impl Temperature {
    /// A fixed lambda, or `log lambda` with its host Adam (eps 1e-8) when learned.
    pub fn new(setting: LambdaSetting, device: &Device) -> Self {
        Self::with_placement(setting, device, Placement::Host)
    }

    /// [`Self::new`] with the learned lambda's Adam placed as `placement` says.
    pub fn with_placement(setting: LambdaSetting, device: &Device, placement: Placement) -> Self {
        match setting {
            LambdaSetting::Fixed(lambda) => Temperature {
                learned: None,
                value: lambda,
                placement,
            },
            LambdaSetting::Auto { init, target } => {
                let value = Param::from_tensor(Tensor::from_floats([init.ln() as f32], device));
                let log_lambda = LogLambda { value };
                // SAC's temperature Adam: PyTorch's defaults (eps 1e-8).
                let opt = Optimizer::new(&log_lambda, AdamConstants::new(1e-8), placement, device);
                Temperature {
                    learned: Some((log_lambda, opt, target)),
                    value: init,
                    placement,
                }
            }
        }
    }

    /// Writes `dir/temperature.json` (lambda and target, `null` for a fixed lambda; informative,
    /// not read back) and, if learned, `log_lambda.bpk` and
    /// `lambda_opt.bpk`.
    pub fn save(
        &self,
        dir: &std::path::Path,
    ) -> Result<(), crate::learner::checkpoint::CheckpointError> {
        let path = dir.join("temperature.json");
        let text = serde_json::json!({"lambda": self.value(), "target": self.target()});
        let text = format!("{text}\n");
        std::fs::write(&path, text).map_err(|e| crate::learner::checkpoint::CheckpointError {
            path: path.display().to_string(),
            reason: e.to_string(),
        })?;
        if let Some((param, opt, _)) = &self.learned {
            crate::learner::checkpoint::save_module(param, dir, "log_lambda")?;
            opt.save(dir, "lambda_opt")?;
        }
        Ok(())
    }

    /// Loads what [`Self::save`] wrote; a fixed lambda stays as configured.
    pub fn load(
        mut self,
        dir: &std::path::Path,
    ) -> Result<Self, crate::learner::checkpoint::CheckpointError> {
        if let Some((param, opt, target)) = self.learned.take() {
            let param = crate::learner::checkpoint::load_module(param, dir, "log_lambda")?;
            let mut opt = opt;
            opt.load(dir, "lambda_opt")?;
            self.value = finite_or(scalar(param.value.val().exp()), self.value);
            self.learned = Some((param, opt, target));
        }
        Ok(self)
    }

    /// The current lambda (with [`Placement::Device`] and a learned lambda: read from the
    /// device, one host read).
    pub fn value(&self) -> f64 {
        match (&self.learned, self.placement) {
            (Some((param, _, _)), Placement::Device) => {
                finite_or(scalar(param.value.val().inner().exp()), self.value)
            }
            _ => self.value,
        }
    }

    /// lambda as the losses take it: the number, or with [`Placement::Device`] and a learned
    /// lambda the device tensor `exp(log lambda)` (nothing read back).
    pub fn lambda(&self) -> Lambda {
        match (&self.learned, self.placement) {
            (Some((param, _, _)), Placement::Device) => {
                Lambda::Tensor(param.value.val().inner().exp())
            }
            _ => Lambda::Value(self.value),
        }
    }

    /// The target of `H_phi`, if lambda is learned.
    pub fn target(&self) -> Option<f64> {
        self.learned.as_ref().map(|(_, _, t)| *t)
    }

    /// One Adam step on `J(lambda) = lambda (h_phi - target)`; a no-op for a fixed lambda.
    /// ([`Self::update_tensor`] with `h_phi` as an f32 tensor.)
    pub fn update(&mut self, h_phi: f64, lr: f64) {
        if let Some((param, _, _)) = &self.learned {
            let device = param.value.val().inner().device();
            self.update_tensor(crate::learner::update::upload(&[h_phi as f32], &device), lr);
        }
    }

    /// One Adam step on `J(lambda) = lambda (h_phi - target)` with `h_phi` a `[1]` tensor on
    /// the plain device, as an update measures it (`h_phi - target` in f32, on the device);
    /// a no-op for a fixed lambda. With [`Placement::Host`] the new lambda is read back (one
    /// read); with [`Placement::Device`] nothing is (lambda is read when asked for,
    /// [`Self::value`]).
    pub fn update_tensor(&mut self, h_phi: Tensor<1>, lr: f64) {
        let Some((param, opt, target)) = self.learned.as_mut() else {
            return;
        };
        let lambda = param.value.val().exp(); // [1]
        let loss = (lambda * h_phi.sub_scalar(*target).autodiff()).sum();
        let grads = GradientsParams::from_grads(loss.backward(), &*param);
        *param = opt.step(lr, param.clone(), grads);
        if self.placement == Placement::Host {
            self.value = finite_or(scalar(param.value.val().exp()), self.value);
        }
    }
}

/// The width `s = exp(-1) / sqrt(2 pi e)` (about 0.0892) of the reference Gaussian
/// `N(0, s^2 I_d)`, whose differential entropy is `-d` (SAC's target entropy).
pub fn reference_width() -> f64 {
    (-1.0f64).exp() / (2.0 * std::f64::consts::PI * std::f64::consts::E).sqrt()
}

/// The continuous target: `E[phi~(p(a))]` for `a ~ N(0, s^2 I_d)` at the
/// [`reference_width`] `s`, on the regularizer's continuous face `phi~` (the one the losses use,
/// see [`DensityPhi`]). Shannon gives exactly SAC's `-d`. See [`gaussian_h_phi`].
pub fn continuous_target(phi: &DensityPhi, act_dim: usize) -> f64 {
    gaussian_h_phi(phi, act_dim, reference_width())
}

/// `H_phi(N(0, s^2 I_d)) = E[phi~(p(a))]`, `a ~ N(0, s^2 I_d)`, by quadrature (deterministic).
///
/// `log p(a) = K - r^2/2` with `K = -d (ln s + ln(2 pi)/2)` and `r = |a| / s`, whose density is
/// proportional to `r^(d-1) e^(-r^2/2)` (the chi distribution), so the expectation is a 1-D
/// integral over `r` in `[0, sqrt(d) + 12]` (the tail beyond is below `e^-70`), computed with
/// Simpson's rule on 4096 intervals and the weights normalized to sum to 1. `phi~` is evaluated
/// through the tensor face. For a non-increasing `phi~` the value is non-decreasing in `s`
/// (a wider policy has lower densities), which the automatic lambda needs.
pub fn gaussian_h_phi(phi: &DensityPhi, act_dim: usize, width: f64) -> f64 {
    let d = act_dim as f64;
    let k = -d * (width.ln() + 0.5 * (2.0 * std::f64::consts::PI).ln());
    let intervals = 4096;
    let r_max = d.sqrt() + 12.0;
    let h = r_max / intervals as f64;
    let (mut log_p, mut weight) = (Vec::with_capacity(intervals + 1), Vec::new());
    for i in 0..=intervals {
        let r = i as f64 * h;
        let simpson = match i {
            0 => 1.0,
            i if i == intervals => 1.0,
            i if i % 2 == 1 => 4.0,
            _ => 2.0,
        };
        let log_density_r = (d - 1.0) * r.max(f64::MIN_POSITIVE).ln() - 0.5 * r * r;
        let w = if act_dim == 1 || i > 0 {
            simpson * log_density_r.exp()
        } else {
            0.0
        };
        log_p.push((k - 0.5 * r * r) as f32);
        weight.push(w);
    }
    let total: f64 = weight.iter().sum();
    let values = phi
        .phi_from_log_prob(Tensor::from_floats(log_p.as_slice(), &Device::flex()))
        .into_data()
        .convert::<f64>()
        .try_to_vec::<f64>()
        .unwrap_or_default();
    values.iter().zip(&weight).map(|(v, w)| v * w).sum::<f64>() / total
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
