//! Summary statistics of returns and lengths, and the interval estimates `rac-train plot`
//! reports (Agarwal et al. 2021, "Deep RL at the Edge of the Statistical Precipice", the
//! `rliable` library; Welch 1947).
//!
//! - [`descriptive`]: mean, the sample standard deviation (n - 1), the interquartile mean.
//! - [`bootstrap`]: percentile-bootstrap confidence intervals, seeded.
//! - [`improvement`]: the probability of improvement P(X > Y).
//! - [`mod@welch`]: Welch's t-test, its interval and its detectable difference, on the
//!   Student t distribution of [`student_t`].
//! - [`family`]: Holm's adjustment of a family of p-values.

pub mod bootstrap;
pub mod descriptive;
pub mod family;
pub mod improvement;
pub mod student_t;
pub mod welch;

pub use bootstrap::Bootstrap;
pub use descriptive::{iqm, mean, sample_std};
pub use family::{family_size, holm};
pub use improvement::probability_of_improvement;
pub use welch::{welch, Welch};

/// Mean and population standard deviation (NumPy's `np.std`, ddof = 0); `(NaN, NaN)` for none.
/// For the spread of the episodes of one evaluation (`eval.csv`'s `std_return`); a spread over
/// seeds in a report is [`sample_std`].
pub fn mean_std(xs: &[f64]) -> (f64, f64) {
    let n = xs.len() as f64;
    let mean = xs.iter().sum::<f64>() / n;
    let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n;
    (mean, var.sqrt())
}
