//! The exponential family: `phi(x) = q - x^k q^x`.

use burn::tensor::Tensor;

use super::{check_param, number, Regularizer, EXP_MAX, P_MIN};

/// `phi(x) = q - x^k q^x` with `k >= 0`, `q >= 1`, not both `k = 0` and `q = 1` (then phi = 0)
/// (Section 3.1; the paper's `exp` preset is `k = 0, q = e`: `phi(x) = e - e^x`).
///
/// `f'(x) = q - (k+1) x^k q^x - x^(k+1) q^x ln q`, `f'(0) = q - 1` if `k = 0` else `q`: always
/// finite, so the policy can be sparse (Theorem 2). No closed-form `g`.
///
/// On densities above 1 the raw face is doubly exponential in `log p`; the continuous face (see
/// [`super::density`]) is the tangent `phi(1) + phi'(1)(x - 1)`, `-e (x - 1)` for the preset.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Exponential {
    k: f64,
    q: f64,
}

impl Exponential {
    /// Builds `exp(k, q)`; errors unless `k >= 0`, `q >= 1` and `(k, q) != (0, 1)`.
    pub fn new(k: f64, q: f64) -> Result<Self, super::ParamError> {
        check_param("exp", "k", k, k >= 0.0, "k must be >= 0")?;
        check_param("exp", "q", q, q >= 1.0, "q must be >= 1")?;
        check_param(
            "exp",
            "q",
            q,
            !(k == 0.0 && q == 1.0),
            "k = 0 with q = 1 gives phi = 0, which is no regularizer (take q > 1 or k > 0)",
        )?;
        Ok(Self { k, q })
    }
    /// Exponent `k` of `x^k`.
    pub fn k(&self) -> f64 {
        self.k
    }
    /// Base `q` of `q^x`.
    pub fn q(&self) -> f64 {
        self.q
    }
    /// `x^k q^x`, with `0^0 = 1`.
    fn xk_qx(&self, x: f64) -> f64 {
        let xk = if self.k == 0.0 { 1.0 } else { x.powf(self.k) };
        xk * self.q.powf(x)
    }
}

impl Default for Exponential {
    /// `k = 0, q = e`: `phi(x) = e - e^x`.
    fn default() -> Self {
        Self {
            k: 0.0,
            q: std::f64::consts::E,
        }
    }
}

impl Regularizer for Exponential {
    fn name(&self) -> String {
        format!("exp(k={}, q={})", number(self.k), number(self.q))
    }
    fn phi(&self, x: f64) -> f64 {
        self.q - self.xk_qx(x)
    }
    fn phi_tensor(&self, x: Tensor<1>) -> Tensor<1> {
        let lnq = self.q.ln();
        let exponent = if self.k == 0.0 {
            x.mul_scalar(lnq)
        } else {
            x.clone().clamp_min(P_MIN).log().mul_scalar(self.k) + x.mul_scalar(lnq)
        };
        exponent.exp().neg().add_scalar(self.q)
    }
    fn phi_prime(&self, x: f64) -> f64 {
        let lnq = self.q.ln();
        let d_xk = if self.k == 0.0 {
            0.0
        } else {
            self.k * x.powf(self.k - 1.0)
        };
        let xk = if self.k == 0.0 { 1.0 } else { x.powf(self.k) };
        -(d_xk + xk * lnq) * self.q.powf(x)
    }
    fn f_prime(&self, x: f64) -> f64 {
        if x <= 0.0 {
            return self.f_prime_at_zero();
        }
        let lnq = self.q.ln();
        self.q - self.xk_qx(x) * ((self.k + 1.0) + x * lnq)
    }
    fn f_second(&self, x: f64) -> f64 {
        let (k, lnq) = (self.k, self.q.ln());
        let qx = self.q.powf(x);
        let first = if k == 0.0 {
            0.0
        } else {
            (k + 1.0) * k * x.powf(k - 1.0)
        };
        let xk = if k == 0.0 { 1.0 } else { x.powf(k) };
        -(first + 2.0 * (k + 1.0) * xk * lnq + x * xk * lnq * lnq) * qx
    }
    fn f_prime_at_zero(&self) -> f64 {
        if self.k == 0.0 {
            self.q - 1.0
        } else {
            self.q
        }
    }
    /// Evaluated as `q - exp(k log p + p ln q)` with that exponent clamped to
    /// `[-EXP_MAX, EXP_MAX]`: at densities where `p^k q^p > e^60` phi saturates at `q - e^60`
    /// (gradient 0 there) instead of overflowing. This is the regime in which the paper found
    /// the exponential family unstable on MuJoCo; it is the `raw` continuous face only.
    fn phi_from_log_prob(&self, log_p: Tensor<1>) -> Tensor<1> {
        let log_p = log_p.clamp(-EXP_MAX, EXP_MAX);
        let density = log_p.clone().exp();
        let exponent = log_p.mul_scalar(self.k) + density.mul_scalar(self.q.ln());
        exponent
            .clamp(-EXP_MAX, EXP_MAX)
            .exp()
            .neg()
            .add_scalar(self.q)
    }
}
