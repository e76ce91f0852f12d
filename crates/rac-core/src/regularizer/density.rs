//! The continuous-action face of a regularizer: `phi` on densities.
//!
//! The paper's Assumption 1 and Theorems 1-5 are about probabilities in `(0, 1]`, but a
//! continuous policy's density lives on `(0, inf)` and routinely exceeds 1. There the paper's
//! functions misbehave: `exp`'s `e - e^x` is doubly exponential in `log p` (its square overflows
//! an `f32` critic loss once `log p > ~3.8`), and `cos(pi x / 2)` is periodic beyond `x = 1`, so
//! the actor is rewarded for moving its density into `(2, 4), (6, 8), ...`.
//!
//! The continuous face therefore extends `phi` from `(0, x0]`, `x0 = 1`, to `(0, inf)` so that
//! `phi` stays non-increasing and `x phi(x)` strictly concave on all of `(0, inf)`, growing at
//! most linearly ([`DensityExtension::Tangent`], the default):
//!
//! ```text
//!            | phi(max(x, P_MIN))                                  x <= x0 = 1
//! phi~(x) =  | phi(x0) + phi'(x0) (x - x0)                         x0 < x <= x_max = e^L
//!            | phi~(x_max) + phi'(x0) x_max (ln x - L)             x > x_max
//! ```
//!
//! - On `(0, 1]` nothing changes, so every discrete and tabular result is the paper's (densities
//!   below `P_MIN = 1e-12` are floored there, as probabilities are).
//! - The middle piece is the C^1 tangent continuation at `x0`: `f(x) = x phi~(x)` has
//!   `f'' = 2 phi'(x0) < 0`, strictly concave when `phi'(1) < 0`. `tsallis(q=2)`,
//!   `k (1 - x)`, is already linear and keeps its formula; `exp` becomes `-e (x - 1)` and `cos`
//!   `-(pi/2)(x - 1)`.
//! - The last piece continues C^1 in `ln x` (Shannon's shape, `f'' = phi'(x0) x_max / x < 0`),
//!   so that `phi~` is linear in `log p` at astronomically high densities: with `L = 20`
//!   (`x_max = 4.9e8`) every value and gradient, and the square of `lambda phi~` for
//!   `lambda <= 10`, stays finite in `f32` for any finite `log p` an actor can produce (a
//!   linear piece alone would overflow the squared loss from `log p ~ 38`).
//! - `f` is C^1 at both joints and concave on each piece, so it is concave on `(0, inf)`.
//!
//! Shannon (`-ln x`, which is SAC) is left exactly as it is: [`Regularizer::phi_density`] and
//! [`Regularizer::phi_density_from_log_prob`] are overridden by it. Combinators extend through
//! their parts: a weighted sum of extensions, and the minimum of extensions (a minimum of
//! concave functions stays concave). A user regularizer gets the extension from its scalar face
//! (`phi(x0)`, `phi'(x0)`) and its raw tensor face on `(0, 1]`, without writing anything more.
//!
//! [`DensityExtension::Raw`] keeps the paper's functions as they are (with the saturation of
//! [`Regularizer::phi_from_log_prob`]), so that the divergence can be reproduced.

use std::sync::Arc;

use burn::tensor::Tensor;
use serde::{Deserialize, Serialize};

use super::{Regularizer, SharedRegularizer, P_MIN};

/// Where the extension starts: the paper's functions are kept on `(0, X0]`.
pub const X0: f64 = 1.0;

/// `L = ln x_max`: beyond `x_max = e^L` the extension continues linearly in `ln x`.
pub const LOG_X_MAX: f64 = 20.0;

/// How `phi` is evaluated on densities above 1 (continuous actions). See the module docs.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum DensityExtension {
    /// The C^1 tangent continuation beyond `x0 = 1` (then linear in `ln x` beyond `e^20`).
    #[default]
    Tangent,
    /// The paper's functions as they are (saturated only where they would overflow).
    Raw,
}

impl DensityExtension {
    /// The name used in configs and on the command line (`tangent`, `raw`).
    pub fn as_str(self) -> &'static str {
        match self {
            DensityExtension::Tangent => "tangent",
            DensityExtension::Raw => "raw",
        }
    }
}

impl std::str::FromStr for DensityExtension {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "tangent" => Ok(DensityExtension::Tangent),
            "raw" => Ok(DensityExtension::Raw),
            other => Err(format!(
                "unknown density extension '{other}': use 'tangent' (the default) or 'raw'"
            )),
        }
    }
}

impl std::fmt::Display for DensityExtension {
    fn fmt(&self, out: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        out.write_str(self.as_str())
    }
}

/// A regularizer's continuous face: `phi` on densities under a [`DensityExtension`]. This is
/// what the continuous-action losses and the automatic-lambda target evaluate.
#[derive(Debug, Clone)]
pub struct DensityPhi {
    reg: SharedRegularizer,
    extension: DensityExtension,
}

impl DensityPhi {
    /// `reg` on densities, extended by `extension`.
    pub fn new(reg: SharedRegularizer, extension: DensityExtension) -> Self {
        Self { reg, extension }
    }

    /// The regularizer.
    pub fn reg(&self) -> &dyn Regularizer {
        self.reg.as_ref()
    }

    /// The extension in use.
    pub fn extension(&self) -> DensityExtension {
        self.extension
    }

    /// `phi~(x)` on a density `x > 0` (scalar face).
    pub fn phi(&self, x: f64) -> f64 {
        match self.extension {
            DensityExtension::Tangent => self.reg.phi_density(x),
            DensityExtension::Raw => self.reg.phi(x),
        }
    }

    /// `phi~(p)` from `log p`, differentiable (tensor face).
    pub fn phi_from_log_prob(&self, log_p: Tensor<1>) -> Tensor<1> {
        match self.extension {
            DensityExtension::Tangent => self.reg.phi_density_from_log_prob(log_p),
            DensityExtension::Raw => self.reg.phi_from_log_prob(log_p),
        }
    }

    /// [`Self::phi_from_log_prob`] on a tensor of any rank.
    pub fn phi_from_log_prob_t<const R: usize>(&self, log_p: Tensor<R>) -> Tensor<R> {
        let dims = log_p.dims();
        self.phi_from_log_prob(log_p.reshape([-1])).reshape(dims)
    }
}

impl From<SharedRegularizer> for DensityPhi {
    /// The default extension ([`DensityExtension::Tangent`]).
    fn from(reg: SharedRegularizer) -> Self {
        Self::new(reg, DensityExtension::default())
    }
}

impl<R: Regularizer + 'static> From<R> for DensityPhi {
    fn from(reg: R) -> Self {
        Self::new(Arc::new(reg), DensityExtension::default())
    }
}

/// The tangent extension's scalar face from `reg`'s scalar face (the default of
/// [`Regularizer::phi_density`]): `phi(max(x, P_MIN))` on `(0, 1]`, `phi(1) + phi'(1)(x - 1)` up to `e^L`,
/// then `phi~(e^L) + phi'(1) e^L (ln x - L)`.
pub fn tangent_phi<R: Regularizer + ?Sized>(reg: &R, x: f64) -> f64 {
    if x <= X0 {
        return reg.phi(x.max(P_MIN));
    }
    let (a, b) = (reg.phi(X0), reg.phi_prime(X0));
    let x_max = LOG_X_MAX.exp();
    if x <= x_max {
        a + b * (x - X0)
    } else {
        a + b * (x_max - X0) + b * x_max * (x.ln() - LOG_X_MAX)
    }
}

/// The tangent extension's tensor face (the default of
/// [`Regularizer::phi_density_from_log_prob`]): the raw face on `log p <= 0` (floored at
/// `ln P_MIN`, as the probability face floors `p`, so that a phi that blows up at 0 faster
/// than `-ln x`, e.g. tsallis with `q < 1`, stays finite when squared), plus
/// `phi'(1) (min(p, e^L) - 1)` for `p > 1`, plus `phi'(1) e^L max(log p - L, 0)`. Each piece's
/// gradient is zero outside its own range, so the gradient is the piece's own.
pub fn tangent_from_log_prob<R: Regularizer + ?Sized>(reg: &R, log_p: Tensor<1>) -> Tensor<1> {
    let b = reg.phi_prime(X0);
    let inside = reg.phi_from_log_prob(log_p.clone().clamp(P_MIN.ln(), 0.0));
    let tangent = log_p
        .clone()
        .clamp(0.0, LOG_X_MAX)
        .exp()
        .sub_scalar(X0)
        .mul_scalar(b);
    inside + tangent + log_tail(log_p, b)
}

/// `phi'(1) e^L max(log p - L, 0)`: the part of the extension beyond `x_max = e^L`, which
/// continues the tangent C^1 and linearly in `log p`.
pub(crate) fn log_tail(log_p: Tensor<1>, slope_at_x0: f64) -> Tensor<1> {
    log_p
        .sub_scalar(LOG_X_MAX)
        .clamp_min(0.0)
        .mul_scalar(slope_at_x0 * LOG_X_MAX.exp())
}
