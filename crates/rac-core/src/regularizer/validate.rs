//! A numerical check of Assumption 1 and Assumption 2, on both faces of a regularizer: the
//! paper's `phi` on probabilities `(0, 1]` and its continuous extension on densities
//! `(0, inf)` ([`super::density`]).

use std::fmt;

use super::Regularizer;

/// Which face of a regularizer a condition was checked on.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Face {
    /// `phi` on probabilities in `(0, 1]` (discrete actions, tabular MDPs).
    Probabilities,
    /// The continuous face [`Regularizer::phi_density`] on densities in `(0, e^50]`.
    Densities,
}

impl fmt::Display for Face {
    fn fmt(&self, out: &mut fmt::Formatter<'_>) -> fmt::Result {
        out.write_str(match self {
            Face::Probabilities => "on probabilities (0, 1]",
            Face::Densities => "on densities (the continuous face, phi extended beyond x = 1)",
        })
    }
}

/// One failed condition, with where it fails.
#[derive(Debug, Clone, PartialEq)]
pub enum Violation {
    /// Assumption 1(1), monotonicity: `phi` increases between `x0` and `x1`.
    NotNonIncreasing {
        /// Face checked.
        face: Face,
        /// Left grid point.
        x0: f64,
        /// Right grid point.
        x1: f64,
        /// `phi(x0)`.
        phi0: f64,
        /// `phi(x1)`, above `phi(x0)`.
        phi1: f64,
    },
    /// Assumption 1(2), non-negativity: `phi(1)` must be 0.
    PhiAtOneNotZero {
        /// The value `phi(1)`.
        phi1: f64,
    },
    /// Assumption 1(3), differentiability (checked as finiteness): `phi` or `f'` is not finite.
    NotFinite {
        /// Face checked.
        face: Face,
        /// Point where it fails.
        x: f64,
        /// Which quantity: `phi(x)`, `f'(x)` or `phi~(x)` (the continuous face).
        what: &'static str,
        /// Its value there.
        value: f64,
    },
    /// Assumption 1(4), expected concavity: `f(x) = x phi(x)` is convex near `x`.
    NotConcave {
        /// Face checked.
        face: Face,
        /// Point where it fails.
        x: f64,
        /// The positive second difference (of `f`, or of its slopes on densities).
        second_difference: f64,
    },
    /// Assumption 1(4): `f''(x) >= 0` (not strictly concave) at grid points in `[x0, x1]`.
    NotStrictlyConcave {
        /// Face checked.
        face: Face,
        /// Start of the stretch.
        x0: f64,
        /// End of the stretch.
        x1: f64,
    },
    /// Assumption 2: `x phi(x)` does not go to 0 as `x -> 0+`.
    FAtZeroNotZero {
        /// Point checked (`1e-12`).
        x: f64,
        /// `f(x) = x phi(x)` there.
        f: f64,
    },
}

impl fmt::Display for Violation {
    fn fmt(&self, out: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Violation::NotNonIncreasing {
                face,
                x0,
                x1,
                phi0,
                phi1,
            } => write!(
                out,
                "Assumption 1(1) monotonicity fails {face}: phi must be non-increasing, but \
                 phi({x0:.6e}) = {phi0:.6e} < phi({x1:.6e}) = {phi1:.6e}"
            ),
            Violation::PhiAtOneNotZero { phi1 } => write!(
                out,
                "Assumption 1(2) non-negativity fails: phi(1) must be 0, but phi(1) = {phi1} \
                 (subtract phi(1) from phi)"
            ),
            Violation::NotFinite {
                face,
                x,
                what,
                value,
            } => write!(
                out,
                "Assumption 1(3) differentiability fails {face}: {what} at x = {x:e} is {value}"
            ),
            Violation::NotConcave {
                face,
                x,
                second_difference,
            } => write!(
                out,
                "Assumption 1(4) expected concavity fails {face}: x*phi(x) must be strictly \
                 concave, but it is convex near x = {x:.6e} (second difference \
                 {second_difference:e} > 0)"
            ),
            Violation::NotStrictlyConcave { face, x0, x1 } => write!(
                out,
                "Assumption 1(4) expected concavity fails {face}: x*phi(x) must be strictly \
                 concave, but it is linear on [{x0:.6e}, {x1:.6e}]"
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
    /// The regularizer's name.
    pub name: String,
    /// The conditions it fails.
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

/// `ln x` of the continuous face's grid runs over `[-LOG_DENSITY_MAX, LOG_DENSITY_MAX]`.
pub const LOG_DENSITY_MAX: f64 = 50.0;

/// Step of the continuous face's log-spaced grid in `ln x`.
const LOG_DENSITY_STEP: f64 = 0.05;

/// Assumption 1 on the continuous face [`Regularizer::phi_density`]: finite and non-increasing
/// on a log-spaced grid `x = e^t`, `t` in `[-50, 50]` step 0.05; `x phi~(x)` strictly concave on
/// its points from `x = 1/2` (so across the joint at 1; below, the probability grid checks it).
/// Concavity on the uneven grid is checked on the slopes `s_i = (f_{i+1} - f_i)/(x_{i+1} - x_i)`,
/// which must decrease: a rise above `1e-9 (1 + |s_i| + |s_{i+1}|)` is convexity, and 3
/// consecutive slopes that do not fall by that much are a linear stretch (not strict).
#[allow(clippy::neg_cmp_op_on_partial_ord)]
fn check_densities<R: Regularizer + ?Sized>(reg: &R, violations: &mut Vec<Violation>) {
    let face = Face::Densities;
    let n = (LOG_DENSITY_MAX / LOG_DENSITY_STEP).round() as i64;
    let xs: Vec<f64> = (-n..=n)
        .map(|i| (i as f64 * LOG_DENSITY_STEP).exp())
        .collect();
    let phi: Vec<f64> = xs.iter().map(|&x| reg.phi_density(x)).collect();
    if let Some(i) = phi.iter().position(|v| !v.is_finite()) {
        violations.push(Violation::NotFinite {
            face,
            x: xs[i],
            what: "phi~(x)",
            value: phi[i],
        });
        return;
    }
    if let Some(i) = (0..xs.len() - 1).find(|&i| phi[i + 1] > phi[i] + 1e-10 * (1.0 + phi[i].abs()))
    {
        violations.push(Violation::NotNonIncreasing {
            face,
            x0: xs[i],
            x1: xs[i + 1],
            phi0: phi[i],
            phi1: phi[i + 1],
        });
    }
    let start = xs.iter().position(|&x| x >= 0.5).unwrap_or(0);
    let (xs, phi) = (&xs[start..], &phi[start..]);
    let slopes: Vec<f64> = (0..xs.len() - 1)
        .map(|i| (xs[i + 1] * phi[i + 1] - xs[i] * phi[i]) / (xs[i + 1] - xs[i]))
        .collect();
    let mut flat = 0;
    for i in 0..slopes.len() - 1 {
        let (s0, s1) = (slopes[i], slopes[i + 1]);
        let tol = 1e-9 * (1.0 + s0.abs() + s1.abs());
        if s1 - s0 > tol {
            violations.push(Violation::NotConcave {
                face,
                x: xs[i + 1],
                second_difference: s1 - s0,
            });
            return;
        }
        flat = if !(s1 - s0 < -tol) { flat + 1 } else { 0 };
        if flat >= 3 {
            let end = (i + 1..slopes.len() - 1)
                .find(|&j| slopes[j + 1] - slopes[j] < -tol)
                .unwrap_or(slopes.len() - 1);
            violations.push(Violation::NotStrictlyConcave {
                face,
                x0: xs[i + 1 - flat + 1],
                x1: xs[end],
            });
            return;
        }
    }
}

/// Checks Assumption 1 (phi non-increasing on `(0, 1]`, `phi(1) = 0`, finite `phi` and `f'`,
/// `x phi(x)` strictly concave) and Assumption 2 (`x phi(x) -> 0`) on a uniform grid of 2000
/// intervals plus a log grid down to `1e-12`.
///
/// Tolerances: `|phi(1)| <= 1e-9`; an increase of phi above `1e-10 (1 + |phi|)` between grid
/// points; a second difference of `f` above `1e-12 (1 + max|f|)` (convexity), or
/// `f''(x) >= 0` at 3 consecutive grid points (not strict); Assumption 2 needs `|f(1e-12)| <= 1e-3` or
/// `|f|` strictly decreasing towards 0 with `|f(1e-12)| <= |f(1e-4)| / 2`.
///
/// Then the same conditions of Assumption 1 on the continuous face, the extension
/// [`Regularizer::phi_density`] on densities up to `e^50` (see `check_densities`); each
/// violation names its [`Face`] and the point.
// The negated comparisons are deliberate: a NaN must count as a violation.
#[allow(clippy::neg_cmp_op_on_partial_ord)]
pub fn validate<R: Regularizer + ?Sized>(reg: &R) -> Result<(), AssumptionError> {
    let mut violations = Vec::new();
    let uniform: Vec<f64> = (1..=GRID).map(|i| i as f64 / GRID as f64).collect();
    let near_zero: Vec<f64> = (4..=12).rev().map(|e| 10f64.powi(-e)).collect();
    check_finite(reg, &near_zero, &uniform, &mut violations);
    // (2) phi(1) = 0.
    let phi1 = reg.phi(1.0);
    if !(phi1.abs() <= 1e-9) {
        violations.push(Violation::PhiAtOneNotZero { phi1 });
    }
    check_non_increasing(reg, &near_zero, &uniform, &mut violations);
    check_concave(reg, &uniform, &mut violations);
    check_strictly_concave(reg, &uniform, &mut violations);
    check_f_at_zero(reg, &near_zero, &mut violations);
    check_densities(reg, &mut violations);

    if violations.is_empty() {
        Ok(())
    } else {
        Err(AssumptionError {
            name: reg.name(),
            violations,
        })
    }
}

/// (3) `phi` and `f'` finite on both grids (the first point where one is not).
fn check_finite<R: Regularizer + ?Sized>(
    reg: &R,
    near_zero: &[f64],
    uniform: &[f64],
    violations: &mut Vec<Violation>,
) {
    for &x in near_zero.iter().chain(uniform) {
        for (what, value) in [("phi(x)", reg.phi(x)), ("f'(x)", reg.f_prime(x))] {
            if !value.is_finite() {
                violations.push(Violation::NotFinite {
                    face: Face::Probabilities,
                    x,
                    what,
                    value,
                });
                return;
            }
        }
    }
}

/// (1) `phi` non-increasing over both grids (the first pair that rises).
fn check_non_increasing<R: Regularizer + ?Sized>(
    reg: &R,
    near_zero: &[f64],
    uniform: &[f64],
    violations: &mut Vec<Violation>,
) {
    let grid: Vec<f64> = near_zero.iter().chain(uniform).copied().collect();
    for w in grid.windows(2) {
        let (p0, p1) = (reg.phi(w[0]), reg.phi(w[1]));
        if p1 > p0 + 1e-10 * (1.0 + p0.abs()) {
            violations.push(Violation::NotNonIncreasing {
                face: Face::Probabilities,
                x0: w[0],
                x1: w[1],
                phi0: p0,
                phi1: p1,
            });
            return;
        }
    }
}

/// (4) concavity of `f` on the uniform grid (with `f(0) = 0` as its first point): no second
/// difference above `1e-12 (1 + max|f|)`.
fn check_concave<R: Regularizer + ?Sized>(
    reg: &R,
    uniform: &[f64],
    violations: &mut Vec<Violation>,
) {
    let f: Vec<f64> = std::iter::once(0.0)
        .chain(uniform.iter().map(|&x| reg.f(x)))
        .collect();
    let scale = 1.0 + f.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    for i in 1..f.len() - 1 {
        let d2 = f[i - 1] - 2.0 * f[i] + f[i + 1];
        if d2 > 1e-12 * scale {
            violations.push(Violation::NotConcave {
                face: Face::Probabilities,
                x: i as f64 / GRID as f64,
                second_difference: d2,
            });
            return;
        }
    }
}

/// (4), strictness: `f'' < 0` on the grid, except at isolated points (`f''` may vanish at a
/// point, e.g. at `x = 1`, and `f` stays strictly concave); 3 consecutive points with
/// `f'' >= 0` count, unless [`check_concave`] already found `f` not concave.
#[allow(clippy::neg_cmp_op_on_partial_ord)]
fn check_strictly_concave<R: Regularizer + ?Sized>(
    reg: &R,
    uniform: &[f64],
    violations: &mut Vec<Violation>,
) {
    let mut run: Vec<f64> = Vec::new();
    for &x in uniform {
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
                violations.push(Violation::NotStrictlyConcave {
                    face: Face::Probabilities,
                    x0: run[0],
                    x1,
                });
            }
            return;
        }
    }
}

/// Assumption 2: `f(x) -> 0` as `x -> 0+` (`near_zero` runs from 1e-4 down to 1e-12):
/// `|f(1e-12)| <= 1e-3`, or `|f|` strictly decreasing towards 0 with
/// `|f(1e-12)| <= |f(1e-4)| / 2`.
#[allow(clippy::neg_cmp_op_on_partial_ord)]
fn check_f_at_zero<R: Regularizer + ?Sized>(
    reg: &R,
    near_zero: &[f64],
    violations: &mut Vec<Violation>,
) {
    let fz: Vec<f64> = near_zero.iter().rev().map(|&x| reg.f(x).abs()).collect();
    let last = *fz.last().expect("non-empty grid");
    let decreasing = fz.windows(2).all(|w| w[1] < w[0]) && last <= 0.5 * fz[0];
    if !(last <= 1e-3 || decreasing) {
        violations.push(Violation::FAtZeroNotZero {
            x: 1e-12,
            f: reg.f(1e-12),
        });
    }
}
