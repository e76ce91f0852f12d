//! The shaded band around a mean curve (`--band`).

use super::summary::t_interval;
use crate::stats::{mean, sample_std};

/// What the band around a mean over seeds shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Band {
    /// The 95% confidence interval of the mean at each point: the Student-t interval of the
    /// tables (`mean -+ t_{0.975, n-1} std / sqrt(n)`).
    Ci,
    /// The mean +- one sample standard deviation (n - 1) over seeds.
    Std,
}

impl Band {
    /// For a panel's title.
    pub fn describe(self) -> &'static str {
        match self {
            Band::Ci => "shaded: 95% t-interval of the mean",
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
            Band::Ci => {
                let [lo, hi] = t_interval(values);
                (lo, hi)
            }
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
        // Two values: 150 -+ t_{0.975, 1} 50 (scipy: t.ppf(0.975, 1) = 12.706204736174698).
        let (lo, hi) = Band::Ci.at(&[100.0, 200.0]);
        assert!((hi - 150.0 - 12.706_204_736_174_698 * 50.0).abs() < 1e-6 && lo < -400.0);
    }
}
