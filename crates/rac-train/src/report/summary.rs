//! The numbers of `summary.md` and `summary.json`: per group the mean, sample standard
//! deviation, Student-t confidence interval and interquartile mean of the final return and of
//! the area under the curve; per regularizer and setting its contrast with a baseline
//! regularizer (the difference of means with its Welch interval, the probability of
//! improvement, Welch's test, Holm's adjustment over the summary's family, the difference the
//! data could detect) and the verdict of [`RULE`].
//!
//! Why this rule: a `better` / `worse` from "the percentile-bootstrap interval of the
//! difference excludes 0" was wrong about 32%, 19% and 12% of the time on groups with no true
//! difference at 2, 3 and 5 seeds a side (the bootstrap resamples with the population spread
//! and normal quantiles, so at few seeds its intervals are too narrow; at n = 3 the interval of
//! a mean is [min, max]). Welch's test keeps its level at these n on normal and skewed returns
//! (`report/error_rate.rs` measures it), and Holm's step-down adjustment over every
//! comparison of the summary keeps the chance of even one false verdict in the family at 5%.
//! Everything the verdict reads is closed-form, so it does not move with a resampling seed;
//! the bootstrap is left to the probability of improvement's interval, which no verdict reads.

use super::group::Group;
use super::runs::Curve;
use crate::stats::{
    family_size, holm, iqm, mean, probability_of_improvement, sample_std, student_t, welch,
    Bootstrap, Welch,
};
use serde::Serialize;

/// The level of the verdicts: the family-wise error rate Holm's procedure bounds.
pub const ALPHA: f64 = 0.05;

/// The power at which [`Contrast::detectable`] is stated.
pub const POWER: f64 = 0.8;

/// The verdict rule, as summaries state it.
pub const RULE: &str = "better / worse (by the sign of the difference) where Welch's two-sided \
     p, Holm-adjusted over the summary's family, is below 0.05; otherwise no detectable \
     difference. The family-wise error rate (the chance of one or more false verdicts among \
     all of the summary's comparisons) is at most 5%.";

/// Point and interval estimates of one metric over a group's seeds.
#[derive(Debug, Clone, Serialize)]
pub struct Estimate {
    /// One value per seed, in the order of [`GroupSummary::seeds`].
    pub values: Vec<f64>,
    pub mean: f64,
    /// The sample standard deviation (n - 1); NaN (null) for one seed.
    pub std: f64,
    /// The 95% Student-t interval of the mean, `mean -+ t_{0.975, n-1} std / sqrt(n)`; NaN
    /// (null) for one seed or no spread.
    pub ci: [f64; 2],
    /// The interquartile mean (`scipy.stats.trim_mean(values, 0.25)`).
    pub iqm: f64,
}

/// The 95% Student-t interval of the mean of `values` (NaN below two values or with no
/// spread, where it is undefined or of zero width).
pub fn t_interval(values: &[f64]) -> [f64; 2] {
    let n = values.len() as f64;
    let (m, s) = (mean(values), sample_std(values));
    if values.len() < 2 || s == 0.0 {
        return [f64::NAN, f64::NAN];
    }
    let half = student_t::quantile(0.975, n - 1.0) * s / n.sqrt();
    [m - half, m + half]
}

impl Estimate {
    pub fn of(values: Vec<f64>) -> Self {
        Estimate {
            mean: mean(&values),
            std: sample_std(&values),
            ci: t_interval(&values),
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
    /// The numerics of its runs (`numerics.json`): one value, `unrecorded` where no run
    /// recorded one, or `mixed: A (k runs), B (l runs)` (only with `--allow-mixed-numerics`).
    pub numerics: String,
    /// The last point of each run's curve.
    #[serde(rename = "final")]
    pub final_return: Estimate,
    /// Each run's mean return over training (area under the curve / steps).
    pub auc: Estimate,
    /// Per seed: the step after which the run stopped on a non-finite loss, or null.
    pub diverged: Vec<Option<usize>>,
}

impl GroupSummary {
    pub fn of(g: &Group) -> Self {
        GroupSummary {
            env: g.env.clone(),
            reg: g.reg.clone(),
            lambda: g.lambda.clone(),
            n: g.runs.len(),
            seeds: g.seeds(),
            numerics: g.numerics(),
            final_return: Estimate::of(g.finals()),
            auc: Estimate::of(g.mean_over_training()),
            diverged: g.runs.iter().map(|r| r.diverged_after()).collect(),
        }
    }
}

/// One metric of a regularizer `x` against the baseline `y` at the same env and lambda.
#[derive(Debug, Clone, Serialize)]
pub struct Contrast {
    /// `mean(x) - mean(y)`: above 0, `x` scores higher.
    pub difference: f64,
    /// Its 95% Welch interval (excludes 0 exactly where `welch_p < 0.05`); NaN (null) below two
    /// seeds on either side or with no spread on both.
    pub ci: [f64; 2],
    /// `P(X > Y)` ([`probability_of_improvement`]).
    pub p_improvement: f64,
    /// Its percentile-bootstrap interval, each group resampled on its own (descriptive: no
    /// verdict reads it).
    pub p_improvement_ci: [f64; 2],
    /// Welch's two-sided p-value for equal means; NaN (null) where undefined.
    pub welch_p: f64,
    /// `welch_p` Holm-adjusted over the summary's family ([`Family`]); the verdict reads it.
    pub adjusted_p: f64,
    /// The smallest true difference this comparison would call with 80% power, at its spread
    /// and seed counts, when it is the family's only real difference (Welch's test at level
    /// 0.05 / m, the first step of Holm's procedure): what `no detectable difference` rules out.
    pub detectable: f64,
    /// See [`RULE`].
    pub verdict: String,
    /// The test itself, for [`Self::detectable`].
    #[serde(skip)]
    test: Welch,
}

impl Contrast {
    /// The contrast before the family is known (`adjusted_p`, `detectable` and `verdict` are
    /// filled in by [`Summary::of`]).
    fn raw(x: &[f64], y: &[f64], bootstrap: &Bootstrap) -> Self {
        let (p_lo, p_hi) = bootstrap.ci2(x, y, probability_of_improvement);
        let w = welch(x, y);
        Contrast {
            difference: w.difference,
            ci: w.ci(0.95),
            p_improvement: probability_of_improvement(x, y),
            p_improvement_ci: [p_lo, p_hi],
            welch_p: w.p,
            adjusted_p: f64::NAN,
            detectable: f64::NAN,
            verdict: String::new(),
            test: w,
        }
    }
}

/// The verdict of [`RULE`] for a contrast of `n` vs `n_baseline` seeds.
pub fn verdict(n: usize, n_baseline: usize, difference: f64, adjusted_p: f64) -> String {
    if adjusted_p < ALPHA && difference > 0.0 {
        "better".into()
    } else if adjusted_p < ALPHA && difference < 0.0 {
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
    /// The two groups' numerics: one value where they agree, else `A vs B` (runs of two
    /// programs, or, with `--allow-mixed-numerics`, of two codes).
    pub numerics: String,
    #[serde(rename = "final")]
    pub final_return: Contrast,
    pub auc: Contrast,
}

/// Every group whose reg is not `baseline`, against the `baseline` group of the same env and
/// lambda (none where that setting has no baseline runs), in the order of `groups`.
fn compare(groups: &[GroupSummary], baseline: &str, b: &Bootstrap) -> Vec<Comparison> {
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
                numerics: if g.numerics == base.numerics {
                    g.numerics.clone()
                } else {
                    format!("{} vs {}", g.numerics, base.numerics)
                },
                final_return: Contrast::raw(&g.final_return.values, &base.final_return.values, b),
                auc: Contrast::raw(&g.auc.values, &base.auc.values, b),
            })
        })
        .collect()
}

/// The comparisons whose error rate the verdicts control together.
#[derive(Debug, Clone, Serialize)]
pub struct Family {
    /// Which: every regularizer against the baseline at each (env, lambda), on both metrics.
    pub comparisons: String,
    /// `m`: how many of them have a test (both sides at least two seeds, some spread).
    pub size: usize,
    /// The family-wise error rate bounded.
    pub alpha: f64,
    /// How p-values are adjusted.
    pub adjustment: &'static str,
    /// The verdict rule ([`RULE`]).
    pub rule: &'static str,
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
    pub family: Family,
    /// The P(X > Y) intervals' resampling.
    pub bootstrap: BootstrapInfo,
    pub groups: Vec<GroupSummary>,
    pub comparisons: Vec<Comparison>,
}

impl Summary {
    /// The summary of `groups` against `baseline`, with [`Bootstrap::SUMMARY`] for the
    /// P(X > Y) intervals.
    pub fn of(groups: &[Group], baseline: &str, curve: Curve) -> Self {
        Self::with_bootstrap(groups, baseline, curve, Bootstrap::SUMMARY)
    }

    /// [`Self::of`] with another resampling (the verdicts do not depend on it).
    pub fn with_bootstrap(groups: &[Group], baseline: &str, curve: Curve, b: Bootstrap) -> Self {
        let groups: Vec<GroupSummary> = groups.iter().map(GroupSummary::of).collect();
        let mut s = Self::of_summaries(groups, baseline, b);
        s.curve = match curve {
            Curve::Eval => "eval",
            Curve::Train => "train",
            Curve::Paper => "paper",
        };
        s
    }

    /// The comparisons and verdicts of groups already summarized (curve `eval`).
    pub fn of_summaries(groups: Vec<GroupSummary>, baseline: &str, b: Bootstrap) -> Self {
        let mut comparisons = compare(&groups, baseline, &b);
        let family = decide(&mut comparisons);
        Summary {
            baseline: baseline.into(),
            curve: "eval",
            family,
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

/// Holm over every contrast of `comparisons` (final and AUC), then each one's adjusted p,
/// detectable difference and verdict; the family they form.
fn decide(comparisons: &mut [Comparison]) -> Family {
    let raw: Vec<f64> = comparisons
        .iter()
        .flat_map(|c| [c.final_return.welch_p, c.auc.welch_p])
        .collect();
    let adjusted = holm(&raw);
    let m = family_size(&raw);
    let level = ALPHA / m.max(1) as f64;
    for (i, c) in comparisons.iter_mut().enumerate() {
        let (n, nb) = (c.n, c.n_baseline);
        for (k, contrast) in [&mut c.final_return, &mut c.auc].into_iter().enumerate() {
            contrast.adjusted_p = adjusted[2 * i + k];
            contrast.detectable = contrast.test.detectable(level, POWER);
            contrast.verdict = verdict(n, nb, contrast.difference, contrast.adjusted_p);
        }
    }
    Family {
        comparisons: "each regularizer against the baseline at the same env and lambda, on the \
                      final return and on the AUC"
            .into(),
        size: m,
        alpha: ALPHA,
        adjustment: "Holm (1979) step-down on Welch's p",
        rule: RULE,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn verdicts_follow_the_adjusted_p_and_the_sign() {
        assert_eq!(verdict(5, 5, 3.0, 0.01), "better");
        assert_eq!(verdict(5, 4, -3.0, 0.049), "worse");
        assert_eq!(
            verdict(3, 5, 3.0, 0.05),
            "no detectable difference (n = 3 vs 5)"
        );
        assert_eq!(
            verdict(1, 5, 1.0, f64::NAN),
            "no detectable difference (n = 1 vs 5)"
        );
    }

    #[test]
    fn the_t_interval_of_a_mean_uses_student_quantiles() {
        // mean 2, s = 1, n = 3: 2 -+ t_{0.975, 2} / sqrt(3) (scipy: t.ppf = 4.302652729749462).
        let [lo, hi] = t_interval(&[1.0, 2.0, 3.0]);
        let half = 4.302_652_729_749_462 / 3f64.sqrt();
        assert!((lo - (2.0 - half)).abs() < 1e-9 && (hi - (2.0 + half)).abs() < 1e-9);
        assert!(t_interval(&[4.0]).iter().all(|x| x.is_nan()));
        assert!(t_interval(&[4.0, 4.0]).iter().all(|x| x.is_nan()));
    }

    #[test]
    fn a_border_case_gets_one_verdict_whatever_the_resampling_seed() {
        // MinAtar SpaceInvaders, lambda 0.01, training AUC (results/minatar-500k): the old rule
        // called it `worse` with CI [-10.13, -0.03] under seed 0 and flipped with the seed.
        let shannon = [
            17.293_213_875_601_74,
            14.213_314_289_918_623,
            19.486_583_777_337_93,
            12.633_761_828_531_902,
            15.261_257_569_121_11,
        ];
        let tsallis = [
            15.926_539_089_335_169,
            4.677_496_175_705_702,
            7.259_812_579_946_132,
            17.999_589_759_498_52,
            6.928_933_237_763_093,
        ];
        let group = |reg: &str, v: &[f64]| GroupSummary {
            env: "MinAtar/SpaceInvaders".into(),
            reg: reg.into(),
            lambda: "0.01".into(),
            n: 5,
            seeds: (0..5).collect(),
            numerics: "unrecorded".into(),
            final_return: Estimate::of(v.to_vec()),
            auc: Estimate::of(v.to_vec()),
            diverged: vec![None; 5],
        };
        let verdicts: Vec<(String, [f64; 2], f64)> = (0..8)
            .map(|seed| {
                let b = Bootstrap {
                    seed,
                    ..Bootstrap::SUMMARY
                };
                let s = Summary::of_summaries(
                    vec![group("shannon", &shannon), group("tsallis", &tsallis)],
                    "shannon",
                    b,
                );
                let c = &s.comparisons[0].auc;
                (c.verdict.clone(), c.ci, c.adjusted_p)
            })
            .collect();
        assert!(verdicts.windows(2).all(|w| w[0] == w[1]), "{verdicts:?}");
        // Welch p 0.1290 (scipy.stats.ttest_ind(equal_var=False)), Holm over 2: 0.258.
        assert_eq!(verdicts[0].0, "no detectable difference (n = 5 vs 5)");
        assert!(
            verdicts[0].1[0] < 0.0 && verdicts[0].1[1] > 0.0,
            "{:?}",
            verdicts[0].1
        );
    }

    #[test]
    fn one_seed_gives_nulls_not_a_panic() {
        let e = Estimate::of(vec![3.5]);
        assert_eq!((e.mean, e.iqm), (3.5, 3.5));
        let json = serde_json::to_value(&e).unwrap();
        assert_eq!(
            json,
            serde_json::json!({"values": [3.5], "mean": 3.5, "std": null, "ci": [null, null], "iqm": 3.5})
        );
        let c = Contrast::raw(&[1.0], &[0.0, 2.0], &Bootstrap::SUMMARY);
        let json = serde_json::to_value(&c).unwrap();
        assert_eq!(json["difference"], 0.0);
        assert_eq!(json["p_improvement"], 0.5);
        assert!(json["ci"][0].is_null() && json["welch_p"].is_null());
        assert!(json["detectable"].is_null() && json.get("test").is_none());
    }
}
