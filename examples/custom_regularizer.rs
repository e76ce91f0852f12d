//! A custom regularizer plugged into rac as a library, from its definition to a tabular solve.
//!
//! `phi(x) = (1 - x)^2 / 2 + (1 - x)`: non-increasing, `phi(1) = 0`, and
//! `x phi(x)` is strictly concave on (0, 1], with `f'(0) = phi(0) = 3/2` finite, so it can give
//! sparse policies (Theorem 2). Only `name`, `phi` and `phi_tensor` are written: derivatives,
//! the inverse `g` and `f'(0)` come from the trait's numerical defaults.
//!
//! Run: `cargo run -p rac-core --example custom_regularizer`

use anyhow::Result;
use rac_core::greedy_step;
use rac_core::regularizer::{Regularizer, RegularizerExt};
use rac_core::tabular::{gridworld, optimal_values, regularized_policy_iteration, RpiOptions};

#[path = "half_square.rs"]
mod half_square;
use half_square::HalfSquare;

pub fn main() -> Result<()> {
    let reg = HalfSquare;
    // 1. Check Assumptions 1 and 2 (a bad phi gets an error naming the failed condition).
    reg.validate()?;
    println!(
        "{}: f'(0) = {:.4}, can be sparse: {}",
        reg.name(),
        reg.f_prime_at_zero(),
        reg.can_be_sparse()
    );

    // 2. One greedy step (Theorem 1).
    let step = greedy_step(&reg, &[1.0, 0.9, 0.2], 0.1)?;
    println!(
        "greedy step: pi = {:?}, mu = {:.6}, T = {:.6}",
        step.policy, step.mu, step.value
    );

    // 3. Solve the 9x9 gridworld by regularized policy iteration and compare with V*.
    let mdp = gridworld(5, 0.99);
    let sol = regularized_policy_iteration(&mdp, &reg, 0.05, RpiOptions::default())?;
    let v_star = optimal_values(&mdp);
    let gap = sol
        .v
        .iter()
        .zip(&v_star)
        .map(|(a, b)| a - b)
        .fold(0.0_f64, f64::max);
    let bound = 0.05 * reg.phi_uniform(mdp.n_actions()) / (1.0 - mdp.gamma());
    println!(
        "RPI: {} iterations, sparsity {:.3}, ||V*_lambda - V*|| = {gap:.4} <= Theorem 5 bound {bound:.4}",
        sol.iterations, sol.sparsity
    );
    assert!(gap <= bound + 1e-9);
    Ok(())
}
