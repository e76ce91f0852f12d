//! Shannon entropy: `phi(x) = -ln x` (SAC's entropy bonus).

use burn::tensor::Tensor;

use super::{ClosedForm, Regularizer, P_MIN};

/// `phi(x) = -ln x`, so that `H_phi(pi) = -sum_a pi(a) ln pi(a)` is the Shannon entropy.
///
/// `f'(x) = -ln x - 1`, `f''(x) = -1/x`, `g(y) = exp(-(y + 1))`, `f'(0) = +inf`: never sparse
/// (Theorem 2). The greedy step is the softmax `pi ∝ exp(q / lambda)`.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Shannon;

impl Regularizer for Shannon {
    fn name(&self) -> String {
        "shannon".into()
    }
    fn phi(&self, x: f64) -> f64 {
        -x.ln()
    }
    fn phi_tensor(&self, x: Tensor<1>) -> Tensor<1> {
        x.clamp_min(P_MIN).log().neg()
    }
    fn phi_prime(&self, x: f64) -> f64 {
        -1.0 / x
    }
    fn f(&self, x: f64) -> f64 {
        if x <= 0.0 {
            0.0
        } else {
            -x * x.ln()
        }
    }
    fn f_prime(&self, x: f64) -> f64 {
        -x.ln() - 1.0
    }
    fn f_second(&self, x: f64) -> f64 {
        -1.0 / x
    }
    fn f_prime_at_zero(&self) -> f64 {
        f64::INFINITY
    }
    fn g(&self, y: f64) -> f64 {
        // Positive for every finite y (Theorem 2): floored at the smallest positive f64.
        (-(y + 1.0)).exp().clamp(f64::MIN_POSITIVE, 1.0)
    }
    fn closed_form(&self) -> ClosedForm {
        ClosedForm::Softmax { scale: 1.0 }
    }
    /// Exactly `-log p`: no clamping is needed for any finite log-density.
    fn phi_from_log_prob(&self, log_p: Tensor<1>) -> Tensor<1> {
        log_p.neg()
    }
    /// Shannon is its own extension: `-ln x` on all of `(0, inf)` (SAC), unchanged.
    fn phi_density(&self, x: f64) -> f64 {
        -x.ln()
    }
    /// `-log p`, exactly as [`Regularizer::phi_from_log_prob`] (SAC).
    fn phi_density_from_log_prob(&self, log_p: Tensor<1>) -> Tensor<1> {
        log_p.neg()
    }
}
