//! Exact policy evaluation and the regularized Bellman operators.

use nalgebra::{DMatrix, DVector};

use super::TabularMdp;
use crate::greedy::GreedyError;
use crate::regularizer::Regularizer;

/// Exact regularized policy evaluation (Appendix H.1): solves
/// `(I - gamma P^pi) V = r^pi + lambda H_phi(pi)` by LU decomposition, where
/// `P^pi(s, s') = sum_a pi(a|s) P(s'|s, a)`, `r^pi(s) = sum_a pi(a|s) r(s, a)` and
/// `H_phi(pi)(s) = sum_a f(pi(a|s))` with `f(x) = x phi(x)`. With `lambda = 0` (or no
/// regularizer) this is the unregularized `V^pi`.
///
/// `policy` is row-major `[S][A]`.
pub fn evaluate_policy(
    mdp: &TabularMdp,
    reg: &(impl Regularizer + ?Sized),
    lambda: f64,
    policy: &[f64],
) -> Vec<f64> {
    let (ns, na) = (mdp.n_states(), mdp.n_actions());
    assert_eq!(policy.len(), ns * na, "policy must be [S][A]");
    let mut a_mat = DMatrix::<f64>::identity(ns, ns);
    let mut b = DVector::<f64>::zeros(ns);
    for s in 0..ns {
        for a in 0..na {
            let p = policy[s * na + a];
            if p == 0.0 {
                continue;
            }
            b[s] += p * mdp.r(s, a);
            if lambda != 0.0 {
                b[s] += lambda * reg.f(p);
            }
            for (next, prob) in mdp.p(s, a).iter().enumerate() {
                a_mat[(s, next)] -= mdp.gamma() * p * prob;
            }
        }
    }
    a_mat
        .lu()
        .solve(&b)
        .expect("I - gamma P^pi is invertible for gamma < 1")
        .iter()
        .copied()
        .collect()
}

/// `Q(s, a) = r(s, a) + gamma sum_s' P(s'|s, a) V(s')` (eq. (4)), row-major `[S][A]`.
pub fn q_from_v(mdp: &TabularMdp, v: &[f64]) -> Vec<f64> {
    let (ns, na) = (mdp.n_states(), mdp.n_actions());
    let mut q = Vec::with_capacity(ns * na);
    for s in 0..ns {
        for a in 0..na {
            let ev: f64 = mdp.p(s, a).iter().zip(v).map(|(p, vn)| p * vn).sum();
            q.push(mdp.r(s, a) + mdp.gamma() * ev);
        }
    }
    q
}

/// The regularized Bellman optimality operator (eq. (7)):
/// `T_lambda V(s) = max_pi sum_a pi(a|s) (Q(s, a) + lambda phi(pi(a|s)))` with
/// `Q = r + gamma P V`; returns `(T_lambda V, greedy policy)`.
pub fn regularized_bellman(
    mdp: &TabularMdp,
    reg: &(impl Regularizer + ?Sized),
    lambda: f64,
    v: &[f64],
) -> Result<(Vec<f64>, Vec<f64>), GreedyError> {
    let q = q_from_v(mdp, v);
    let steps = crate::greedy::greedy_step_batch(reg, &q, mdp.n_actions(), lambda)?;
    let values = steps.iter().map(|s| s.value).collect();
    let policy = steps.into_iter().flat_map(|s| s.policy).collect();
    Ok((values, policy))
}

/// `||T_lambda V - V||_inf`: zero exactly at the regularized optimum `V*_lambda`.
pub fn bellman_residual(
    mdp: &TabularMdp,
    reg: &(impl Regularizer + ?Sized),
    lambda: f64,
    v: &[f64],
) -> Result<f64, GreedyError> {
    let (tv, _) = regularized_bellman(mdp, reg, lambda, v)?;
    Ok(tv.iter().zip(v).fold(0.0, |m, (a, b)| m.max((a - b).abs())))
}

/// Per-state greedy step over `Q` (used by policy improvement).
pub(crate) fn improve(
    reg: &(impl Regularizer + ?Sized),
    q: &[f64],
    n_actions: usize,
    lambda: f64,
) -> Result<Vec<f64>, GreedyError> {
    let steps = crate::greedy::greedy_step_batch(reg, q, n_actions, lambda)?;
    Ok(steps.into_iter().flat_map(|s| s.policy).collect())
}
