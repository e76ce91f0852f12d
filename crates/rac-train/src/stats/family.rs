//! Control of the error rate over a family of comparisons: Holm's step-down adjustment (Holm
//! 1979, "A simple sequentially rejective multiple test procedure"), which bounds the chance of
//! one or more false `better`/`worse` calls in the whole family by the level, whatever the
//! dependence between the comparisons (strong family-wise error control).

/// Holm-adjusted p-values, in the order of `p`: with the `m` defined (non-NaN) p-values
/// sorted, `p_(1) <= ... <= p_(m)`, `adj_(i) = max_{j <= i} min(1, (m - j + 1) p_(j))`
/// (`statsmodels.stats.multitest.multipletests(p, method="holm")`). Rejecting where
/// `adj < alpha` is Holm's procedure at level `alpha`. NaN entries (comparisons without a
/// test) stay NaN and do not count in `m`.
pub fn holm(p: &[f64]) -> Vec<f64> {
    let mut order: Vec<usize> = (0..p.len()).filter(|&i| !p[i].is_nan()).collect();
    order.sort_by(|&a, &b| p[a].total_cmp(&p[b]));
    let m = order.len();
    let mut adjusted = vec![f64::NAN; p.len()];
    let mut running = 0.0f64;
    for (j, &i) in order.iter().enumerate() {
        running = running.max(((m - j) as f64 * p[i]).min(1.0));
        adjusted[i] = running;
    }
    adjusted
}

/// The number of defined p-values: the size `m` of the family [`holm`] adjusts over.
pub fn family_size(p: &[f64]) -> usize {
    p.iter().filter(|x| !x.is_nan()).count()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn holm_adjusts_step_down_and_skips_undefined_tests() {
        // By hand: sorted 0.005, 0.01, 0.03, 0.04 times 4, 3, 2, 1, then the running max:
        // [0.03, 0.06, 0.06, 0.02].
        let got = holm(&[0.01, 0.04, 0.03, 0.005]);
        for (g, w) in got.iter().zip([0.03, 0.06, 0.06, 0.02]) {
            assert!((g - w).abs() < 1e-15, "{got:?}");
        }
        // A NaN is left out of m = 2: [0.2 * 2, NaN, 0.5 (max(0.4, 0.5))].
        let got = holm(&[0.2, f64::NAN, 0.5]);
        assert!((got[0] - 0.4).abs() < 1e-15 && got[1].is_nan() && (got[2] - 0.5).abs() < 1e-15);
        assert_eq!(holm(&[0.9, 0.8]), vec![1.0, 1.0]);
        assert_eq!(family_size(&[0.2, f64::NAN, 0.5]), 2);
        assert!(holm(&[]).is_empty());
    }
}
