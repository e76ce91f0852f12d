//! Policy regularizers `phi(x)` (Section 3.1 of the paper).
//!
//! A regularizer adds `lambda * phi(pi(a|s))` to the reward (Problem (2)), so that the policy
//! maximizes `E[sum_t gamma^t (r + lambda phi(pi(a_t|s_t)))]`. Assumption 1 asks that on `(0, 1]`
//! `phi` is non-increasing, `phi(1) = 0`, differentiable, and that `f(x) = x phi(x)` is strictly
//! concave; Assumption 2 asks `f(0+) = 0`. Then `f'` is strictly decreasing and its inverse
//! `g = (f')^{-1}` gives the greedy policy of Theorem 1.
//!
//! Every regularizer has two faces:
//! - scalar (`f64`): [`Regularizer::phi`], [`Regularizer::f`], [`Regularizer::f_prime`],
//!   [`Regularizer::f_second`], [`Regularizer::f_prime_at_zero`], [`Regularizer::g`], ...
//! - tensor (Burn, differentiable): [`Regularizer::phi_tensor`], [`Regularizer::f_tensor`] on
//!   probabilities in `[0, 1]`, and [`Regularizer::phi_from_log_prob`] on log-densities;
//! - continuous (densities on `(0, inf)`): [`Regularizer::phi_density`] and
//!   [`Regularizer::phi_density_from_log_prob`], the paper's `phi` extended beyond `x = 1`
//!   (see [`density`]), chosen through [`DensityPhi`] and [`DensityExtension`].
//!
//! A user regularizer implements `name`, `phi` and `phi_tensor`; every other method has a
//! numerical default (see [`numeric`]). Check it with [`validate()`].

pub mod combinators;
pub mod density;
pub mod exponential;
pub mod numeric;
pub mod presets;
pub mod shannon;
pub mod spec;
pub mod trig;
pub mod tsallis;
pub mod validate;

use std::fmt;
use std::sync::Arc;

use burn::tensor::Tensor;

pub use combinators::{Min, WeightedSum};
pub use density::{DensityExtension, DensityPhi};
pub use exponential::Exponential;
pub use shannon::Shannon;
pub use spec::{parse_spec, SpecError};
pub use trig::{Cosine, Sine};
pub use tsallis::Tsallis;
pub use validate::{validate, AssumptionError, Face, Violation};

/// A regularizer shared between threads and components (agents, solvers, combinators).
pub type SharedRegularizer = Arc<dyn Regularizer>;

/// Probabilities are floored at this value before `phi` is evaluated on tensors, so that
/// `phi(0)` saturates at `phi(P_MIN)` (e.g. shannon: `-ln(1e-12) = 27.6`) and every value and
/// gradient stays finite in `f32`. `f(p) = p * phi(max(p, P_MIN))` is still exactly 0 at `p = 0`.
pub const P_MIN: f64 = 1e-12;

/// Largest exponent evaluated in a tensor op (`e^60 = 1.1e26`, far below `f32::MAX = 3.4e38`).
/// Regularizers whose value grows like `exp(...)` of a density saturate there: see
/// [`Regularizer::phi_from_log_prob`].
pub const EXP_MAX: f64 = 60.0;

/// Which closed form of the greedy step (Theorem 1) a regularizer admits.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ClosedForm {
    /// `phi(x) = -scale * ln x`: the greedy policy is `softmax(q / (scale * lambda))`.
    Softmax {
        /// Coefficient `scale` of `-ln x`.
        scale: f64,
    },
    /// Tsallis with entropic index 2, `phi(x) = k (1 - x)`: sparsemax of `q / (2 k lambda)`.
    Sparsemax {
        /// Coefficient `k` of `1 - x`.
        k: f64,
    },
    /// General Tsallis `phi(x) = k/(q-1) (1 - x^(q-1))`: the entmax bisection.
    Entmax {
        /// Tsallis coefficient `k`.
        k: f64,
        /// Entropic index `q`.
        q: f64,
    },
    /// No closed form: the generic solver is used.
    None,
}

/// A policy regularizer `phi`, with a scalar face (`f64`) and a differentiable tensor face.
///
/// Required: [`name`](Self::name), [`phi`](Self::phi) and [`phi_tensor`](Self::phi_tensor).
/// Everything else has a default derived from those (numerical where no formula is known);
/// built-ins override the defaults with closed forms.
pub trait Regularizer: Send + Sync + fmt::Debug {
    /// The spec string that builds this regularizer (e.g. `tsallis(k=0.5, q=2)`).
    fn name(&self) -> String;

    /// `phi(x)` for `x` in `(0, 1]` (continuous policies may also pass densities above 1).
    fn phi(&self, x: f64) -> f64;

    /// `phi` as a differentiable tensor op on probabilities in `[0, 1]`. Implementations must
    /// floor the input at [`P_MIN`] (or be finite at 0 by themselves).
    fn phi_tensor(&self, x: Tensor<1>) -> Tensor<1>;

    /// `phi'(x)`. Default: numerical derivative of [`phi`](Self::phi).
    fn phi_prime(&self, x: f64) -> f64 {
        numeric::derivative(|t| self.phi(t), x)
    }

    /// `f(x) = x phi(x)`, with `f(0) = lim_{x->0+} x phi(x) = 0` (Assumption 2).
    fn f(&self, x: f64) -> f64 {
        if x <= 0.0 {
            0.0
        } else {
            x * self.phi(x)
        }
    }

    /// `f'(x) = phi(x) + x phi'(x)`; at `x = 0` it is [`f_prime_at_zero`](Self::f_prime_at_zero).
    fn f_prime(&self, x: f64) -> f64 {
        if x <= 0.0 {
            self.f_prime_at_zero()
        } else {
            self.phi(x) + x * self.phi_prime(x)
        }
    }

    /// `f''(x) = 2 phi'(x) + x phi''(x)` (negative under Assumption 1). Default: numerical
    /// derivative of [`f_prime`](Self::f_prime).
    fn f_second(&self, x: f64) -> f64 {
        numeric::derivative(|t| self.f_prime(t), x)
    }

    /// `f'(0) = lim_{x->0+} f'(x)`, possibly `+inf` (Theorem 2: the policy can be sparse only if
    /// it is finite). Default: `phi(0+)`, which equals `f'(0)` because `f(0) = 0` and
    /// `f'(0) = lim f(x)/x = lim phi(x)`.
    fn f_prime_at_zero(&self) -> f64 {
        let v = self.phi(0.0);
        if v.is_nan() {
            f64::INFINITY
        } else {
            v
        }
    }

    /// `g(y) = (f')^{-1}(y)` clamped to `[0, 1]`: 0 for `y >= f'(0)` (the action is cut off) and
    /// 1 for `y <= f'(1)`. Default: safeguarded Newton on `f'`.
    fn g(&self, y: f64) -> f64 {
        numeric::invert_decreasing(
            |x| self.f_prime(x),
            |x| self.f_second(x),
            self.f_prime_at_zero(),
            y,
        )
    }

    /// `phi(1/|A|)`: the largest value of `H_phi(pi) = sum_a pi(a) phi(pi(a))` over the simplex,
    /// which appears in Theorems 4 and 5.
    fn phi_uniform(&self, n_actions: usize) -> f64 {
        self.phi(1.0 / n_actions as f64)
    }

    /// Whether a regularized optimal policy can have zero entries: `f'(0) < inf` (Theorem 2).
    fn can_be_sparse(&self) -> bool {
        self.f_prime_at_zero().is_finite()
    }

    /// The closed form of the greedy step this regularizer admits, if any.
    fn closed_form(&self) -> ClosedForm {
        ClosedForm::None
    }

    /// `f(p) = p phi(p)` on probabilities in `[0, 1]`, exactly 0 at `p = 0` with a finite
    /// gradient (the safe form for `sum_a pi(a) phi(pi(a))`, since `0 * phi(0)` may be `0 * inf`).
    fn f_tensor(&self, p: Tensor<1>) -> Tensor<1> {
        p.clone() * self.phi_tensor(p.clamp_min(P_MIN))
    }

    /// The paper's `phi(p)` evaluated from `log p`, as it is on densities above 1 (the `raw`
    /// continuous face). Default: `phi_tensor(exp(log_p))` with `log_p` clamped to
    /// `[-EXP_MAX, EXP_MAX]`.
    fn phi_from_log_prob(&self, log_p: Tensor<1>) -> Tensor<1> {
        self.phi_tensor(log_p.clamp(-EXP_MAX, EXP_MAX).exp())
    }

    /// The continuous face `phi~(x)` on a density `x > 0`: `phi` on `(0, 1]`, extended beyond 1
    /// so that it stays non-increasing with `x phi~(x)` strictly concave (see [`density`]).
    /// Default: the C^1 tangent continuation [`density::tangent_phi`], from `phi(1)` and
    /// `phi'(1)`.
    fn phi_density(&self, x: f64) -> f64 {
        density::tangent_phi(self, x)
    }

    /// [`phi_density`](Self::phi_density) as a differentiable tensor op on `log p`, finite in
    /// value and gradient for every finite `log p`. Default:
    /// [`density::tangent_from_log_prob`] (the raw face on `log p <= 0`).
    fn phi_density_from_log_prob(&self, log_p: Tensor<1>) -> Tensor<1> {
        density::tangent_from_log_prob(self, log_p)
    }
}

/// Rank-generic conveniences on every regularizer: the tensor faces on tensors of any rank, and
/// the Assumption check as a method.
pub trait RegularizerExt: Regularizer {
    /// [`Regularizer::phi_tensor`] on a tensor of any rank.
    fn phi_t<const R: usize>(&self, x: Tensor<R>) -> Tensor<R> {
        let dims = x.dims();
        self.phi_tensor(x.reshape([-1])).reshape(dims)
    }
    /// [`Regularizer::f_tensor`] on a tensor of any rank.
    fn f_t<const R: usize>(&self, p: Tensor<R>) -> Tensor<R> {
        let dims = p.dims();
        self.f_tensor(p.reshape([-1])).reshape(dims)
    }
    /// [`Regularizer::phi_from_log_prob`] on a tensor of any rank.
    fn phi_from_log_prob_t<const R: usize>(&self, log_p: Tensor<R>) -> Tensor<R> {
        let dims = log_p.dims();
        self.phi_from_log_prob(log_p.reshape([-1])).reshape(dims)
    }
    /// [`Regularizer::phi_density_from_log_prob`] on a tensor of any rank.
    fn phi_density_from_log_prob_t<const R: usize>(&self, log_p: Tensor<R>) -> Tensor<R> {
        let dims = log_p.dims();
        self.phi_density_from_log_prob(log_p.reshape([-1]))
            .reshape(dims)
    }
    /// Checks Assumptions 1 and 2 numerically; see [`validate()`].
    fn validate(&self) -> Result<(), AssumptionError> {
        validate::validate(self)
    }
}

impl<T: Regularizer + ?Sized> RegularizerExt for T {}

/// Error for a regularizer built with parameters outside its family's range.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("invalid parameter for {family}: {param} = {} but {requirement}", number(*.value))]
pub struct ParamError {
    /// Regularizer family (e.g. `tsallis`).
    pub family: &'static str,
    /// Parameter name (e.g. `q`).
    pub param: &'static str,
    /// Value given.
    pub value: f64,
    /// What the parameter must satisfy.
    pub requirement: String,
}

/// A parameter as a spec writes it: the shortest decimal that reads back as `x`, in exponent
/// form where the plain one is long (`1e-320`, not 320 zeros; `2e20`), so that every name is a
/// short spec that parses to the same regularizer.
pub(crate) fn number(x: f64) -> String {
    if x != 0.0 && x.is_finite() && !(1e-4..1e16).contains(&x.abs()) {
        format!("{x:e}")
    } else {
        format!("{x}")
    }
}

pub(crate) fn check_param(
    family: &'static str,
    param: &'static str,
    value: f64,
    ok: bool,
    requirement: &str,
) -> Result<(), ParamError> {
    if ok && value.is_finite() {
        Ok(())
    } else {
        Err(ParamError {
            family,
            param,
            value,
            requirement: requirement.to_string(),
        })
    }
}
