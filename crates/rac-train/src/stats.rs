//! Summary statistics of returns and lengths.

/// Mean and population standard deviation (NumPy's `np.std`, ddof = 0); `(NaN, NaN)` for none.
pub fn mean_std(xs: &[f64]) -> (f64, f64) {
    let n = xs.len() as f64;
    let mean = xs.iter().sum::<f64>() / n;
    let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n;
    (mean, var.sqrt())
}
