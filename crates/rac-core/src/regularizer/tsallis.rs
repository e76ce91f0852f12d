//! Tsallis entropy: `phi(x) = k/(q-1) (1 - x^(q-1))`.

use burn::tensor::Tensor;

use super::density::{log_tail, tangent_from_log_prob, LOG_X_MAX};
use super::{check_param, number, ClosedForm, ParamError, Regularizer, EXP_MAX, P_MIN};

/// The (general) Tsallis entropy `phi(x) = k/(q-1) (1 - x^(q-1))`, `k > 0`, `q > 0`, `q != 1`
/// (Section 3.1; the paper's `tsallis` preset is `k = 1/2, q = 2`, i.e. `phi(x) = (1 - x)/2`).
///
/// `f'(x) = k/(q-1) (1 - q x^(q-1))`, `f''(x) = -k q x^(q-2)`,
/// `g(y) = ((1 - y (q-1)/k) / q)^(1/(q-1))`, and `f'(0) = k/(q-1)` for `q > 1` (sparse, Theorem 2)
/// but `+inf` for `q < 1`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tsallis {
    k: f64,
    q: f64,
}

impl Tsallis {
    /// Builds `tsallis(k, q)`; errors unless `k > 0`, `q > 0` and `q != 1`.
    pub fn new(k: f64, q: f64) -> Result<Self, ParamError> {
        check_param("tsallis", "k", k, k > 0.0, "k must be > 0")?;
        check_param(
            "tsallis",
            "q",
            q,
            q > 0.0 && q != 1.0,
            "q must be > 0 and != 1 (q -> 1 is shannon: use `shannon`)",
        )?;
        Ok(Self { k, q })
    }
    /// Coefficient `k`.
    pub fn k(&self) -> f64 {
        self.k
    }
    /// Entropic index `q`.
    pub fn q(&self) -> f64 {
        self.q
    }
    fn c(&self) -> f64 {
        self.k / (self.q - 1.0)
    }
}

impl Default for Tsallis {
    /// `k = 1/2, q = 2`: `phi(x) = (1 - x)/2`, the sparsemax regularizer of Lee et al. (2018).
    fn default() -> Self {
        Self { k: 0.5, q: 2.0 }
    }
}

impl Regularizer for Tsallis {
    fn name(&self) -> String {
        format!("tsallis(k={}, q={})", number(self.k), number(self.q))
    }
    fn phi(&self, x: f64) -> f64 {
        self.c() * (1.0 - x.powf(self.q - 1.0))
    }
    fn phi_tensor(&self, x: Tensor<1>) -> Tensor<1> {
        let pow = x.clamp_min(P_MIN).powf_scalar(self.q - 1.0);
        pow.neg().add_scalar(1.0).mul_scalar(self.c())
    }
    fn phi_prime(&self, x: f64) -> f64 {
        -self.k * x.powf(self.q - 2.0)
    }
    fn f_prime(&self, x: f64) -> f64 {
        if x <= 0.0 {
            return self.f_prime_at_zero();
        }
        self.c() * (1.0 - self.q * x.powf(self.q - 1.0))
    }
    fn f_second(&self, x: f64) -> f64 {
        -self.k * self.q * x.powf(self.q - 2.0)
    }
    fn f_prime_at_zero(&self) -> f64 {
        if self.q > 1.0 {
            self.c()
        } else {
            f64::INFINITY
        }
    }
    fn g(&self, y: f64) -> f64 {
        if y >= self.f_prime_at_zero() {
            return 0.0;
        }
        if y <= -self.k {
            return 1.0; // f'(1) = -k
        }
        let base = (1.0 - y / self.c()) / self.q;
        if base <= 0.0 {
            return 0.0;
        }
        base.powf(1.0 / (self.q - 1.0)).min(1.0)
    }
    fn closed_form(&self) -> ClosedForm {
        if self.q == 2.0 {
            ClosedForm::Sparsemax { k: self.k }
        } else {
            ClosedForm::Entmax {
                k: self.k,
                q: self.q,
            }
        }
    }
    /// `x^(q-1) = exp((q-1) log p)` with the exponent clamped to `[-EXP_MAX, EXP_MAX]`: for
    /// `q > 1` and densities above `exp(EXP_MAX/(q-1))` phi saturates at `k/(q-1)(1 - e^60)`
    /// (gradient 0 there).
    fn phi_from_log_prob(&self, log_p: Tensor<1>) -> Tensor<1> {
        let pow = log_p
            .mul_scalar(self.q - 1.0)
            .clamp(-EXP_MAX, EXP_MAX)
            .exp();
        pow.neg().add_scalar(1.0).mul_scalar(self.c())
    }
    /// For `q = 2`, `k (1 - p)` is already linear, so the tangent extension keeps its formula:
    /// the same ops as [`Regularizer::phi_from_log_prob`] (bit for bit below `log p = L`),
    /// plus the `ln x` tail beyond `e^L`. Other `q`: the generic tangent extension.
    fn phi_density_from_log_prob(&self, log_p: Tensor<1>) -> Tensor<1> {
        if self.q != 2.0 {
            return tangent_from_log_prob(self, log_p);
        }
        let linear = log_p
            .clone()
            .mul_scalar(self.q - 1.0)
            .clamp(-EXP_MAX, LOG_X_MAX)
            .exp()
            .neg()
            .add_scalar(1.0)
            .mul_scalar(self.c());
        linear + log_tail(log_p, -self.k)
    }
}
