//! The shaded band around a mean curve (`--band`).

use crate::stats::{mean, sample_std, Bootstrap};

/// What the band around a mean over seeds shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Band {
    /// The 95% confidence interval of the mean: a percentile bootstrap at each point (2,000
    /// resamples, seed 0: the tables' method with fewer resamples, as a band is read by eye).
    Ci,
    /// The mean +- one sample standard deviation (n - 1) over seeds.
    Std,
}

impl Band {
    /// For a panel's title.
    pub fn describe(self) -> &'static str {
        match self {
            Band::Ci => "shaded: 95% bootstrap CI of the mean",
            Band::Std => "shaded: +- 1 sample std",
        }
    }

    /// For a narrow title: `shaded: 95% CI` / `shaded: +- 1 std`.
    pub fn short(self) -> &'static str {
        match self {
            Band::Ci => "shaded: 95% CI",
            Band::Std => "shaded: +- 1 std",
        }
    }

    /// `(low, high)` of the band over the seeds' `values`; `(NaN, NaN)` for one seed (the
    /// chart then draws no band there).
    pub fn at(self, values: &[f64]) -> (f64, f64) {
        match self {
            // Bootstrap::CURVE: 2,000 resamples, seed 0.
            Band::Ci => Bootstrap::CURVE.ci(values, mean),
            Band::Std => {
                let (m, s) = (mean(values), sample_std(values));
                (m - s, m + s)
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bands_are_undefined_for_one_seed_and_bracket_the_mean_otherwise() {
        for band in [Band::Ci, Band::Std] {
            let (lo, hi) = band.at(&[5.0]);
            assert!(lo.is_nan() && hi.is_nan());
            let (lo, hi) = band.at(&[1.0, 4.0, 6.0, 9.0]);
            assert!(lo < 5.0 && 5.0 < hi, "{band:?}: ({lo}, {hi})");
        }
        // Two values 100 apart: +- 100 / sqrt(2).
        let (lo, hi) = Band::Std.at(&[100.0, 200.0]);
        assert!((hi - lo - 200.0 / 2f64.sqrt()).abs() < 1e-9);
        // The bootstrap of two values: means of a, (a + b) / 2 or b, so [a, b].
        assert_eq!(Band::Ci.at(&[100.0, 200.0]), (100.0, 200.0));
    }
}
