//! Numerical defaults for the scalar face of a [`Regularizer`](super::Regularizer): derivatives by
//! Richardson-extrapolated central differences and the inverse of a decreasing function by
//! safeguarded Newton. Built-in regularizers override them with closed forms; user regularizers
//! that only give `phi` get these.

/// Derivative of `h` at `x` by Richardson-extrapolated central differences (error O(h^4)).
///
/// The step is kept inside `(0, inf)` so that functions defined on `(0, 1]` are never evaluated
/// at or below zero; near `x = 1` the points slightly above 1 are used, which every regularizer
/// that extends smoothly past 1 accepts.
pub fn derivative(h: impl Fn(f64) -> f64, x: f64) -> f64 {
    let step = (1e-3 * x.abs().max(1e-3))
        .min(0.25 * x.abs())
        .max(f64::MIN_POSITIVE);
    let d = |s: f64| (h(x + s) - h(x - s)) / (2.0 * s);
    let (d1, d2) = (d(step), d(step / 2.0));
    (4.0 * d2 - d1) / 3.0
}

/// Roots below this are reported as this value by [`invert_decreasing`].
pub const TINY: f64 = 1e-300;

/// Solves `f_prime(x) = y` for `x` in `[0, 1]` where `f_prime` is strictly decreasing, by
/// Newton's method safeguarded by bisection (`f_second` is the derivative of `f_prime`).
///
/// Returns 0 when `y >= f_prime_zero` (the action is cut off, Theorem 1) and 1 when
/// `y <= f_prime(1)`; this clamped inverse is what the greedy step needs. Converges to
/// `hi - lo <= 1e-15 hi` (relative, so tiny roots such as shannon's `e^{-y-1}` keep their
/// digits) or `|f_prime(x) - y| <= 1e-14 (1 + |y|)`. While the bracket spans several orders of
/// magnitude the fallback step is the geometric mean of its ends, so a root near 0 is reached
/// in O(log log) steps rather than by 50 halvings.
pub fn invert_decreasing(
    f_prime: impl Fn(f64) -> f64,
    f_second: impl Fn(f64) -> f64,
    f_prime_zero: f64,
    y: f64,
) -> f64 {
    if y.is_nan() {
        return f64::NAN;
    }
    if y >= f_prime_zero {
        return 0.0;
    }
    if y <= f_prime(1.0) {
        return 1.0;
    }
    if f_prime(TINY) <= y {
        // The root is below 1e-300: report TINY, which is positive (Theorem 2: an infinite
        // f'(0) never gives an exact zero) and within 1e-300 of the true value.
        return TINY;
    }
    let (mut lo, mut hi) = (0.0_f64, 1.0_f64);
    let mut x = 0.5;
    for _ in 0..200 {
        let r = f_prime(x) - y;
        if r.abs() <= 1e-14 * (1.0 + y.abs()) {
            return x;
        }
        // f_prime decreasing: r > 0 means x is left of the root.
        if r > 0.0 {
            lo = x;
        } else {
            hi = x;
        }
        if hi - lo <= 1e-15 * hi {
            break;
        }
        let slope = f_second(x);
        // Near 0 take the Newton step in log x (exact in one step for shannon, f' = -ln x - 1).
        let newton = if lo < 1e-3 * hi {
            (x.ln() - r / (x * slope)).exp()
        } else {
            x - r / slope
        };
        x = if slope.is_finite() && slope < 0.0 && newton > lo && newton < hi {
            newton
        } else if lo < 1e-3 * hi {
            (lo.max(TINY) * hi).sqrt()
        } else {
            0.5 * (lo + hi)
        };
    }
    0.5 * (lo + hi)
}
