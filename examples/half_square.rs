//! The custom regularizer of the examples: `phi(x) = (1 - x)^2 / 2 + (1 - x)`.

use rac_core::regularizer::Regularizer;
use rac_core::Tensor;

/// Non-increasing, `phi(1) = 0`, `x phi(x)` strictly concave on (0, 1], `f'(0) = phi(0) = 3/2`
/// finite, so it can give sparse policies (Theorem 2). Only `name`, `phi` and `phi_tensor` are
/// written: derivatives, the inverse `g` and `f'(0)` come from the trait's numerical defaults.
#[derive(Debug)]
pub struct HalfSquare;

impl Regularizer for HalfSquare {
    fn name(&self) -> String {
        "half-square".into()
    }
    fn phi(&self, x: f64) -> f64 {
        0.5 * (1.0 - x).powi(2) + (1.0 - x)
    }
    fn phi_tensor(&self, x: Tensor<1>) -> Tensor<1> {
        let one_minus = x.neg().add_scalar(1.0);
        one_minus.clone().square().mul_scalar(0.5) + one_minus
    }
}
