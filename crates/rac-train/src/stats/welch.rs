//! Welch's t-test of two means with unequal variances (Welch 1947, "The generalization of
//! 'Student's' problem when several different population variances are involved"), as
//! `scipy.stats.ttest_ind(x, y, equal_var=False)`.

use super::descriptive::{mean, sample_std};
use super::student_t::{quantile, two_sided_p};

/// The test's statistic, its degrees of freedom and its two-sided p-value.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Welch {
    /// The statistic `t`.
    pub t: f64,
    /// Welch-Satterthwaite degrees of freedom.
    pub dof: f64,
    /// Two-sided p-value `P(|T_dof| >= |t|)`.
    pub p: f64,
    /// The difference `mean(x) - mean(y)`.
    pub difference: f64,
    /// Its standard error `sqrt(v_x + v_y)`.
    pub se: f64,
}

impl Welch {
    /// The Welch confidence interval of the difference at level `c` (0.95: 95%),
    /// `difference -+ t_{(1 + c) / 2, dof} se`: the interval that excludes 0 exactly when
    /// `p < 1 - c`. NaN where the test is undefined.
    pub fn ci(&self, c: f64) -> [f64; 2] {
        let half = quantile((1.0 + c) / 2.0, self.dof) * self.se;
        [self.difference - half, self.difference + half]
    }

    /// The smallest true difference that a two-sided Welch test at level `alpha` would detect
    /// with probability `power`, at this spread and these seed counts (the normal-theory
    /// approximation `(t_{1 - alpha/2, dof} + t_{power, dof}) se`; for alpha 0.05 and 80% power
    /// about `2.8 se` at many seeds). NaN where the test is undefined.
    pub fn detectable(&self, alpha: f64, power: f64) -> f64 {
        (quantile(1.0 - alpha / 2.0, self.dof) + quantile(power, self.dof)) * self.se
    }
}

/// Welch's test of `mean(x) == mean(y)`: with sample variances `s_x^2`, `s_y^2` (n - 1) and
/// `v_x = s_x^2 / n`, `v_y = s_y^2 / m`,
/// `t = (mean(x) - mean(y)) / sqrt(v_x + v_y)` on the Welch-Satterthwaite degrees of freedom
/// `dof = (v_x + v_y)^2 / (v_x^2 / (n - 1) + v_y^2 / (m - 1))`, and
/// `p = P(|T_dof| >= |t|)`. All NaN when either side has fewer than two values, or both
/// have zero variance (no spread to measure the difference against).
pub fn welch(x: &[f64], y: &[f64]) -> Welch {
    let undefined = Welch {
        t: f64::NAN,
        dof: f64::NAN,
        p: f64::NAN,
        difference: mean(x) - mean(y),
        se: f64::NAN,
    };
    if x.len() < 2 || y.len() < 2 {
        return undefined;
    }
    let (n, m) = (x.len() as f64, y.len() as f64);
    let v_x = sample_std(x).powi(2) / n;
    let v_y = sample_std(y).powi(2) / m;
    let se2 = v_x + v_y;
    if se2 == 0.0 {
        return undefined;
    }
    let difference = mean(x) - mean(y);
    let t = difference / se2.sqrt();
    let dof = se2 * se2 / (v_x * v_x / (n - 1.0) + v_y * v_y / (m - 1.0));
    Welch {
        t,
        dof,
        p: two_sided_p(t, dof),
        difference,
        se: se2.sqrt(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_hand_example() {
        // x = 1..4: mean 5/2, s^2 = 5/3, v_x = 5/12. y = 2, 4, .., 10: mean 6, s^2 = 10,
        // v_y = 2. t = -3.5 / sqrt(29/12); dof = (29/12)^2 / ((5/12)^2 / 3 + 2^2 / 4).
        let w = welch(&[1.0, 2.0, 3.0, 4.0], &[2.0, 4.0, 6.0, 8.0, 10.0]);
        let t = -3.5 / (29.0f64 / 12.0).sqrt();
        let dof = (29.0f64 / 12.0).powi(2) / ((5.0f64 / 12.0).powi(2) / 3.0 + 1.0);
        assert!(
            (w.t - t).abs() < 1e-14 && (w.dof - dof).abs() < 1e-13,
            "{w:?}"
        );
        // scipy.stats.ttest_ind(x, y, equal_var=False): t -2.2514363231593695,
        // df 5.520787746170677, p 0.06913359319239237.
        assert!((w.t + 2.251_436_323_159_369_5).abs() < 1e-14);
        assert!((w.dof - 5.520_787_746_170_677).abs() < 1e-12);
        assert!((w.p - 0.069_133_593_192_392_37).abs() < 1e-12, "{w:?}");
        // The interval: t.ppf(0.975, df) * se about -3.5, and it excludes 0 iff p < 0.05.
        let [lo, hi] = w.ci(0.95);
        let half = 2.499_331_092_946_662 * (29.0f64 / 12.0).sqrt();
        assert!(
            (lo - (-3.5 - half)).abs() < 1e-8 && (hi - (-3.5 + half)).abs() < 1e-8,
            "{lo} {hi}"
        );
        let [lo90, hi90] = w.ci(0.86);
        assert!(
            lo90 < -3.5 && hi90 < 0.0,
            "p 0.069 < 0.14: the 86% interval excludes 0"
        );
        // (t.ppf(0.975, df) + t.ppf(0.8, df)) * se.
        let mde = (2.499_331_092_946_662 + 0.911_667_334_553_538_1) * (29.0f64 / 12.0).sqrt();
        assert!(
            (w.detectable(0.05, 0.8) - mde).abs() < 1e-8,
            "{}",
            w.detectable(0.05, 0.8)
        );
        // The test is symmetric: swapping the groups flips t only.
        let s = welch(&[2.0, 4.0, 6.0, 8.0, 10.0], &[1.0, 2.0, 3.0, 4.0]);
        assert!((s.t + w.t).abs() < 1e-15 && s.dof == w.dof && s.p == w.p);
    }

    #[test]
    fn undefined_without_two_seeds_or_any_spread() {
        assert!(welch(&[1.0], &[1.0, 2.0]).p.is_nan());
        assert!(welch(&[1.0, 1.0], &[2.0, 2.0]).p.is_nan());
        // One side constant: the other's spread alone; dof = m - 1.
        let w = welch(&[0.0, 0.0], &[1.0, 2.0, 3.0]);
        assert!((w.dof - 2.0).abs() < 1e-12, "{w:?}");
    }
}
