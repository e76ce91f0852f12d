//! A numerical check of Assumption 1 and Assumption 2.

use std::fmt;

use super::Regularizer;

/// One failed condition, with where it fails.
#[derive(Debug, Clone, PartialEq)]
pub enum Violation {
    /// Assumption 1(1), monotonicity: `phi` increases between `x0` and `x1`.
    NotNonIncreasing {
        x0: f64,
        x1: f64,
        phi0: f64,
        phi1: f64,
    },
    /// Assumption 1(2), non-negativity: `phi(1)` must be 0.
    PhiAtOneNotZero { phi1: f64 },
    /// Assumption 1(3), differentiability (checked as finiteness): `phi` or `f'` is not finite.
    NotFinite {
        x: f64,
        what: &'static str,
        value: f64,
    },
    /// Assumption 1(4), expected concavity: `f(x) = x phi(x)` is convex near `x`.
    NotConcave { x: f64, second_difference: f64 },
    /// Assumption 1(4): `f''(x) >= 0` (not strictly concave) at grid points in `[x0, x1]`.
    NotStrictlyConcave { x0: f64, x1: f64 },
    /// Assumption 2: `x phi(x)` does not go to 0 as `x -> 0+`.
    FAtZeroNotZero { x: f64, f: f64 },
}

impl fmt::Display for Violation {
    fn fmt(&self, out: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Violation::NotNonIncreasing { x0, x1, phi0, phi1 } => write!(
                out,
                "Assumption 1(1) monotonicity fails: phi must be non-increasing on (0, 1], but \
                 phi({x0:.4}) = {phi0:.6} < phi({x1:.4}) = {phi1:.6}"
            ),
            Violation::PhiAtOneNotZero { phi1 } => write!(
                out,
                "Assumption 1(2) non-negativity fails: phi(1) must be 0, but phi(1) = {phi1} \
                 (subtract phi(1) from phi)"
            ),
            Violation::NotFinite { x, what, value } => write!(
                out,
                "Assumption 1(3) differentiability fails: {what} at x = {x:e} is {value}"
            ),
            Violation::NotConcave {
                x,
                second_difference,
            } => write!(
                out,
                "Assumption 1(4) expected concavity fails: x*phi(x) must be strictly concave, but \
                 it is convex near x = {x:.4} (second difference {second_difference:e} > 0)"
            ),
            Violation::NotStrictlyConcave { x0, x1 } => write!(
                out,
                "Assumption 1(4) expected concavity fails: x*phi(x) must be strictly concave, but \
                 f''(x) >= 0 at points of [{x0:.4}, {x1:.4}]"
            ),
            Violation::FAtZeroNotZero { x, f } => write!(
                out,
                "Assumption 2 fails: x*phi(x) must tend to 0 as x -> 0+, but x*phi(x) = {f:e} at \
                 x = {x:e}"
            ),
        }
    }
}

/// Every condition of Assumptions 1 and 2 that a regularizer fails.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub struct AssumptionError {
    pub name: String,
    pub violations: Vec<Violation>,
}

impl fmt::Display for AssumptionError {
    fn fmt(&self, out: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            out,
            "regularizer {} violates the paper's assumptions:",
            self.name
        )?;
        for v in &self.violations {
            write!(out, "\n  - {v}")?;
        }
        Ok(())
    }
}

/// Number of grid intervals on `(0, 1]` used by the check.
const GRID: usize = 2000;

/// Checks Assumption 1 (phi non-increasing on `(0, 1]`, `phi(1) = 0`, finite `phi` and `f'`,
/// `x phi(x)` strictly concave) and Assumption 2 (`x phi(x) -> 0`) on a uniform grid of 2000
/// intervals plus a log grid down to `1e-12`.
///
/// Tolerances: `|phi(1)| <= 1e-9`; an increase of phi above `1e-10 (1 + |phi|)` between grid
/// points; a second difference of `f` above `1e-12 (1 + max|f|)` (convexity), or
/// `f''(x) >= 0` at 3 consecutive grid points (not strict); Assumption 2 needs `|f(1e-12)| <= 1e-3` or
/// `|f|` strictly decreasing towards 0 with `|f(1e-12)| <= |f(1e-4)| / 2`.
// The negated comparisons are deliberate: a NaN must count as a violation.
#[allow(clippy::neg_cmp_op_on_partial_ord)]
pub fn validate<R: Regularizer + ?Sized>(reg: &R) -> Result<(), AssumptionError> {
    let mut violations = Vec::new();
    let uniform: Vec<f64> = (1..=GRID).map(|i| i as f64 / GRID as f64).collect();
    let near_zero: Vec<f64> = (4..=12).rev().map(|e| 10f64.powi(-e)).collect();

    // (3) finiteness, on both grids.
    for &x in near_zero.iter().chain(&uniform) {
        for (what, value) in [("phi(x)", reg.phi(x)), ("f'(x)", reg.f_prime(x))] {
            if !value.is_finite() {
                violations.push(Violation::NotFinite { x, what, value });
                break;
            }
        }
        if !violations.is_empty() {
            break;
        }
    }

    // (2) phi(1) = 0.
    let phi1 = reg.phi(1.0);
    if !(phi1.abs() <= 1e-9) {
        violations.push(Violation::PhiAtOneNotZero { phi1 });
    }

    // (1) non-increasing.
    let grid: Vec<f64> = near_zero.iter().chain(&uniform).copied().collect();
    for w in grid.windows(2) {
        let (p0, p1) = (reg.phi(w[0]), reg.phi(w[1]));
        if p1 > p0 + 1e-10 * (1.0 + p0.abs()) {
            violations.push(Violation::NotNonIncreasing {
                x0: w[0],
                x1: w[1],
                phi0: p0,
                phi1: p1,
            });
            break;
        }
    }

    // (4) strict concavity of f on the uniform grid (with f(0) = 0 as its first point).
    let f: Vec<f64> = std::iter::once(0.0)
        .chain(uniform.iter().map(|&x| reg.f(x)))
        .collect();
    let scale = 1.0 + f.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    for i in 1..f.len() - 1 {
        let d2 = f[i - 1] - 2.0 * f[i] + f[i + 1];
        if d2 > 1e-12 * scale {
            violations.push(Violation::NotConcave {
                x: i as f64 / GRID as f64,
                second_difference: d2,
            });
            break;
        }
    }
    // Strictness: f'' < 0 on the grid, except at isolated points (f'' may vanish at a point,
    // e.g. at x = 1, and f stays strictly concave); 3 consecutive points with f'' >= 0 count.
    let mut run: Vec<f64> = Vec::new();
    for &x in &uniform {
        if reg.f_second(x) < 0.0 {
            run.clear();
            continue;
        }
        run.push(x);
        if run.len() >= 3 {
            if !violations
                .iter()
                .any(|v| matches!(v, Violation::NotConcave { .. }))
            {
                let x1 = uniform
                    .iter()
                    .copied()
                    .skip_while(|u| *u < x)
                    .take_while(|u| !(reg.f_second(*u) < 0.0))
                    .last()
                    .unwrap_or(x);
                violations.push(Violation::NotStrictlyConcave { x0: run[0], x1 });
            }
            break;
        }
    }

    // Assumption 2: f(x) -> 0 as x -> 0+ (near_zero runs from 1e-4 down to 1e-12).
    let fz: Vec<f64> = near_zero.iter().rev().map(|&x| reg.f(x).abs()).collect();
    let last = *fz.last().expect("non-empty grid");
    let decreasing = fz.windows(2).all(|w| w[1] < w[0]) && last <= 0.5 * fz[0];
    if !(last <= 1e-3 || decreasing) {
        violations.push(Violation::FAtZeroNotZero {
            x: 1e-12,
            f: reg.f(1e-12),
        });
    }

    if violations.is_empty() {
        Ok(())
    } else {
        Err(AssumptionError {
            name: reg.name(),
            violations,
        })
    }
}
