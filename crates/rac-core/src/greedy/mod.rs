//! The regularized greedy step of Theorem 1 and Lemma 1.
//!
//! For action values `q` in `R^|A|` and `lambda > 0`, the maximizer of
//! `sum_a pi(a) (q_a + lambda phi(pi(a)))` over the simplex is (Theorem 1, eq. (5))
//!
//! ```text
//! pi(a) = max{ g((mu - q_a) / lambda), 0 },   g = (f')^{-1},
//! ```
//!
//! with `mu` the unique root of `sum_a pi(a) = 1` (Lemma 1), and the maximum is the smoothed
//! max `T_lambda = sum_a pi(a) (q_a + lambda phi(pi(a))) = sum_a pi(a) q_a + lambda sum_a f(pi(a))`
//! (eq. (7)). The KKT conditions (Appendix B, eq. (14)): `q_a + lambda f'(pi(a)) = mu` on the
//! support, `q_a <= mu - lambda f'(0)` off it.

mod closed_form;
mod generic;

pub use closed_form::{entmax_bisection, softmax_step, sparsemax_step};
pub use generic::greedy_generic;

use rayon::prelude::*;

use crate::regularizer::{ClosedForm, Regularizer};

/// The solution of one regularized greedy step.
#[derive(Debug, Clone, PartialEq)]
pub struct GreedyStep {
    /// `pi(a)`, non-negative, summing to 1; exact zeros off the support.
    pub policy: Vec<f64>,
    /// The normalization `mu` of Theorem 1.
    pub mu: f64,
    /// The smoothed max `T_lambda = sum_a pi(a) (q_a + lambda phi(pi(a)))`.
    pub value: f64,
}

/// Bad input to the greedy step.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum GreedyError {
    /// `lambda` is not positive and finite (the value given).
    #[error("lambda must be > 0 and finite, got {0} (lambda = 0 is the unregularized argmax)")]
    BadLambda(f64),
    /// `q` is empty (or `n_actions` is 0).
    #[error("q must hold at least one action value")]
    EmptyQ,
    /// An action value is NaN or infinite.
    #[error("q must be finite, but q[{index}] = {value}")]
    NonFiniteQ {
        /// The action `a` with the bad value.
        index: usize,
        /// The value `q[a]`.
        value: f64,
    },
    /// The spread `q_max - q_min`, or the spread over lambda, overflows f64: the step's
    /// arithmetic (`(q_a - mu) / lambda`) would not be finite.
    #[error("(q_max - q_min) / lambda = {spread:e} / {lambda:e} is not a finite number: at such a lambda the step is the argmax (Theorem 3); raise lambda or scale q down")]
    Overflow {
        /// `q_max - q_min`.
        spread: f64,
        /// The `lambda` given.
        lambda: f64,
    },
    /// A batch whose length is not a multiple of the number of actions.
    #[error("q has {len} values, which is not a multiple of the {n_actions} actions")]
    RaggedBatch {
        /// Length of the flat `q`.
        len: usize,
        /// Number of actions `|A|` per state.
        n_actions: usize,
    },
}

pub(crate) fn check_input(q: &[f64], lambda: f64) -> Result<(), GreedyError> {
    if !(lambda > 0.0 && lambda.is_finite()) {
        return Err(GreedyError::BadLambda(lambda));
    }
    if q.is_empty() {
        return Err(GreedyError::EmptyQ);
    }
    if let Some((index, &value)) = q.iter().enumerate().find(|(_, v)| !v.is_finite()) {
        return Err(GreedyError::NonFiniteQ { index, value });
    }
    let (lo, hi) = q
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &v| {
            (l.min(v), h.max(v))
        });
    let spread = hi - lo;
    // A margin of 1e3 below f64::MAX leaves room for the solvers' sums of such ratios.
    if !(spread / lambda * 1e3).is_finite() {
        return Err(GreedyError::Overflow { spread, lambda });
    }
    Ok(())
}

/// The greedy step of Theorem 1 for any regularizer: its closed form when it has one
/// (softmax, sparsemax, entmax bisection), else the exact generic solver.
pub fn greedy_step(
    reg: &(impl Regularizer + ?Sized),
    q: &[f64],
    lambda: f64,
) -> Result<GreedyStep, GreedyError> {
    match reg.closed_form() {
        ClosedForm::Softmax { scale } => softmax_step(q, lambda * scale),
        ClosedForm::Sparsemax { k } => sparsemax_step(q, lambda, k),
        ClosedForm::Entmax { k, q: index } => entmax_bisection(q, lambda, k, index),
        ClosedForm::None => greedy_generic(reg, q, lambda),
    }
}

/// The greedy step for many states at once: `q` is row-major `[n_states][n_actions]`. States
/// are solved in parallel.
pub fn greedy_step_batch(
    reg: &(impl Regularizer + ?Sized),
    q: &[f64],
    n_actions: usize,
    lambda: f64,
) -> Result<Vec<GreedyStep>, GreedyError> {
    if n_actions == 0 {
        return Err(GreedyError::EmptyQ);
    }
    if !q.len().is_multiple_of(n_actions) {
        return Err(GreedyError::RaggedBatch {
            len: q.len(),
            n_actions,
        });
    }
    q.par_chunks(n_actions)
        .map(|row| greedy_step(reg, row, lambda))
        .collect()
}

/// `T_lambda` for a given policy: `sum_a pi(a) q_a + lambda sum_a f(pi(a))`.
pub(crate) fn smoothed_value(
    reg: &(impl Regularizer + ?Sized),
    q: &[f64],
    policy: &[f64],
    lambda: f64,
) -> f64 {
    q.iter()
        .zip(policy)
        .map(|(qa, p)| p * qa + lambda * reg.f(*p))
        .sum()
}

/// The bracket of Lemma 1 for `mu`, tightened: with `q_max = max_a q_a`,
/// `h(mu) = sum_a max{g((mu - q_a)/lambda), 0}` satisfies `h(lo) >= 1 >= h(hi)` for
/// `lo = max(q_min + lambda f'(1/|A|), q_max + lambda f'(1))` and `hi = q_max + lambda f'(1/|A|)`
/// (at `lo` either every action has `pi >= 1/|A|` or the best one has `pi = 1`; at `hi` every
/// action has `pi <= 1/|A|`). Lemma 1's own bracket `(q_min + lambda f'(1), q_max + lambda f'(0))`
/// contains it.
pub(crate) fn mu_bracket(f_prime: impl Fn(f64) -> f64, q: &[f64], lambda: f64) -> (f64, f64) {
    let n = q.len() as f64;
    let q_max = q.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let q_min = q.iter().copied().fold(f64::INFINITY, f64::min);
    let fu = f_prime(1.0 / n);
    let lo = (q_min + lambda * fu).max(q_max + lambda * f_prime(1.0));
    let hi = q_max + lambda * fu;
    (lo.min(hi), hi)
}
