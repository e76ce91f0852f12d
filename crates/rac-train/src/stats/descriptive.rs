//! Point estimates over seeds: the mean, the sample standard deviation and the interquartile
//! mean, and the linear-interpolation quantile the bootstrap reads its intervals with.

/// The mean `sum(x) / n`; NaN for none.
pub fn mean(xs: &[f64]) -> f64 {
    xs.iter().sum::<f64>() / xs.len() as f64
}

/// The sample standard deviation `sqrt(sum((x - mean)^2) / (n - 1))` (Bessel's correction,
/// NumPy's `np.std(x, ddof=1)`); NaN for fewer than two values, where it is undefined.
pub fn sample_std(xs: &[f64]) -> f64 {
    if xs.len() < 2 {
        return f64::NAN;
    }
    let m = mean(xs);
    let ss: f64 = xs.iter().map(|x| (x - m).powi(2)).sum();
    (ss / (xs.len() - 1) as f64).sqrt()
}

/// The interquartile mean, rliable's `IQM` (Agarwal et al. 2021): the mean of the middle 50%
/// of the sorted values, `scipy.stats.trim_mean(x, 0.25)`, which drops `k = floor(0.25 n)`
/// values from each end and averages the `n - 2k` left (n = 4: the middle 2; n = 5: the middle
/// 3; n < 4: the plain mean). NaN for none.
pub fn iqm(xs: &[f64]) -> f64 {
    let mut sorted = xs.to_vec();
    sorted.sort_by(f64::total_cmp);
    let k = xs.len() / 4;
    mean(&sorted[k..sorted.len() - k])
}

/// The `q`-quantile (0 <= q <= 1) of ascending `sorted` values by linear interpolation between
/// order statistics, NumPy's default `np.percentile(x, 100 q)`: at `h = (n - 1) q`,
/// `x[floor h] + (h - floor h) (x[floor h + 1] - x[floor h])`. NaN for none.
pub fn quantile_sorted(sorted: &[f64], q: f64) -> f64 {
    let Some(last) = sorted.len().checked_sub(1) else {
        return f64::NAN;
    };
    let h = last as f64 * q.clamp(0.0, 1.0);
    let lo = h.floor() as usize;
    let hi = (lo + 1).min(last);
    sorted[lo] + (h - lo as f64) * (sorted[hi] - sorted[lo])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_sample_std_divides_by_n_minus_one() {
        // Sum of squares about the mean 5 is 32: sqrt(32 / 7) (the population std is 2).
        let xs = [2.0, 4.0, 4.0, 4.0, 5.0, 5.0, 7.0, 9.0];
        assert!((sample_std(&xs) - (32.0f64 / 7.0).sqrt()).abs() < 1e-15);
        // Two values a, b: |a - b| / sqrt(2).
        assert!((sample_std(&[100.0, 200.0]) - 100.0 / 2f64.sqrt()).abs() < 1e-12);
        assert!(sample_std(&[3.0]).is_nan());
        assert!(sample_std(&[]).is_nan());
        assert!(mean(&[]).is_nan());
    }

    #[test]
    fn the_iqm_trims_a_quarter_from_each_end_as_scipy_trim_mean_does() {
        // n = 4: drop 1 and 4, mean of 2 and 3.
        assert_eq!(iqm(&[4.0, 1.0, 3.0, 2.0]), 2.5);
        // n = 5: floor(1.25) = 1 from each end, mean of 2, 3, 4.
        assert_eq!(iqm(&[5.0, 1.0, 4.0, 2.0, 3.0]), 3.0);
        // n = 8: 2 from each end, mean of 3, 4, 5, 6; outliers do not count.
        assert_eq!(iqm(&[8.0, 1.0, 7.0, 2.0, 6.0, 3.0, 5.0, 4.0]), 4.5);
        assert_eq!(iqm(&[10.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 100.0]), 4.5);
        // n < 4: nothing trimmed.
        assert_eq!(iqm(&[1.0, 2.0, 6.0]), 3.0);
        assert_eq!(iqm(&[7.0]), 7.0);
        assert!(iqm(&[]).is_nan());
    }

    #[test]
    fn quantiles_interpolate_between_order_statistics_like_numpy() {
        let s = [1.0, 2.0, 4.0, 8.0];
        // h = 3 q: np.percentile([1, 2, 4, 8], [0, 2.5, 50, 97.5, 100]).
        let got: Vec<f64> = [0.0, 0.025, 0.5, 0.975, 1.0]
            .iter()
            .map(|&q| quantile_sorted(&s, q))
            .collect();
        let want = [1.0, 1.075, 3.0, 7.7, 8.0];
        for (g, w) in got.iter().zip(want) {
            assert!((g - w).abs() < 1e-12, "{got:?} vs {want:?}");
        }
        assert_eq!(quantile_sorted(&[5.0], 0.3), 5.0);
        assert!(quantile_sorted(&[], 0.5).is_nan());
    }
}
