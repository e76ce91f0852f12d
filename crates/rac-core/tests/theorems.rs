//! The paper's theorems as tests, on the greedy step and on tabular MDPs.

mod common;

use rac_core::greedy_step;
use rac_core::regularizer::presets::{preset, PRESET_NAMES};
use rac_core::tabular::{
    evaluate_policy, gridworld, optimal_values, random_mdp, regularized_policy_iteration,
    regularized_value_iteration, sparsity, RandomMdpConfig, RpiOptions,
};

fn random_q(seed: u64, n: usize) -> Vec<f64> {
    // A small LCG: the values only need to be spread out and reproducible.
    let mut s = seed
        .wrapping_mul(6364136223846793005)
        .wrapping_add(1442695040888963407);
    (0..n)
        .map(|_| {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (s >> 11) as f64 / (1u64 << 53) as f64 * 4.0 - 2.0
        })
        .collect()
}

/// Theorem 2: with f'(0) = inf (shannon, mix) no action ever gets probability 0; the others
/// can be sparse (`can_be_sparse`), and are, for a small lambda.
#[test]
fn theorem2_shannon_and_mix_are_never_sparse() {
    for name in ["shannon", "mix"] {
        let reg = preset(name).unwrap();
        assert!(!reg.can_be_sparse(), "{name}");
        for seed in 0..50 {
            for lambda in [1e-3, 1e-2, 0.1, 1.0, 10.0] {
                let step = greedy_step(reg.as_ref(), &random_q(seed, 10), lambda).unwrap();
                assert!(
                    step.policy.iter().all(|p| *p > 0.0),
                    "{name}, lambda {lambda}: {:?}",
                    step.policy
                );
            }
        }
    }
    for name in ["tsallis", "cos", "exp", "min", "poly"] {
        let reg = preset(name).unwrap();
        assert!(reg.can_be_sparse(), "{name}");
        let step = greedy_step(reg.as_ref(), &random_q(7, 10), 0.05).unwrap();
        assert!(
            step.policy.contains(&0.0),
            "{name} should be sparse at lambda 0.05"
        );
    }
}

/// Theorem 3: as lambda -> 0 the support shrinks to the argmax (sparse regularizers); as
/// lambda -> inf the policy tends to uniform (every regularizer; within 1e-3 at lambda = 1e4).
#[test]
fn theorem3_limits_in_lambda() {
    for (name, reg) in common::all() {
        for seed in 0..20 {
            let q = random_q(seed, 8);
            let best = q
                .iter()
                .enumerate()
                .max_by(|a, b| a.1.total_cmp(b.1))
                .unwrap()
                .0;
            if reg.can_be_sparse() {
                let step = greedy_step(reg.as_ref(), &q, 1e-6).unwrap();
                assert_eq!(
                    step.policy[best], 1.0,
                    "{name}: argmax mass {}",
                    step.policy[best]
                );
            }
            let step = greedy_step(reg.as_ref(), &q, 1e4).unwrap();
            for p in &step.policy {
                assert!((p - 1.0 / 8.0).abs() < 1e-3, "{name}: {:?}", step.policy);
            }
        }
    }
}

/// Theorem 4: `T V(s) <= T_lambda V(s) <= T V(s) + lambda phi(1/|A|)`, i.e. for one state
/// `max_a q_a <= value <= max_a q_a + lambda phi(1/|A|)` (tolerance 1e-12 relative).
#[test]
fn theorem4_smoothed_max_bounds() {
    for (name, reg) in common::all() {
        for seed in 0..30 {
            for lambda in [1e-3, 0.1, 1.0, 10.0, 100.0] {
                let q = random_q(seed, 6);
                let max = q.iter().copied().fold(f64::NEG_INFINITY, f64::max);
                let step = greedy_step(reg.as_ref(), &q, lambda).unwrap();
                let tol = 1e-12 * (1.0 + step.value.abs());
                assert!(step.value >= max - tol, "{name}: T_lambda below T");
                let bound = max + lambda * reg.phi_uniform(6);
                assert!(
                    step.value <= bound + tol,
                    "{name}: {} > {}",
                    step.value,
                    bound
                );
            }
        }
    }
}

/// Theorem 5: `0 <= V*_lambda - V* <= lambda phi(1/|A|) / (1 - gamma)` on the random MDP for the
/// seven regularizers and several lambdas (tolerance 1e-8).
#[test]
fn theorem5_performance_error_on_random_mdp() {
    let mdp = random_mdp(RandomMdpConfig::default(), 3);
    let v_star = optimal_values(&mdp);
    for name in PRESET_NAMES {
        let reg = preset(name).unwrap();
        for lambda in [1e-3, 1e-2, 0.1, 1.0, 10.0] {
            let sol =
                regularized_policy_iteration(&mdp, reg.as_ref(), lambda, RpiOptions::default())
                    .unwrap();
            let bound = lambda * reg.phi_uniform(mdp.n_actions()) / (1.0 - mdp.gamma());
            for (vl, vs) in sol.v.iter().zip(&v_star) {
                assert!(vl - vs >= -1e-8, "{name}, lambda {lambda}: V*_lambda < V*");
                assert!(
                    vl - vs <= bound + 1e-8,
                    "{name}, lambda {lambda}: {} > bound {bound}",
                    vl - vs
                );
            }
            assert!(
                sol.bellman_residual <= 1e-8,
                "{name}: residual {}",
                sol.bellman_residual
            );
        }
    }
}

/// Lemma 7 (policy improvement, Appendix G): `V^{pi_{k+1}}_lambda >= V^{pi_k}_lambda` for every state along
/// the RPI iterates (tolerance 1e-9), on both environments.
#[test]
fn lemma7_rpi_improves_monotonically() {
    let envs = [
        random_mdp(RandomMdpConfig::default(), 0),
        gridworld(5, 0.99),
    ];
    for mdp in &envs {
        for name in PRESET_NAMES {
            let reg = preset(name).unwrap();
            for lambda in [0.01, 0.3, 3.0] {
                let sol =
                    regularized_policy_iteration(mdp, reg.as_ref(), lambda, RpiOptions::default())
                        .unwrap();
                assert!(
                    sol.iterations < 100,
                    "{name}: {} iterations",
                    sol.iterations
                );
                let values: Vec<Vec<f64>> = sol
                    .iterates
                    .iter()
                    .map(|pi| evaluate_policy(mdp, reg.as_ref(), lambda, pi))
                    .collect();
                for w in values.windows(2) {
                    for (a, b) in w[0].iter().zip(&w[1]) {
                        assert!(
                            b >= &(a - 1e-9),
                            "{name}, lambda {lambda}: value decreased {a} -> {b}"
                        );
                    }
                }
            }
        }
    }
}

/// RPI and regularized value iteration reach the same fixed point (1e-6 on V, 1e-6 on pi).
#[test]
fn rpi_agrees_with_value_iteration() {
    let mdp = random_mdp(
        RandomMdpConfig {
            n_states: 15,
            n_actions: 4,
            gamma: 0.9,
            zero_probability: 0.5,
        },
        11,
    );
    for name in PRESET_NAMES {
        let reg = preset(name).unwrap();
        let rpi =
            regularized_policy_iteration(&mdp, reg.as_ref(), 0.2, RpiOptions::default()).unwrap();
        let vi = regularized_value_iteration(&mdp, reg.as_ref(), 0.2, 1e-11, 100_000).unwrap();
        for (a, b) in rpi.v.iter().zip(&vi.v) {
            assert!((a - b).abs() < 1e-6, "{name}: {a} vs {b}");
        }
        for (a, b) in rpi.policy.iter().zip(&vi.policy) {
            assert!((a - b).abs() < 1e-6, "{name}");
        }
        assert_eq!(rpi.sparsity, sparsity(&rpi.policy));
    }
}
