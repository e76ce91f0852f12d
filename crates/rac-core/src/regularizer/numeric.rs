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

/// Solves `f_prime(x) = y` for `x` in `[0, 1]` where `f_prime` is strictly decreasing, by
/// Newton's method safeguarded by bisection (`f_second` is the derivative of `f_prime`).
///
/// Returns 0 when `y >= f_prime_zero` (the action is cut off, Theorem 1) and 1 when
/// `y <= f_prime(1)`; this clamped inverse is what the greedy step needs. Converges to
/// `|hi - lo| <= 1e-15` or `|f_prime(x) - y| <= 1e-14 (1 + |y|)`.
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
        if hi - lo <= 1e-15 {
            break;
        }
        let slope = f_second(x);
        let newton = x - r / slope;
        x = if slope.is_finite() && slope < 0.0 && newton > lo && newton < hi {
            newton
        } else {
            0.5 * (lo + hi)
        };
    }
    0.5 * (lo + hi)
}
