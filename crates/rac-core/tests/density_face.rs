//! The continuous face (`phi` extended to densities, `rac_core::regularizer::density`): the
//! closed forms of the tangent extension, the tensor face against the scalar face, finite values,
//! gradients and squared losses for adversarial log-densities, Assumption 1 on the extension,
//! shannon and tsallis(q=2) unchanged, combinators through their parts, and a user regularizer
//! extended from its scalar face.

mod common;

use burn::tensor::{Device, Tensor};
use rac_core::regularizer::density::{LOG_X_MAX, X0};
use rac_core::regularizer::{
    DensityExtension, DensityPhi, Face, Regularizer, RegularizerExt, Violation,
};
use std::f64::consts::{E, FRAC_PI_2};

fn values(t: Tensor<1>) -> Vec<f64> {
    t.into_data().convert::<f64>().try_to_vec::<f64>().unwrap()
}

fn tensor(xs: &[f64], dev: &Device) -> Tensor<1> {
    let xs: Vec<f32> = xs.iter().map(|x| *x as f32).collect();
    Tensor::from_floats(xs.as_slice(), dev)
}

/// A regularizer's name and its extended phi as a closed form.
type ClosedForm = (&'static str, fn(f64) -> f64);

/// The closed forms beyond x0 = 1: exp is `-e (x - 1)`, cos `-(pi/2)(x - 1)`,
/// tsallis(q=2) its own `(1 - x)/2`; below 1 the paper's phi; shannon `-ln x` everywhere.
/// Tolerance 1e-12 relative (f64 scalar face).
#[test]
fn tangent_closed_forms() {
    let cases: [ClosedForm; 4] = [
        ("exp", |x| {
            if x <= 1.0 {
                E - x.exp()
            } else {
                -E * (x - 1.0)
            }
        }),
        ("cos", |x| {
            if x <= 1.0 {
                (FRAC_PI_2 * x).cos()
            } else {
                -FRAC_PI_2 * (x - 1.0)
            }
        }),
        ("tsallis", |x| 0.5 * (1.0 - x)),
        ("shannon", |x| -x.ln()),
    ];
    for (spec, want) in cases {
        let reg = common::reg(spec);
        for x in [1e-9, 0.01, 0.3, 0.999, 1.0, 1.001, 2.0, 3.0, 7.5, 1e3, 1e8] {
            let (got, w) = (reg.phi_density(x), want(x));
            assert!(
                (got - w).abs() <= 1e-12 * (1.0 + w.abs()),
                "{spec} phi~({x}) = {got}, want {w}"
            );
        }
    }
    // Beyond x_max = e^L: continued linearly in ln x with slope phi'(1) x_max (C^1).
    let exp = common::reg("exp");
    let x_max = LOG_X_MAX.exp();
    let at = |x: f64| exp.phi_density(x);
    let slope_in_ln = (at(x_max * 0.001f64.exp()) - at(x_max)) / 0.001;
    assert!(
        (slope_in_ln / (-E * x_max) - 1.0).abs() < 1e-6,
        "{slope_in_ln}"
    );
    let left = (at(x_max) - at(x_max * (1.0 - 1e-6))) / (x_max * 1e-6);
    assert!((left / -E - 1.0).abs() < 1e-3, "C^1 at x_max: {left}");
}

/// The tensor face against the scalar face on log p in [-50, 50] (f32 ops against f64:
/// |tensor - scalar| <= 1e-5 (1 + |scalar|), relative because phi~ reaches 1e9 there).
#[test]
fn tensor_face_equals_scalar_face_on_densities() {
    let dev = Device::flex();
    let log_ps: Vec<f64> = (-100..=100).map(|i| i as f64 * 0.5).collect();
    for (name, reg) in common::all() {
        let got = values(reg.phi_density_from_log_prob(tensor(&log_ps, &dev)));
        for (lp, g) in log_ps.iter().zip(&got) {
            // The f32 input is what the tensor saw.
            let w = reg.phi_density((*lp as f32 as f64).exp());
            assert!(
                (g - w).abs() <= 1e-5 * (1.0 + w.abs()),
                "{name} phi~(exp({lp})): tensor {g} vs scalar {w}"
            );
        }
    }
}

/// Autodiff gradient of phi~(exp(t)) in t against the scalar face's derivative
/// `x phi~'(x)` by central differences (1e-3 relative, 1e-4 absolute; f32).
#[test]
fn gradients_match_the_scalar_face() {
    let dev = Device::flex().autodiff();
    let log_ps = [-3.0, -0.5, 0.5, 1.0, 2.5, 6.0, 12.0, 19.0, 21.0, 30.0];
    for (name, reg) in common::all() {
        let x = tensor(&log_ps, &dev).require_grad();
        let grads = reg.phi_density_from_log_prob(x.clone()).sum().backward();
        let got = values(x.grad(&grads).unwrap());
        for (t, g) in log_ps.iter().zip(&got) {
            let h = 1e-5;
            let w = (reg.phi_density((t + h).exp()) - reg.phi_density((t - h).exp())) / (2.0 * h);
            assert!(
                (g - w).abs() <= 1e-3 * w.abs() + 1e-4,
                "{name} d phi~/d log p at {t}: autodiff {g} vs {w}"
            );
        }
    }
}

/// Adversarial log-densities (far beyond what a trained policy reaches): for every built-in,
/// every lambda in [1e-3, 10] and log p from -1e4 to 1e4, the values, their gradients and the
/// squared critic residual `(lambda phi~)^2` summed over a batch of 256 are finite in f32.
#[test]
fn finite_values_gradients_and_squared_losses_for_any_log_density() {
    let dev = Device::flex().autodiff();
    let mut log_ps: Vec<f64> = (-50..=50).map(|i| i as f64).collect();
    log_ps.extend([-1e4, -1e3, -88.0, 88.0, 100.0, 200.0, 500.0, 1e3, 1e4]);
    for (name, reg) in common::all() {
        for lambda in [1e-3, 0.01, 0.1, 1.0, 10.0] {
            let x = tensor(&log_ps, &dev).require_grad();
            let bonus = reg.phi_density_from_log_prob(x.clone()).mul_scalar(lambda);
            let vals = values(bonus.clone().inner());
            assert!(
                vals.iter().all(|v| v.is_finite()),
                "{name} {lambda}: {vals:?}"
            );
            // A batch of 256 copies of the worst residual, as the critic loss squares it.
            let worst = vals.iter().fold(0.0f64, |m, v| m.max(v.abs())) as f32;
            let batch = (worst * worst) * 256.0;
            assert!(
                batch.is_finite(),
                "{name} lambda {lambda}: squared loss overflows f32 ({worst})"
            );
            let loss = bonus.clone().square().mean();
            assert!(
                values(loss.clone().inner())[0].is_finite(),
                "{name} {lambda}"
            );
            let g = values(x.grad(&loss.backward()).unwrap());
            assert!(
                g.iter().all(|v| v.is_finite()),
                "{name} {lambda}: gradients {g:?}"
            );
        }
    }
}

/// The raw face is what the extension fixes: exp's square overflows f32 at log p = 4.
#[test]
fn raw_exp_overflows_where_the_extension_does_not() {
    let dev = Device::flex();
    let exp = common::reg("exp");
    let raw = DensityPhi::new(exp.clone(), DensityExtension::Raw);
    let tangent = DensityPhi::new(exp, DensityExtension::Tangent);
    let sq = |phi: &DensityPhi| values(phi.phi_from_log_prob(tensor(&[4.0], &dev)).square())[0];
    assert!(sq(&raw).is_infinite(), "raw exp at log p = 4: {}", sq(&raw));
    // -e (e^4 - 1) = -145.7
    assert!(
        sq(&tangent).is_finite() && sq(&tangent) < 3e4,
        "{}",
        sq(&tangent)
    );
}

/// tsallis(q=2) on densities below e^L is bit for bit the raw face (values and gradients), so
/// runs made before the extension took the same path; shannon is `-log p` exactly.
#[test]
fn tsallis_q2_and_shannon_are_unchanged() {
    let dev = Device::flex().autodiff();
    // Up to, not at, the joint log p = L (where the two faces' clamps differ in their gradient).
    let log_ps: Vec<f64> = (-200..80).map(|i| i as f64 * 0.25).collect();
    for spec in ["tsallis", "tsallis(k=2, q=2)", "shannon"] {
        let reg = common::reg(spec);
        let run = |ext| {
            let x = tensor(&log_ps, &dev).require_grad();
            let y = DensityPhi::new(reg.clone(), ext).phi_from_log_prob(x.clone());
            let g = x.grad(&y.clone().sum().backward()).unwrap();
            (values(y.inner()), values(g))
        };
        let (raw, ext) = (run(DensityExtension::Raw), run(DensityExtension::Tangent));
        for (i, log_p) in log_ps.iter().enumerate() {
            assert_eq!(
                raw.0[i].to_bits(),
                ext.0[i].to_bits(),
                "{spec} value at {log_p}"
            );
            assert_eq!(
                raw.1[i].to_bits(),
                ext.1[i].to_bits(),
                "{spec} grad at {log_p}"
            );
        }
    }
}

/// On probabilities nothing changes: phi~ = phi on (0, 1] for every regularizer, so discrete
/// and tabular results are the paper's.
#[test]
fn probabilities_are_untouched() {
    for (name, reg) in common::all() {
        for i in 1..=1000 {
            let x = i as f64 / 1000.0;
            assert_eq!(reg.phi_density(x), reg.phi(x), "{name} at {x}");
        }
    }
}

/// Combinators extend through their parts: mix keeps its shannon part's `-ln x`; min is the
/// minimum of the extensions.
#[test]
fn combinators_extend_through_their_parts() {
    let mix = common::reg("0.5*tsallis + shannon");
    let (t, s) = (common::reg("tsallis"), common::reg("shannon"));
    let m = common::reg("min(cos, exp)");
    let (c, e) = (common::reg("cos"), common::reg("exp"));
    for x in [0.5, 2.0, 50.0, 1e6, 1e12] {
        let want = 0.5 * t.phi_density(x) + s.phi_density(x);
        assert!((mix.phi_density(x) - want).abs() <= 1e-12 * (1.0 + want.abs()));
        assert_eq!(m.phi_density(x), c.phi_density(x).min(e.phi_density(x)));
    }
}

/// A user regularizer that only gives `phi` (scalar) and its raw tensor face gets the
/// extension from `phi(1)` and `phi'(1)` (numerical): `1 - sqrt(x)` becomes `-(x - 1)/2`.
#[test]
fn a_user_regularizer_is_extended_from_its_scalar_face() {
    #[derive(Debug)]
    struct OneMinusSqrt;
    impl Regularizer for OneMinusSqrt {
        fn name(&self) -> String {
            "1 - sqrt(x)".into()
        }
        fn phi(&self, x: f64) -> f64 {
            1.0 - x.sqrt()
        }
        fn phi_tensor(&self, x: Tensor<1>) -> Tensor<1> {
            x.sqrt().neg().add_scalar(1.0)
        }
    }
    let reg = OneMinusSqrt;
    reg.validate().unwrap();
    for x in [2.0, 10.0, 1e5] {
        let want = -0.5 * (x - X0);
        assert!(
            (reg.phi_density(x) - want).abs() < 1e-7 * (1.0 + want.abs()),
            "{x}"
        );
    }
    let dev = Device::flex();
    let got = values(reg.phi_density_from_log_prob(tensor(&[-1.0, 0.0, 3.0], &dev)));
    let want = [1.0 - (-0.5f64).exp(), 0.0, -0.5 * (3f64.exp() - 1.0)];
    for (g, w) in got.iter().zip(want) {
        assert!((g - w).abs() < 1e-5 * (1.0 + w.abs()), "{g} vs {w}");
    }
}

/// validate() checks Assumption 1 on the continuous face, and the error names the face and
/// the point: a user extension that turns upwards beyond 1 fails monotonicity and concavity
/// there. (The built-in extension cannot fail where the probability face passes: strict
/// concavity on (0, 1] forces phi'(1) < 0, and the tangent then has f'' = 2 phi'(1) < 0.)
#[test]
fn validate_checks_the_density_face_and_names_it() {
    #[derive(Debug)]
    struct BadTail;
    impl Regularizer for BadTail {
        fn name(&self) -> String {
            "bad tail".into()
        }
        fn phi(&self, x: f64) -> f64 {
            0.5 * (1.0 - x)
        }
        fn phi_tensor(&self, x: Tensor<1>) -> Tensor<1> {
            x.neg().add_scalar(1.0).mul_scalar(0.5)
        }
        fn phi_density(&self, x: f64) -> f64 {
            if x <= 1.0 {
                self.phi(x)
            } else {
                // Turns upwards beyond x = 1.25.
                0.5 * (1.0 - x) + (x - 1.0).powi(2)
            }
        }
    }
    let err = BadTail.validate().unwrap_err();
    let on_densities: Vec<&Violation> = err
        .violations
        .iter()
        .filter(|v| {
            matches!(
                v,
                Violation::NotNonIncreasing {
                    face: Face::Densities,
                    ..
                } | Violation::NotConcave {
                    face: Face::Densities,
                    ..
                }
            )
        })
        .collect();
    assert!(!on_densities.is_empty(), "{err}");
    let text = err.to_string();
    assert!(
        text.contains("on densities") && text.contains("e0"),
        "{text}"
    );
}
