//! Tabular regularized MDPs: the model, the paper's generators (Appendix H.1), exact policy
//! evaluation, regularized value iteration and regularized policy iteration (Appendix F).

mod evaluation;
mod generators;
mod iteration;
mod mdp;

pub use evaluation::{bellman_residual, evaluate_policy, q_from_v, regularized_bellman};
pub use generators::{gridworld, gridworld_state, random_mdp, GridAction, RandomMdpConfig};
pub use iteration::{
    optimal_values, regularized_policy_iteration, regularized_value_iteration, RpiOptions,
    TabularSolution,
};
pub use mdp::{MdpError, TabularMdp};

/// Definition 1: the fraction of state-action pairs with nonzero probability,
/// `|{(s, a): pi(a|s) != 0}| / (|S| |A|)`; a policy is `delta`-sparse when this is `<= delta`.
/// `1/|A| <= delta <= 1`, and 1 means no sparsity.
pub fn sparsity(policy: &[f64]) -> f64 {
    if policy.is_empty() {
        return 1.0;
    }
    policy.iter().filter(|p| **p != 0.0).count() as f64 / policy.len() as f64
}
