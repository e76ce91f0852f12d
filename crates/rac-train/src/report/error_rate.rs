//! The verdict rule's error rates, measured by simulation (Monte Carlo over seeded draws):
//! on two groups of one distribution (no true difference) the share of `better` / `worse`
//! verdicts, and on groups 1.5 standard deviations apart the share found. Each draw goes
//! through the code of `summary.json` (groups, comparisons, Holm over the family, verdicts).
//!
//! Draws: 4,000 per cell, ChaCha8 seed 2019, the normal and the lognormal (sigma 1, a skew of
//! about 6) at n = 3, 5 and 10 seeds a side. A rate's own Monte Carlo error is at most
//! `sqrt(0.05 * 0.95 / 4000) = 0.0034` near 5%, so the bound tested is 5% + 3 of those.

use super::summary::{Estimate, GroupSummary, Summary};
use crate::stats::Bootstrap;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, LogNormal, Normal};

const DRAWS: usize = 4000;
const BOUND: f64 = 0.05 + 3.0 * 0.003_446;

/// A group of `values` as the summary holds it (the same values for both metrics).
fn group(reg: &str, lambda: &str, values: Vec<f64>) -> GroupSummary {
    GroupSummary {
        env: "Sim".into(),
        reg: reg.into(),
        lambda: lambda.into(),
        n: values.len(),
        seeds: (0..values.len() as u64).collect(),
        numerics: "rac-1/sim".into(),
        final_return: Estimate::of(values.clone()),
        auc: Estimate::of(values),
        diverged: vec![None; 0],
    }
}

/// The verdicts of a summary of `groups` against `shannon` (only the final-return ones:
/// both metrics carry the same values here, so the family is twice the comparisons).
fn verdicts(groups: Vec<GroupSummary>) -> Vec<String> {
    // The verdicts read no resample: two keep the draws fast.
    let b = Bootstrap {
        resamples: 2,
        seed: 0,
        confidence: 0.95,
    };
    let s = Summary::of_summaries(groups, "shannon", b);
    s.comparisons
        .into_iter()
        .map(|c| c.final_return.verdict)
        .collect()
}

fn called(v: &str) -> bool {
    v == "better" || v == "worse"
}

fn draw(dist: &impl Distribution<f64>, n: usize, shift: f64, rng: &mut ChaCha8Rng) -> Vec<f64> {
    (0..n).map(|_| dist.sample(rng) + shift).collect()
}

/// The share of draws of one comparison (a family of 2: its two identical metrics) that
/// call a direction, with the regularizer's values shifted by `shift`.
fn rate(dist: &impl Distribution<f64>, n: usize, shift: f64, rng: &mut ChaCha8Rng) -> f64 {
    let hits = (0..DRAWS)
        .filter(|_| {
            let x = draw(dist, n, shift, rng);
            let y = draw(dist, n, 0.0, rng);
            called(&verdicts(vec![group("shannon", "0.1", y), group("tsallis", "0.1", x)])[0])
        })
        .count();
    hits as f64 / DRAWS as f64
}

#[test]
fn no_true_difference_is_called_at_most_five_percent_of_the_time() {
    let mut rng = ChaCha8Rng::seed_from_u64(2019);
    let normal = Normal::new(0.0, 1.0).unwrap();
    let lognormal = LogNormal::new(0.0, 1.0).unwrap();
    for n in [3, 5, 10] {
        let r = rate(&normal, n, 0.0, &mut rng);
        eprintln!("normal, n = {n}: {r:.4} called");
        assert!(
            r <= BOUND,
            "normal n = {n}: {r} of null comparisons called (bound {BOUND})"
        );
        let r = rate(&lognormal, n, 0.0, &mut rng);
        eprintln!("lognormal, n = {n}: {r:.4} called");
        assert!(
            r <= BOUND,
            "lognormal n = {n}: {r} of null comparisons called (bound {BOUND})"
        );
    }
}

#[test]
fn a_family_of_twelve_null_comparisons_errs_at_most_five_percent_of_the_time() {
    // HalfCheetah's shape: 3 regularizers x 2 lambdas against shannon, 2 metrics each (here
    // the same values, the most correlated family), n = 5: the chance of any false verdict.
    let mut rng = ChaCha8Rng::seed_from_u64(2020);
    let normal = Normal::new(0.0, 1.0).unwrap();
    let any = (0..DRAWS / 4)
        .filter(|_| {
            let mut groups = Vec::new();
            for lambda in ["0.01", "0.1"] {
                for reg in ["shannon", "tsallis", "exp", "cos"] {
                    groups.push(group(reg, lambda, draw(&normal, 5, 0.0, &mut rng)));
                }
            }
            verdicts(groups).iter().any(|v| called(v))
        })
        .count();
    let r = any as f64 / (DRAWS / 4) as f64;
    eprintln!("family of 12, n = 5: {r:.4} with a false verdict");
    // 1,000 draws: Monte Carlo error 0.0069 at 5%.
    assert!(r <= 0.05 + 3.0 * 0.0069, "{r}");
}

#[test]
fn a_difference_of_one_and_a_half_standard_deviations_is_found_at_ten_seeds() {
    let mut rng = ChaCha8Rng::seed_from_u64(2021);
    let normal = Normal::new(0.0, 1.0).unwrap();
    let r = rate(&normal, 10, 1.5, &mut rng);
    eprintln!("normal, n = 10, shift 1.5 sd: found in {r:.4}");
    // Welch's power here is about 0.89 (noncentral t); the family of 2 costs a little.
    assert!(r >= 0.75, "found in {r} of draws");
}
