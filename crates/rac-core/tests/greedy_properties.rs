//! Property tests of the greedy step (Theorem 1): feasibility, the KKT conditions, and closed
//! forms against the generic solver.

mod common;

use proptest::prelude::*;
use rac_core::greedy::{entmax_bisection, greedy_generic, softmax_step, sparsemax_step};
use rac_core::regularizer::Regularizer;
use rac_core::{greedy_step, greedy_step_batch};

/// Random action values and lambda: 2 to 30 actions, spreads from 0.01 to 100, lambda
/// log-uniform in [1e-2, 1e2].
fn q_and_lambda() -> impl Strategy<Value = (Vec<f64>, f64)> {
    (
        prop::collection::vec(-1.0f64..1.0, 2..30),
        -2.0f64..2.0,
        -2.0f64..2.0,
    )
        .prop_map(|(q, log_scale, log_lambda)| {
            let scale = 10f64.powf(log_scale);
            (
                q.iter().map(|x| x * scale).collect(),
                10f64.powf(log_lambda),
            )
        })
}

/// KKT of Theorem 1 / Appendix A, eq. (14): `pi = max{g((mu - q)/lambda), 0}` for every
/// action (tolerance 1e-8: `g` is a numerical inverse, and near `pi = 1` for `sin` it was seen
/// 1.2e-9 off), `q_a + lambda f'(pi_a) = mu` on the support for smooth phi
/// (tolerance 1e-7 (1 + |mu|), relaxed where f'' is large), and `q_a <= mu - lambda f'(0)`
/// off it (tolerance 1e-9 (1 + |mu|)).
fn check_kkt(name: &str, reg: &dyn Regularizer, q: &[f64], lambda: f64) {
    let step = greedy_step(reg, q, lambda).unwrap();
    let sum: f64 = step.policy.iter().sum();
    assert!((sum - 1.0).abs() <= 1e-12, "{name}: sum = {sum}");
    let tol = 1e-9 * (1.0 + step.mu.abs());
    for (a, (&p, &qa)) in step.policy.iter().zip(q).enumerate() {
        assert!(p >= 0.0, "{name}: pi[{a}] = {p}");
        let from_g = reg.g((step.mu - qa) / lambda);
        assert!(
            (from_g - p).abs() <= 1e-8,
            "{name}: pi[{a}] = {p} but g((mu - q)/lambda) = {from_g}"
        );
        if p == 0.0 {
            assert!(
                qa <= step.mu - lambda * reg.f_prime_at_zero() + tol,
                "{name}: zero action {a} above threshold"
            );
        } else if !name.starts_with("min") && p > 1e-6 {
            let r = qa + lambda * reg.f_prime(p) - step.mu;
            assert!(
                r.abs() <= 1e-7 * (1.0 + step.mu.abs()),
                "{name}: stationarity residual {r} at {a}, pi {p}"
            );
        }
    }
    // T_lambda is the objective at the solution.
    let objective: f64 = q
        .iter()
        .zip(&step.policy)
        .map(|(qa, p)| p * qa + lambda * reg.f(*p))
        .sum();
    assert!((objective - step.value).abs() <= 1e-12 * (1.0 + objective.abs()));
}

fn linf(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).fold(0.0, |m, (x, y)| m.max((x - y).abs()))
}

proptest! {
    // A fixed seed: the same 64 cases in every CI run (set PROPTEST_RNG_SEED to explore others).
    #![proptest_config(ProptestConfig {
        rng_seed: proptest::test_runner::RngSeed::Fixed(
            std::env::var("PROPTEST_RNG_SEED").ok().and_then(|s| s.parse().ok()).unwrap_or(2019),
        ),
        ..ProptestConfig::with_cases(64)
    })]

    #[test]
    fn kkt_holds_for_every_regularizer((q, lambda) in q_and_lambda()) {
        for (name, reg) in common::all() {
            check_kkt(&name, reg.as_ref(), &q, lambda);
        }
    }

    /// Closed forms and the generic solver agree to 1e-9 in L-infinity, and in mu and value.
    #[test]
    fn closed_forms_match_generic((q, lambda) in q_and_lambda(), k in 0.1f64..3.0, index in 0.3f64..4.0) {
        let index = if (index - 1.0).abs() < 0.05 { 1.5 } else { index };
        let shannon = common::reg("shannon");
        let tsallis2 = rac_core::regularizer::Tsallis::new(k, 2.0).unwrap();
        let tsallis = rac_core::regularizer::Tsallis::new(k, index).unwrap();
        let pairs = [
            (softmax_step(&q, lambda).unwrap(), greedy_generic(shannon.as_ref(), &q, lambda).unwrap()),
            (sparsemax_step(&q, lambda, k).unwrap(), greedy_generic(&tsallis2, &q, lambda).unwrap()),
            (entmax_bisection(&q, lambda, k, index).unwrap(), greedy_generic(&tsallis, &q, lambda).unwrap()),
            (entmax_bisection(&q, lambda, k, 2.0).unwrap(), sparsemax_step(&q, lambda, k).unwrap()),
        ];
        for (i, (closed, generic)) in pairs.iter().enumerate() {
            let d = linf(&closed.policy, &generic.policy);
            prop_assert!(d <= 1e-9, "pair {i}: policies differ by {d}");
            prop_assert!((closed.value - generic.value).abs() <= 1e-9 * (1.0 + closed.value.abs()), "pair {i}: value");
            prop_assert!((closed.mu - generic.mu).abs() <= 1e-7 * (1.0 + closed.mu.abs()), "pair {i}: mu {} vs {}", closed.mu, generic.mu);
        }
    }

    /// The batched step equals the per-state step.
    #[test]
    fn batch_equals_single(rows in prop::collection::vec(prop::collection::vec(-3.0f64..3.0, 5), 1..8), lambda in 0.05f64..5.0) {
        let reg = common::reg("cos");
        let flat: Vec<f64> = rows.iter().flatten().copied().collect();
        let batch = greedy_step_batch(reg.as_ref(), &flat, 5, lambda).unwrap();
        for (row, step) in rows.iter().zip(&batch) {
            prop_assert_eq!(step, &greedy_step(reg.as_ref(), row, lambda).unwrap());
        }
    }
}

#[test]
fn bad_input_is_rejected() {
    let reg = common::reg("tsallis");
    for lambda in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        let err = greedy_step(reg.as_ref(), &[1.0, 2.0], lambda).unwrap_err();
        assert!(err.to_string().contains("lambda must be > 0"), "{err}");
    }
    assert!(greedy_step(reg.as_ref(), &[], 1.0)
        .unwrap_err()
        .to_string()
        .contains("at least one"));
    assert!(greedy_step(reg.as_ref(), &[1.0, f64::NAN], 1.0)
        .unwrap_err()
        .to_string()
        .contains("q[1]"));
    assert!(greedy_step_batch(reg.as_ref(), &[1.0, 2.0, 3.0], 2, 1.0).is_err());
}

#[test]
fn hand_checked_sparsemax() {
    // phi = (1-x)/2, lambda = 0.1: z = q / 0.1 = [10, 9, 5]; support {0, 1}: tau = (19 - 1)/2 = 9.
    let step = greedy_step(common::reg("tsallis").as_ref(), &[1.0, 0.9, 0.5], 0.1).unwrap();
    assert_eq!(step.policy, vec![1.0, 0.0, 0.0]);
    let step = greedy_step(common::reg("tsallis").as_ref(), &[1.0, 0.95, 0.5], 0.1).unwrap();
    let expected = [0.75, 0.25, 0.0];
    assert!(linf(&step.policy, &expected) <= 1e-12, "{:?}", step.policy);
}

#[test]
fn single_action_is_deterministic() {
    for (name, reg) in common::all() {
        let step = greedy_step(reg.as_ref(), &[3.0], 0.5).unwrap();
        assert_eq!(step.policy, vec![1.0], "{name}");
        assert!(
            (step.value - 3.0).abs() < 1e-12,
            "{name}: phi(1) = 0 so T = q"
        );
    }
}
