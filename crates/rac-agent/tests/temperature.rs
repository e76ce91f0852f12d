//! `--lambda auto`: the targets (shannon reproduces SAC's -dim(A) and kappa log|A|) and the
//! direction of the update.

use burn::tensor::Device;
use rac_agent::learner::temperature::{
    continuous_target, discrete_target, gaussian_h_phi, reference_width, LambdaSetting, Temperature,
};
use rac_agent::nets::init::hold;
use rac_core::{parse_spec, DensityExtension, DensityPhi};

#[test]
fn shannon_targets_are_sacs() {
    let _generator = hold();
    let shannon = DensityPhi::from(parse_spec("shannon").unwrap());
    for d in [1, 3, 6, 8] {
        let t = continuous_target(&shannon, d);
        // Quadrature of E[-log p] = -d; f32 log-densities limit it to ~1e-6 d.
        assert!(
            (t + d as f64).abs() < 1e-4,
            "d = {d}: target {t}, want {} (tol 1e-4)",
            -(d as f64)
        );
    }
    let t = discrete_target(parse_spec("shannon").unwrap().as_ref(), 6, 0.5);
    assert!((t - 0.5 * 6f64.ln()).abs() < 1e-12, "{t}");
}

/// Closed forms under the tangent extension, where the reference Gaussian's density is above 1
/// almost surely (d >= 3): `phi~(p) = phi'(1) (p - 1)` there, so
/// `E[phi~] = phi'(1) (E[p] - 1)` with `E[p] = (2 sqrt(pi) s)^(-d)`. Checked where
/// `P(p <= 1)` and `P(p > e^20)` are negligible (d = 6: log p ~ 6 +- 1.7).
#[test]
fn tangent_targets_match_closed_forms() {
    let _generator = hold();
    let s = reference_width();
    let d = 6;
    let mean_p = (2.0 * std::f64::consts::PI.sqrt() * s).powi(-(d as i32));
    for (spec, slope) in [
        ("tsallis", -0.5),
        ("exp", -std::f64::consts::E),
        ("cos", -std::f64::consts::FRAC_PI_2),
    ] {
        let t = continuous_target(&DensityPhi::from(parse_spec(spec).unwrap()), d);
        let want = slope * (mean_p - 1.0);
        assert!(
            (t - want).abs() <= 2e-3 * want.abs(),
            "{spec}: target {t} vs closed form {want} (tol 0.2%: P(p <= 1) ~ 6e-3, where the two differ by < 1)"
        );
    }
}

/// Every built-in under the extension: a finite target, non-decreasing in the policy's width
/// (a wider Gaussian earns at least the bonus of a narrower one), for d = 1, 3, 6, 8.
#[test]
fn targets_are_finite_and_monotone_in_the_width() {
    let _generator = hold();
    for spec in [
        "shannon",
        "tsallis",
        "cos",
        "exp",
        "min",
        "poly",
        "mix",
        "sin",
        "tsallis(q=3)",
    ] {
        let phi = DensityPhi::from(parse_spec(spec).unwrap());
        for d in [1, 3, 6, 8] {
            let widths = [0.01, 0.03, 0.0892, 0.3, 1.0, 3.0];
            let h: Vec<f64> = widths.iter().map(|&w| gaussian_h_phi(&phi, d, w)).collect();
            assert!(h.iter().all(|v| v.is_finite()), "{spec} d={d}: {h:?}");
            for w in h.windows(2) {
                assert!(
                    w[1] >= w[0] - 1e-6 * (1.0 + w[0].abs()),
                    "{spec} d={d}: H_phi not monotone in the width: {h:?}"
                );
            }
        }
    }
}

/// The raw face is what the extension fixes: exp's raw target is astronomically negative and
/// cos's raw H_phi is not monotone in the width.
#[test]
fn raw_targets_show_the_problem() {
    let _generator = hold();
    let raw = |spec: &str| DensityPhi::new(parse_spec(spec).unwrap(), DensityExtension::Raw);
    assert!(continuous_target(&raw("exp"), 6) < -1e20);
    let cos = raw("cos");
    let h: Vec<f64> = [0.05, 0.0892, 0.15, 0.3]
        .iter()
        .map(|&w| gaussian_h_phi(&cos, 1, w))
        .collect();
    assert!(h.windows(2).any(|w| w[1] < w[0]), "raw cos {h:?}");
}

#[test]
fn lambda_moves_against_the_gap_and_a_fixed_one_stays() {
    let _generator = hold();
    let dev = Device::flex().autodiff();
    let mut above = Temperature::new(
        LambdaSetting::Auto {
            init: 1.0,
            target: 0.0,
        },
        &dev,
    );
    let mut below = Temperature::new(
        LambdaSetting::Auto {
            init: 1.0,
            target: 0.0,
        },
        &dev,
    );
    for _ in 0..10 {
        above.update(0.5, 1e-2);
        below.update(-0.5, 1e-2);
    }
    // Adam's first steps move log lambda by about lr each: 10 steps of 1e-2.
    assert!(
        (above.value() - (-0.1f64).exp()).abs() < 0.02,
        "H_phi above the target: lambda {}",
        above.value()
    );
    assert!(
        (below.value() - 0.1f64.exp()).abs() < 0.02,
        "H_phi below the target: lambda {}",
        below.value()
    );
    let mut fixed = Temperature::new(LambdaSetting::Fixed(0.2), &dev);
    fixed.update(5.0, 1.0);
    assert_eq!(fixed.value(), 0.2);
}
