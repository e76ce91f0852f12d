//! The trigonometric family: `cos(theta x) - cos(theta)` and `sin(theta) - sin(theta x)`.

use burn::tensor::Tensor;

use super::{check_param, number, ParamError, Regularizer};

/// `phi(x) = cos(theta x) - cos(theta)`, `theta` in `(0, pi/2]` (Section 3.1; the paper's `cos`
/// preset is `theta = pi/2`: `phi(x) = cos(pi x / 2)`).
///
/// `f'(x) = cos(theta x) - cos(theta) - theta x sin(theta x)`,
/// `f''(x) = -2 theta sin(theta x) - theta^2 x cos(theta x)`, `f'(0) = 1 - cos(theta)`: sparse.
/// On densities above 1 the raw face is periodic, not monotone past `x = pi/theta` (the paper
/// found `cos` unstable on MuJoCo); the continuous face (see [`super::density`]) is the tangent
/// `-theta sin(theta) (x - 1)` there, `-(pi/2)(x - 1)` for the preset.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cosine {
    theta: f64,
}

/// `phi(x) = sin(theta) - sin(theta x)`.
///
/// `f'(x) = sin(theta) - sin(theta x) - theta x cos(theta x)`,
/// `f''(x) = -2 theta cos(theta x) + theta^2 x sin(theta x)`, `f'(0) = sin(theta)`: sparse.
///
/// The paper allows `theta` in `(0, pi/2]`, but `f''(1) < 0` needs `theta tan(theta) < 2`, i.e.
/// `theta <= SINE_THETA_MAX = 1.0768...`: above it `x phi(x)` is convex near `x = 1` and
/// Assumption 1 fails, so those values are rejected.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sine {
    theta: f64,
}

/// The largest `theta` for which `sin(theta) - sin(theta x)` satisfies Assumption 1: the root of
/// `theta tan(theta) = 2`.
pub const SINE_THETA_MAX: f64 = 1.076_873_986_311_803_5;

const HALF_PI: f64 = std::f64::consts::FRAC_PI_2;

impl Cosine {
    /// Builds `cos(theta)`; errors unless `0 < theta <= pi/2`.
    pub fn new(theta: f64) -> Result<Self, ParamError> {
        check_param(
            "cos",
            "theta",
            theta,
            theta > 0.0 && theta <= HALF_PI + 1e-12,
            "theta must be in (0, pi/2]",
        )?;
        Ok(Self { theta })
    }
    /// Frequency `theta`.
    pub fn theta(&self) -> f64 {
        self.theta
    }
}

impl Default for Cosine {
    fn default() -> Self {
        Self { theta: HALF_PI }
    }
}

impl Sine {
    /// Builds `sin(theta)`; errors unless `0 < theta <= SINE_THETA_MAX`.
    pub fn new(theta: f64) -> Result<Self, ParamError> {
        check_param(
            "sin",
            "theta",
            theta,
            theta > 0.0 && theta <= SINE_THETA_MAX,
            &format!(
                "theta must be in (0, {SINE_THETA_MAX:.6}]: beyond, theta*tan(theta) > 2 and \
                 x*phi(x) is not concave near x = 1 (Assumption 1)"
            ),
        )?;
        Ok(Self { theta })
    }
    /// Frequency `theta`.
    pub fn theta(&self) -> f64 {
        self.theta
    }
}

impl Default for Sine {
    /// `theta = 1`.
    fn default() -> Self {
        Self { theta: 1.0 }
    }
}

impl Regularizer for Cosine {
    fn name(&self) -> String {
        format!("cos(theta={})", number(self.theta))
    }
    fn phi(&self, x: f64) -> f64 {
        (self.theta * x).cos() - self.theta.cos()
    }
    fn phi_tensor(&self, x: Tensor<1>) -> Tensor<1> {
        x.mul_scalar(self.theta).cos().sub_scalar(self.theta.cos())
    }
    fn phi_prime(&self, x: f64) -> f64 {
        -self.theta * (self.theta * x).sin()
    }
    fn f_prime(&self, x: f64) -> f64 {
        let t = self.theta;
        (t * x).cos() - t.cos() - t * x * (t * x).sin()
    }
    fn f_second(&self, x: f64) -> f64 {
        let t = self.theta;
        -2.0 * t * (t * x).sin() - t * t * x * (t * x).cos()
    }
    fn f_prime_at_zero(&self) -> f64 {
        1.0 - self.theta.cos()
    }
}

impl Regularizer for Sine {
    fn name(&self) -> String {
        format!("sin(theta={})", number(self.theta))
    }
    fn phi(&self, x: f64) -> f64 {
        self.theta.sin() - (self.theta * x).sin()
    }
    fn phi_tensor(&self, x: Tensor<1>) -> Tensor<1> {
        x.mul_scalar(self.theta)
            .sin()
            .neg()
            .add_scalar(self.theta.sin())
    }
    fn phi_prime(&self, x: f64) -> f64 {
        -self.theta * (self.theta * x).cos()
    }
    fn f_prime(&self, x: f64) -> f64 {
        let t = self.theta;
        t.sin() - (t * x).sin() - t * x * (t * x).cos()
    }
    fn f_second(&self, x: f64) -> f64 {
        let t = self.theta;
        -2.0 * t * (t * x).cos() + t * t * x * (t * x).sin()
    }
    fn f_prime_at_zero(&self) -> f64 {
        self.theta.sin()
    }
}
