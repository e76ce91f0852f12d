//! `--lambda auto`: the targets (shannon reproduces SAC's -dim(A) and kappa log|A|) and the
//! direction of the update.

use burn::tensor::Device;
use rac_agent::temperature::{continuous_target, discrete_target, LambdaSetting, Temperature};
use rac_core::parse_spec;

#[test]
fn shannon_targets_are_sacs() {
    let shannon = parse_spec("shannon").unwrap();
    for d in [1, 3, 6] {
        let t = continuous_target(shannon.as_ref(), d);
        // Monte Carlo over 8192 samples: the entropy estimate's s.e. is ~0.008 sqrt(d).
        assert!(
            (t + d as f64).abs() < 0.05,
            "d = {d}: target {t}, want {} (tol 0.05)",
            -(d as f64)
        );
    }
    let t = discrete_target(shannon.as_ref(), 6, 0.5);
    assert!((t - 0.5 * 6f64.ln()).abs() < 1e-12, "{t}");
    // Every built-in gives a finite target, also the exp family at large densities.
    for spec in ["tsallis", "cos", "exp", "min", "mix"] {
        let reg = parse_spec(spec).unwrap();
        assert!(continuous_target(reg.as_ref(), 6).is_finite(), "{spec}");
    }
}

#[test]
fn lambda_moves_against_the_gap_and_a_fixed_one_stays() {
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
