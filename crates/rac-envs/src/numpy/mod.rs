//! NumPy's numerics, reproduced so that rac's envs match Gymnasium's and ale-py's bit for bit:
//! the floating-point reductions here (rewards), [`nep50`]'s scalar promotion (classic control)
//! and [`seed_sequence`]'s `SeedSequence` (the ALE seed of an Atari reset).

pub mod nep50;
pub mod seed_sequence;

/// `np.sum` of a contiguous float64 array: NumPy's pairwise summation (`pairwise_sum` in
/// `loops_utils.h`): below 8 elements a plain loop, up to 128 eight interleaved accumulators
/// combined as `((r0+r1)+(r2+r3))+((r4+r5)+(r6+r7))`, above that a recursive split.
pub fn sum(a: &[f64]) -> f64 {
    let n = a.len();
    if n < 8 {
        let mut res = 0.0;
        for &v in a {
            res += v;
        }
        res
    } else if n <= 128 {
        let mut r = [0.0f64; 8];
        r.copy_from_slice(&a[..8]);
        let mut i = 8;
        while i < n - n % 8 {
            for (j, rj) in r.iter_mut().enumerate() {
                *rj += a[i + j];
            }
            i += 8;
        }
        let mut res = ((r[0] + r[1]) + (r[2] + r[3])) + ((r[4] + r[5]) + (r[6] + r[7]));
        for &v in &a[i..] {
            res += v;
        }
        res
    } else {
        let mut n2 = n / 2;
        n2 -= n2 % 8;
        sum(&a[..n2]) + sum(&a[n2..])
    }
}

/// `np.sum(np.square(a))`.
pub fn sum_of_squares(a: &[f64]) -> f64 {
    let squares: Vec<f64> = a.iter().map(|v| v * v).collect();
    sum(&squares)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn short_sums_are_sequential_and_long_ones_pairwise() {
        // Exact on integers whatever the order; the order shows only in rounding.
        let a: Vec<f64> = (1..=300).map(f64::from).collect();
        assert_eq!(sum(&a), 45150.0);
        assert_eq!(sum(&a[..5]), 15.0);
        // 1e16 + 1 + ... : sequential order loses the ones, pairwise keeps some.
        let mut b = vec![1.0; 16];
        b[0] = 1e16;
        // Pairwise: r0 = 1e16 (+1 is lost), r1..r7 = 2 each: ((1e16+2)+4)+8.
        assert_eq!(sum(&b), 1e16 + 14.0);
    }
}
