//! The probability of improvement (Agarwal et al. 2021, rliable's `probability_of_improvement`).

/// `P(X > Y)`: the chance that a run of `x` scores higher than a run of `y`, ties counting
/// half, `sum_ij ([x_i > y_j] + 0.5 [x_i == y_j]) / (n m)`: the Mann-Whitney `U` statistic of
/// `x` over `n m` (`scipy.stats.mannwhitneyu(x, y).statistic / (n * m)`, as rliable computes
/// it). 0.5 means no tendency either way. NaN when either side is empty.
pub fn probability_of_improvement(x: &[f64], y: &[f64]) -> f64 {
    let wins: f64 = x
        .iter()
        .flat_map(|a| y.iter().map(move |b| (a, b)))
        .map(|(a, b)| match a.partial_cmp(b) {
            Some(std::cmp::Ordering::Greater) => 1.0,
            Some(std::cmp::Ordering::Equal) => 0.5,
            _ => 0.0,
        })
        .sum();
    wins / (x.len() * y.len()) as f64
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ties_count_half() {
        // x = 1: no wins; x = 2: two ties with 2, 2 (0.5 each); x = 3: beats both 2s.
        // (0 + 1 + 2) / 9 = 1/3, as scipy's mannwhitneyu U = 3 over 3 * 3.
        let p = probability_of_improvement(&[1.0, 2.0, 3.0], &[2.0, 2.0, 4.0]);
        assert!((p - 1.0 / 3.0).abs() < 1e-15);
        // P(X > Y) + P(Y > X) = 1.
        let q = probability_of_improvement(&[2.0, 2.0, 4.0], &[1.0, 2.0, 3.0]);
        assert!((p + q - 1.0).abs() < 1e-15);
        assert_eq!(probability_of_improvement(&[5.0, 6.0], &[1.0]), 1.0);
        assert_eq!(probability_of_improvement(&[1.0, 1.0], &[1.0]), 0.5);
        assert!(probability_of_improvement(&[], &[1.0]).is_nan());
    }
}
