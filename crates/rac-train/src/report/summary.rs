//! The numbers of `summary.md` and `summary.json`: per group the mean, sample standard
//! deviation, bootstrap confidence interval and interquartile mean of the final return and of
//! the area under the curve; per regularizer and setting its contrast with a baseline
//! regularizer (the difference of means, the probability of improvement, Welch's test).
//! Interval estimates as Agarwal et al. 2021 (rliable) recommend; see [`crate::stats`].

use super::group::Group;
use super::runs::Curve;
use crate::stats::{iqm, mean, probability_of_improvement, sample_std, welch, Bootstrap};
use serde::Serialize;

/// Point and interval estimates of one metric over a group's seeds.
#[derive(Debug, Clone, Serialize)]
pub struct Estimate {
    /// One value per seed, in the order of [`GroupSummary::seeds`].
    pub values: Vec<f64>,
    pub mean: f64,
    /// The sample standard deviation (n - 1); NaN (null) for one seed.
    pub std: f64,
    /// The percentile-bootstrap interval of the mean; NaN (null) for one seed.
    pub ci: [f64; 2],
    /// The interquartile mean (`scipy.stats.trim_mean(values, 0.25)`).
    pub iqm: f64,
}

impl Estimate {
    pub fn of(values: Vec<f64>, bootstrap: &Bootstrap) -> Self {
        let (lo, hi) = bootstrap.ci(&values, mean);
        Estimate {
            mean: mean(&values),
            std: sample_std(&values),
            ci: [lo, hi],
            iqm: iqm(&values),
            values,
        }
    }
}

/// One (env, reg, lambda) group.
#[derive(Debug, Clone, Serialize)]
pub struct GroupSummary {
    pub env: String,
    pub reg: String,
    pub lambda: String,
    pub n: usize,
    pub seeds: Vec<u64>,
    /// The last point of each run's curve.
    #[serde(rename = "final")]
    pub final_return: Estimate,
    /// Each run's mean return over training (area under the curve / steps).
    pub auc: Estimate,
    /// Per seed: the step after which the run stopped on a non-finite loss, or null.
    pub diverged: Vec<Option<usize>>,
}

impl GroupSummary {
    pub fn of(g: &Group, bootstrap: &Bootstrap) -> Self {
        GroupSummary {
            env: g.env.clone(),
            reg: g.reg.clone(),
            lambda: g.lambda.clone(),
            n: g.runs.len(),
            seeds: g.seeds(),
            final_return: Estimate::of(g.finals(), bootstrap),
            auc: Estimate::of(g.mean_over_training(), bootstrap),
            diverged: g.runs.iter().map(|r| r.diverged_after()).collect(),
        }
    }
}

/// One metric of a regularizer `x` against the baseline `y` at the same env and lambda.
#[derive(Debug, Clone, Serialize)]
pub struct Contrast {
    /// `mean(x) - mean(y)`: above 0, `x` scores higher.
    pub difference: f64,
    /// Its percentile-bootstrap interval, each group resampled on its own; NaN (null) below
    /// two seeds on either side.
    pub ci: [f64; 2],
    /// `P(X > Y)` ([`probability_of_improvement`]).
    pub p_improvement: f64,
    pub p_improvement_ci: [f64; 2],
    /// Welch's two-sided p-value for equal means; NaN (null) where undefined.
    pub welch_p: f64,
    /// See [`verdict`].
    pub verdict: String,
}

impl Contrast {
    pub fn of(x: &[f64], y: &[f64], bootstrap: &Bootstrap) -> Self {
        let difference = |x: &[f64], y: &[f64]| mean(x) - mean(y);
        let (lo, hi) = bootstrap.ci2(x, y, difference);
        let (p_lo, p_hi) = bootstrap.ci2(x, y, probability_of_improvement);
        Contrast {
            difference: difference(x, y),
            ci: [lo, hi],
            p_improvement: probability_of_improvement(x, y),
            p_improvement_ci: [p_lo, p_hi],
            welch_p: welch(x, y).p,
            verdict: verdict(x.len(), y.len(), (lo, hi)),
        }
    }
}

/// `better` / `worse` (higher / lower return than the baseline) when the interval `ci` of the
/// difference excludes 0, else `no detectable difference (n = a vs b)`; below two seeds on
/// either side (no interval) also `no detectable difference` (`a` seeds of the regularizer, `b` of the
/// baseline). The percentile bootstrap under-covers at small n (it resamples with the
/// population spread and normal-like quantiles, not Student's t; of two seeds the interval of
/// a mean is their range), so a verdict at a few seeds errs more often than 5% of the time.
pub fn verdict(n: usize, n_baseline: usize, (lo, hi): (f64, f64)) -> String {
    if n < 2 || n_baseline < 2 {
        // One seed has no interval, so nothing is excluded.
        format!("no detectable difference (n = {n} vs {n_baseline})")
    } else if lo > 0.0 {
        "better".into()
    } else if hi < 0.0 {
        "worse".into()
    } else {
        format!("no detectable difference (n = {n} vs {n_baseline})")
    }
}

/// A regularizer against the baseline at one (env, lambda).
#[derive(Debug, Clone, Serialize)]
pub struct Comparison {
    pub env: String,
    pub lambda: String,
    pub reg: String,
    pub baseline: String,
    pub n: usize,
    pub n_baseline: usize,
    #[serde(rename = "final")]
    pub final_return: Contrast,
    pub auc: Contrast,
}

/// Every group whose reg is not `baseline`, against the `baseline` group of the same env and
/// lambda (none where that setting has no baseline runs), in the order of `groups`.
pub fn compare(groups: &[GroupSummary], baseline: &str, b: &Bootstrap) -> Vec<Comparison> {
    groups
        .iter()
        .filter(|g| g.reg != baseline)
        .filter_map(|g| {
            let base = groups
                .iter()
                .find(|y| y.reg == baseline && y.env == g.env && y.lambda == g.lambda)?;
            Some(Comparison {
                env: g.env.clone(),
                lambda: g.lambda.clone(),
                reg: g.reg.clone(),
                baseline: baseline.into(),
                n: g.n,
                n_baseline: base.n,
                final_return: Contrast::of(&g.final_return.values, &base.final_return.values, b),
                auc: Contrast::of(&g.auc.values, &base.auc.values, b),
            })
        })
        .collect()
}

/// The resampling settings, as `summary.json` records them.
#[derive(Debug, Clone, Serialize)]
pub struct BootstrapInfo {
    pub resamples: usize,
    pub seed: u64,
    pub confidence: f64,
}

/// `summary.json`: every number of `summary.md`. Non-finite numbers are written as `null`
/// (serde_json's rule for NaN and infinities).
#[derive(Debug, Clone, Serialize)]
pub struct Summary {
    pub baseline: String,
    /// `eval` or `train`.
    pub curve: &'static str,
    pub bootstrap: BootstrapInfo,
    pub groups: Vec<GroupSummary>,
    pub comparisons: Vec<Comparison>,
}

impl Summary {
    /// The summary of `groups` against `baseline`, with [`Bootstrap::SUMMARY`] intervals.
    pub fn of(groups: &[Group], baseline: &str, curve: Curve) -> Self {
        let b = Bootstrap::SUMMARY;
        let groups: Vec<GroupSummary> = groups.iter().map(|g| GroupSummary::of(g, &b)).collect();
        let comparisons = compare(&groups, baseline, &b);
        Summary {
            baseline: baseline.into(),
            curve: match curve {
                Curve::Eval => "eval",
                Curve::Train => "train",
            },
            bootstrap: BootstrapInfo {
                resamples: b.resamples,
                seed: b.seed,
                confidence: b.confidence,
            },
            groups,
            comparisons,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn verdicts_follow_the_interval_and_the_seed_counts() {
        assert_eq!(verdict(5, 5, (1.0, 30.0)), "better");
        assert_eq!(verdict(5, 4, (-30.0, -1.0)), "worse");
        assert_eq!(
            verdict(3, 5, (-1.0, 30.0)),
            "no detectable difference (n = 3 vs 5)"
        );
        // An interval that touches 0 does not exclude it.
        assert_eq!(
            verdict(2, 2, (0.0, 3.0)),
            "no detectable difference (n = 2 vs 2)"
        );
        assert_eq!(
            verdict(1, 5, (f64::NAN, f64::NAN)),
            "no detectable difference (n = 1 vs 5)"
        );
        assert_eq!(
            verdict(5, 1, (1.0, 2.0)),
            "no detectable difference (n = 5 vs 1)"
        );
    }

    #[test]
    fn one_seed_gives_nulls_not_a_panic() {
        let e = Estimate::of(vec![3.5], &Bootstrap::SUMMARY);
        assert_eq!((e.mean, e.iqm), (3.5, 3.5));
        let json = serde_json::to_value(&e).unwrap();
        assert_eq!(
            json,
            serde_json::json!({"values": [3.5], "mean": 3.5, "std": null, "ci": [null, null], "iqm": 3.5})
        );
        let c = Contrast::of(&[1.0], &[0.0, 2.0], &Bootstrap::SUMMARY);
        let json = serde_json::to_value(&c).unwrap();
        assert_eq!(json["difference"], 0.0);
        assert_eq!(json["p_improvement"], 0.5);
        assert!(json["ci"][0].is_null() && json["welch_p"].is_null());
        assert_eq!(json["verdict"], "no detectable difference (n = 1 vs 2)");
    }
}
