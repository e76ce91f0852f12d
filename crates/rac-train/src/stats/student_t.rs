//! The Student t distribution's CDF for any real degrees of freedom, through the regularized
//! incomplete beta function (Numerical Recipes, 3rd ed., sections 6.1 and 6.4), in f64.

/// `ln Gamma(x)` for `x > 0`: the Lanczos approximation with `g = 7` and 9 coefficients
/// (relative error near 1e-15), `Gamma(x) = sqrt(2 pi) t^(x - 1/2) e^-t A(x)` at
/// `t = x - 1/2 + g`; below 1/2 by the reflection `Gamma(x) Gamma(1 - x) = pi / sin(pi x)`.
pub fn ln_gamma(x: f64) -> f64 {
    const G: f64 = 7.0;
    const C: [f64; 9] = [
        0.999_999_999_999_809_9,
        676.520_368_121_885_1,
        -1_259.139_216_722_402_8,
        771.323_428_777_653_1,
        -176.615_029_162_140_6,
        12.507_343_278_686_905,
        -0.138_571_095_265_720_12,
        9.984_369_578_019_572e-6,
        1.505_632_735_149_311_6e-7,
    ];
    if x < 0.5 {
        let pi = std::f64::consts::PI;
        return (pi / (pi * x).sin()).ln() - ln_gamma(1.0 - x);
    }
    let x = x - 1.0;
    let a = C[0]
        + C[1..]
            .iter()
            .enumerate()
            .map(|(i, c)| c / (x + i as f64 + 1.0))
            .sum::<f64>();
    let t = x + G + 0.5;
    0.5 * (2.0 * std::f64::consts::PI).ln() + (x + 0.5) * t.ln() - t + a.ln()
}

/// The regularized incomplete beta function
/// `I_x(a, b) = B(x; a, b) / B(a, b) = (1 / B(a, b)) int_0^x t^(a-1) (1 - t)^(b-1) dt`
/// for `a, b > 0`, `0 <= x <= 1`: the prefactor `x^a (1 - x)^b / B(a, b)` times the continued
/// fraction of `beta_cf`, which converges fast for `x < (a + 1) / (a + b + 2)`; above that,
/// through `I_x(a, b) = 1 - I_{1-x}(b, a)` (Numerical Recipes eq. 6.4.5 and `betai`).
pub fn inc_beta(a: f64, b: f64, x: f64) -> f64 {
    if x.is_nan() || a.is_nan() || b.is_nan() {
        return f64::NAN;
    }
    if x <= 0.0 {
        return 0.0;
    }
    if x >= 1.0 {
        return 1.0;
    }
    let ln_front = ln_gamma(a + b) - ln_gamma(a) - ln_gamma(b) + a * x.ln() + b * (-x).ln_1p();
    let front = ln_front.exp();
    if x < (a + 1.0) / (a + b + 2.0) {
        front * beta_cf(a, b, x) / a
    } else {
        1.0 - front * beta_cf(b, a, 1.0 - x) / b
    }
}

/// The continued fraction of `I_x(a, b)` (Numerical Recipes eq. 6.4.6,
/// `1 / (1 + d_1 / (1 + d_2 / (1 + ...)))` with `d_{2m+1} = -(a + m)(a + b + m) x /
/// ((a + 2m)(a + 2m + 1))` and `d_{2m} = m (b - m) x / ((a + 2m - 1)(a + 2m))`), by the
/// modified Lentz method, to a relative step below 1e-15.
fn beta_cf(a: f64, b: f64, x: f64) -> f64 {
    const MAX_ITER: usize = 10_000;
    const EPS: f64 = 1e-15;
    const TINY: f64 = 1e-300;
    let floor = |v: f64| if v.abs() < TINY { TINY } else { v };
    let (qab, qap, qam) = (a + b, a + 1.0, a - 1.0);
    let mut c = 1.0;
    let mut d = 1.0 / floor(1.0 - qab * x / qap);
    let mut h = d;
    for m in 1..=MAX_ITER {
        let m = m as f64;
        let m2 = 2.0 * m;
        let even = m * (b - m) * x / ((qam + m2) * (a + m2));
        d = 1.0 / floor(1.0 + even * d);
        c = floor(1.0 + even / c);
        h *= d * c;
        let odd = -(a + m) * (qab + m) * x / ((a + m2) * (qap + m2));
        d = 1.0 / floor(1.0 + odd * d);
        c = floor(1.0 + odd / c);
        let step = d * c;
        h *= step;
        if (step - 1.0).abs() < EPS {
            break;
        }
    }
    h
}

/// `P(|T| >= |t|)` for Student's t with `dof` degrees of freedom (`dof > 0`, real): the
/// two-sided p-value of a t statistic, `I_{dof / (dof + t^2)}(dof / 2, 1 / 2)`. 1 at t = 0,
/// 0 at t = +-inf, NaN for a NaN input or `dof <= 0`.
pub fn two_sided_p(t: f64, dof: f64) -> f64 {
    if t.is_nan() || dof.is_nan() || dof <= 0.0 {
        return f64::NAN;
    }
    if t.is_infinite() {
        return 0.0;
    }
    inc_beta(dof / 2.0, 0.5, dof / (dof + t * t))
}

/// The CDF `P(T <= t)` of Student's t with `dof` degrees of freedom: `1 - p / 2` above 0 and
/// `p / 2` below, with `p` the [`two_sided_p`].
pub fn cdf(t: f64, dof: f64) -> f64 {
    let half = two_sided_p(t, dof) / 2.0;
    if t > 0.0 {
        1.0 - half
    } else {
        half
    }
}

/// The quantile `t_p` with `P(T <= t_p) = p` of Student's t with `dof` degrees of freedom
/// (`0 < p < 1`, `dof > 0`): [`cdf`] inverted by bisection on `[-1e6, 1e6]` to a width below
/// 1e-12 (about 70 steps; the t quantiles rac uses are below 1e3 for `dof >= 0.5` at
/// `p >= 1e-6`). NaN outside that domain.
pub fn quantile(p: f64, dof: f64) -> f64 {
    if !(p > 0.0 && p < 1.0) || dof.is_nan() || dof <= 0.0 {
        return f64::NAN;
    }
    let (mut lo, mut hi) = (-1e6f64, 1e6f64);
    while hi - lo > 1e-12 * (1.0 + lo.abs().max(hi.abs())) {
        let mid = 0.5 * (lo + hi);
        if cdf(mid, dof) < p {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ln_gamma_matches_factorials_and_sqrt_pi() {
        // Gamma(n) = (n - 1)!, Gamma(1/2) = sqrt(pi), Gamma(3/2) = sqrt(pi) / 2.
        let sqrt_pi = std::f64::consts::PI.sqrt();
        let cases = [
            (1.0, 0.0),
            (2.0, 0.0),
            (5.0, 24f64.ln()),
            (11.0, 3_628_800f64.ln()),
            (0.5, sqrt_pi.ln()),
            (1.5, (sqrt_pi / 2.0).ln()),
            (0.1, 9.513_507_698_668_732f64.ln()),
        ];
        for (x, want) in cases {
            let got = ln_gamma(x);
            assert!(
                (got - want).abs() < 1e-13,
                "ln_gamma({x}) = {got}, want {want}"
            );
        }
    }

    #[test]
    fn the_incomplete_beta_has_its_closed_forms() {
        // I_x(1, 1) = x; I_x(a, 1) = x^a; I_x(1, b) = 1 - (1 - x)^b; symmetry.
        for x in [0.0, 0.1, 0.37, 0.5, 0.9, 1.0] {
            assert!((inc_beta(1.0, 1.0, x) - x).abs() < 1e-14);
            assert!((inc_beta(2.5, 1.0, x) - x.powf(2.5)).abs() < 1e-14);
            assert!((inc_beta(1.0, 3.0, x) - (1.0 - (1.0 - x).powi(3))).abs() < 1e-14);
            let sym = inc_beta(2.3, 4.1, x) + inc_beta(4.1, 2.3, 1.0 - x);
            assert!((sym - 1.0).abs() < 1e-13, "{x}: {sym}");
        }
    }

    #[test]
    fn t_p_values_match_scipy() {
        // (t, dof, 2 * scipy.stats.t.sf(|t|, dof), scipy.stats.t.cdf(t, dof)), SciPy 1.17.1.
        let cases = [
            (2.0, 5.0, 0.101_939_478_829_858_35, 0.949_030_260_585_070_8),
            (1.0, 1.0, 0.5, 0.75),
            (2.228_138_851_964_938_5, 10.0, 0.05, 0.975),
            (0.5, 2.5, 0.657_697_919_869_714_8, 0.671_151_040_065_142_6),
            (
                10.0,
                3.0,
                0.002_128_399_058_414_150_3,
                0.998_935_800_470_792_9,
            ),
            (
                -3.0,
                7.3,
                0.018_980_551_023_133_497,
                0.009_490_275_511_566_748,
            ),
            (
                1.96,
                1000.0,
                0.050_273_184_955_748_736,
                0.974_863_407_522_125_6,
            ),
            (0.0, 4.0, 1.0, 0.5),
            (
                40.0,
                2.0,
                0.000_624_414_672_184_740_6,
                0.999_687_792_663_907_6,
            ),
        ];
        for (t, dof, p, c) in cases {
            let (gp, gc) = (two_sided_p(t, dof), cdf(t, dof));
            // 1e-11 absolute: the t = 2.228 row is 0.05 to about 2e-12 in SciPy.
            assert!((gp - p).abs() < 1e-11, "p({t}, {dof}) = {gp}, want {p}");
            assert!((gc - c).abs() < 1e-11, "cdf({t}, {dof}) = {gc}, want {c}");
        }
        assert_eq!(two_sided_p(f64::INFINITY, 3.0), 0.0);
        // scipy.stats.t.ppf(p, dof), SciPy 1.17.1.
        for (p, dof, want) in [
            (0.975, 4.0, 2.776_445_105_197_793_4),
            (0.975, 2.0, 4.302_652_729_749_462),
            (0.8, 7.5, 0.892_209_346_939_674_5),
            (0.025, 1000.0, -1.962_339_080_826_408_5),
            (0.99875, 3.3, 8.346_163_209_494_996),
        ] {
            let got = quantile(p, dof);
            assert!(
                (got - want).abs() < 1e-9 * want.abs(),
                "t.ppf({p}, {dof}) = {got}, want {want}"
            );
        }
        assert!(quantile(1.0, 3.0).is_nan() && quantile(0.5, 0.0).is_nan());
        assert!(two_sided_p(f64::NAN, 3.0).is_nan() && two_sided_p(1.0, 0.0).is_nan());
    }
}
