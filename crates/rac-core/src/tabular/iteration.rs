//! Regularized value iteration, regularized policy iteration (RPI, Appendix F) and the
//! unregularized optimum.

use super::evaluation::{
    bellman_residual, evaluate_policy, improve, q_from_v, regularized_bellman,
};
use super::{sparsity, TabularMdp};
use crate::greedy::GreedyError;
use crate::regularizer::{Regularizer, Shannon};

/// Options of [`regularized_policy_iteration`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RpiOptions {
    /// At most this many improvement steps (the paper runs 500).
    pub max_iterations: usize,
    /// Stop once an improvement step changes the policy by at most `tol` (max norm), or the
    /// values by at most `1e-12 (1 + ||V||_inf)`, or the policy change is below 1e-6 and has
    /// not halved for 3 steps (the floating-point floor: it grows like `1/lambda`, e.g. ~5e-8
    /// for sparsemax on the gridworld at lambda = 1e-3, gamma = 0.99). Policy iteration
    /// converges quadratically, so each test means the iterate is at that floor.
    pub tol: f64,
}

impl Default for RpiOptions {
    fn default() -> Self {
        Self {
            max_iterations: 500,
            tol: 1e-9,
        }
    }
}

/// A solved tabular problem: the policy (row-major `[S][A]`), its regularized values, the
/// iterations used, Definition 1's sparsity and `||T_lambda V - V||_inf`.
#[derive(Debug, Clone, PartialEq)]
pub struct TabularSolution {
    /// The policy `pi(a|s)`, row-major `[S][A]`.
    pub policy: Vec<f64>,
    /// Regularized values `V(s)`, `[S]`: `V^pi_lambda` for RPI, the last iterate for value iteration.
    pub v: Vec<f64>,
    /// `Q(s, a) = r(s, a) + gamma sum_s' P(s'|s, a) V(s')` from `v`, row-major `[S][A]`.
    pub q: Vec<f64>,
    /// Improvement (RPI) or Bellman (value iteration) steps taken.
    pub iterations: usize,
    /// Definition 1's sparsity of `policy`.
    pub sparsity: f64,
    /// `||T_lambda V - V||_inf` at `v`.
    pub bellman_residual: f64,
    /// The RPI iterates `pi_0 (uniform), pi_1, ...` (empty for value iteration).
    pub iterates: Vec<Vec<f64>>,
}

/// Regularized policy iteration (Appendix F): from the uniform policy, alternate exact
/// evaluation of `Q^pi_lambda` (eq. (16)-(17), by [`evaluate_policy`]) and the improvement
/// `pi_new(.|s) = argmax_pi E_{a~pi}[Q^{pi_old}_lambda(s, a) + lambda phi(pi(a|s))]` (eq. (18),
/// the greedy step of Theorem 1). Lemma 7 (Appendix G): `Q^{pi_k}_lambda` increases monotonically; Theorem 6:
/// the iterates converge to `pi*_lambda`.
pub fn regularized_policy_iteration(
    mdp: &TabularMdp,
    reg: &(impl Regularizer + ?Sized),
    lambda: f64,
    options: RpiOptions,
) -> Result<TabularSolution, GreedyError> {
    let (ns, na) = (mdp.n_states(), mdp.n_actions());
    let mut policy = vec![1.0 / na as f64; ns * na];
    let mut v = evaluate_policy(mdp, reg, lambda, &policy);
    let mut iterates = vec![policy.clone()];
    let mut iterations = 0;
    let (mut best_dpi, mut stalled) = (f64::INFINITY, 0);
    while iterations < options.max_iterations {
        let q = q_from_v(mdp, &v);
        let next = improve(reg, &q, na, lambda)?;
        let v_next = evaluate_policy(mdp, reg, lambda, &next);
        iterations += 1;
        let dpi = max_abs_diff(&next, &policy);
        let dv = max_abs_diff(&v_next, &v);
        let scale = 1.0 + v_next.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
        policy = next;
        v = v_next;
        iterates.push(policy.clone());
        if dpi < 0.5 * best_dpi {
            (best_dpi, stalled) = (dpi, 0);
        } else {
            stalled += 1;
        }
        if dpi <= options.tol || dv <= 1e-12 * scale || (dpi <= 1e-6 && stalled >= 3) {
            break;
        }
    }
    finish(mdp, reg, lambda, policy, v, iterations, iterates)
}

/// Regularized value iteration: `V <- T_lambda V` (eq. (7)) from `V = 0`, a gamma-contraction
/// (Lemma 5), until `||T_lambda V - V||_inf <= tol (1 - gamma)` or `max_iterations`.
pub fn regularized_value_iteration(
    mdp: &TabularMdp,
    reg: &(impl Regularizer + ?Sized),
    lambda: f64,
    tol: f64,
    max_iterations: usize,
) -> Result<TabularSolution, GreedyError> {
    let mut v = vec![0.0; mdp.n_states()];
    let mut policy = Vec::new();
    let mut iterations = 0;
    while iterations < max_iterations {
        let (tv, pi) = regularized_bellman(mdp, reg, lambda, &v)?;
        iterations += 1;
        let delta = max_abs_diff(&tv, &v);
        v = tv;
        policy = pi;
        if delta <= tol * (1.0 - mdp.gamma()) {
            break;
        }
    }
    finish(mdp, reg, lambda, policy, v, iterations, Vec::new())
}

fn finish(
    mdp: &TabularMdp,
    reg: &(impl Regularizer + ?Sized),
    lambda: f64,
    policy: Vec<f64>,
    v: Vec<f64>,
    iterations: usize,
    iterates: Vec<Vec<f64>>,
) -> Result<TabularSolution, GreedyError> {
    let q = q_from_v(mdp, &v);
    Ok(TabularSolution {
        sparsity: sparsity(&policy),
        bellman_residual: bellman_residual(mdp, reg, lambda, &v)?,
        policy,
        v,
        q,
        iterations,
        iterates,
    })
}

/// The unregularized optimal values `V*` by exact (Howard) policy iteration: evaluate the
/// deterministic policy by LU, switch to an action that improves `Q` by more than 1e-12, stop
/// when none does (finitely many steps; the result solves `V = T V` to rounding).
pub fn optimal_values(mdp: &TabularMdp) -> Vec<f64> {
    let (ns, na) = (mdp.n_states(), mdp.n_actions());
    let mut choice = vec![0usize; ns];
    loop {
        let mut policy = vec![0.0; ns * na];
        for (s, a) in choice.iter().enumerate() {
            policy[s * na + a] = 1.0;
        }
        let v = evaluate_policy(mdp, &Shannon, 0.0, &policy);
        let q = q_from_v(mdp, &v);
        let mut changed = false;
        for s in 0..ns {
            let row = &q[s * na..(s + 1) * na];
            let (best, best_q) =
                row.iter()
                    .enumerate()
                    .fold((choice[s], row[choice[s]]), |acc, (a, qa)| {
                        if *qa > acc.1 {
                            (a, *qa)
                        } else {
                            acc
                        }
                    });
            if best_q > row[choice[s]] + 1e-12 * (1.0 + best_q.abs()) {
                choice[s] = best;
                changed = true;
            }
        }
        if !changed {
            return v;
        }
    }
}

pub(crate) fn max_abs_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).fold(0.0, |m, (x, y)| m.max((x - y).abs()))
}
