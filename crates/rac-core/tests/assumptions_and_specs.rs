//! `validate()` (Assumptions 1 and 2), parameter checks, and the spec parser.

mod common;

use burn::tensor::Tensor;
use rac_core::regularizer::{
    parse_spec, Exponential, Regularizer, RegularizerExt, Sine, Tsallis, Violation,
};

/// A user regularizer that only gives phi.
#[derive(Debug)]
struct User(fn(f64) -> f64);

impl Regularizer for User {
    fn name(&self) -> String {
        "user".into()
    }
    fn phi(&self, x: f64) -> f64 {
        (self.0)(x)
    }
    fn phi_tensor(&self, x: Tensor<1>) -> Tensor<1> {
        x
    }
}

#[test]
fn builtins_satisfy_the_assumptions() {
    for (name, reg) in common::all() {
        reg.validate().unwrap_or_else(|e| panic!("{name}: {e}"));
    }
}

#[test]
fn x_squared_is_rejected_for_the_right_reasons() {
    let err = User(|x| x * x).validate().unwrap_err();
    let kinds: Vec<&Violation> = err.violations.iter().collect();
    assert!(
        kinds
            .iter()
            .any(|v| matches!(v, Violation::PhiAtOneNotZero { .. })),
        "{err}"
    );
    assert!(
        kinds
            .iter()
            .any(|v| matches!(v, Violation::NotNonIncreasing { .. })),
        "{err}"
    );
    assert!(
        kinds
            .iter()
            .any(|v| matches!(v, Violation::NotConcave { .. })),
        "{err}"
    );
    let text = err.to_string();
    assert!(
        text.contains("phi(1) must be 0")
            && text.contains("non-increasing")
            && text.contains("concave"),
        "{text}"
    );
}

#[test]
fn log_x_is_rejected_for_the_right_reasons() {
    let err = User(f64::ln).validate().unwrap_err();
    assert!(
        err.violations
            .iter()
            .any(|v| matches!(v, Violation::NotNonIncreasing { .. })),
        "{err}"
    );
    assert!(
        err.violations
            .iter()
            .any(|v| matches!(v, Violation::NotConcave { .. })),
        "{err}"
    );
    // phi(1) = ln 1 = 0 is fine.
    assert!(
        !err.violations
            .iter()
            .any(|v| matches!(v, Violation::PhiAtOneNotZero { .. })),
        "{err}"
    );
}

#[test]
fn other_violations_are_named() {
    // Linear f: phi = 0 is not strictly concave.
    let err = User(|_| 0.0).validate().unwrap_err();
    assert!(
        err.violations
            .iter()
            .any(|v| matches!(v, Violation::NotStrictlyConcave { .. })),
        "{err}"
    );
    // phi = 1/x - 1: x phi(x) = 1 - x does not go to 0 (Assumption 2), and is linear.
    let err = User(|x| 1.0 / x - 1.0).validate().unwrap_err();
    assert!(
        err.violations
            .iter()
            .any(|v| matches!(v, Violation::FAtZeroNotZero { .. })),
        "{err}"
    );
    // A user phi given only as a scalar gets numerical derivatives, and passes when valid.
    User(|x| 1.0 - x.sqrt()).validate().unwrap();
    let user = User(|x| (1.0 - x) * (2.0 - x));
    user.validate().unwrap();
    assert!((user.f_prime(0.3) - (2.0 - 6.0 * 0.3 + 3.0 * 0.09)).abs() < 1e-8);
    assert!((user.f_prime_at_zero() - 2.0).abs() < 1e-12);
    assert!((user.g(user.f_prime(0.4)) - 0.4).abs() < 1e-9);
}

#[test]
fn parameters_are_checked() {
    assert!(Tsallis::new(0.0, 2.0)
        .unwrap_err()
        .to_string()
        .contains("k must be > 0"));
    assert!(Tsallis::new(1.0, 1.0)
        .unwrap_err()
        .to_string()
        .contains("q must be > 0 and != 1"));
    assert!(Tsallis::new(1.0, -1.0).is_err());
    assert!(Exponential::new(-1.0, 2.0).is_err());
    assert!(Exponential::new(0.0, 0.5).is_err());
    assert!(Exponential::new(0.0, 1.0)
        .unwrap_err()
        .to_string()
        .contains("phi = 0"));
    assert!(Sine::new(1.5).unwrap_err().to_string().contains("concave"));
    for bad in [
        "cos(theta=0)",
        "cos(theta=2)",
        "tsallis(k=-1)",
        "exp(q=0.5)",
        "0.5*tsallis + -1*shannon",
    ] {
        assert!(parse_spec(bad).is_err(), "{bad} should be rejected");
    }
}

#[test]
fn specs_build_what_they_say() {
    let close = |spec: &str, want: &dyn Fn(f64) -> f64| {
        let reg = parse_spec(spec).unwrap_or_else(|e| panic!("{spec}: {e}"));
        for x in [0.1, 0.3, 0.7, 1.0] {
            assert!(
                (reg.phi(x) - want(x)).abs() < 1e-12,
                "{spec} at {x}: {} vs {}",
                reg.phi(x),
                want(x)
            );
        }
    };
    close("shannon", &|x| -x.ln());
    close("tsallis", &|x| 0.5 * (1.0 - x));
    close("tsallis(q=3, k=2)", &|x| 1.0 - x * x);
    close("cos", &|x| (std::f64::consts::FRAC_PI_2 * x).cos());
    close("cos(theta=1.2)", &|x| (1.2 * x).cos() - 1.2f64.cos());
    close("cos(theta=pi/4)", &|x| {
        (std::f64::consts::FRAC_PI_4 * x).cos() - std::f64::consts::FRAC_PI_4.cos()
    });
    close("exp", &|x| std::f64::consts::E - x.exp());
    close("exp(k=1, q=2)", &|x| 2.0 - x * 2f64.powf(x));
    close("sin(theta=1)", &|x| 1f64.sin() - x.sin());
    close("0.5*tsallis + shannon", &|x| 0.25 * (1.0 - x) - x.ln());
    close("tsallis*0.5", &|x| 0.25 * (1.0 - x));
    close("min(shannon, tsallis(k=2))", &|x| {
        (-x.ln()).min(2.0 * (1.0 - x))
    });
    close("min", &|x| (-x.ln()).min(2.0 * (1.0 - x)));
    close("poly", &|x| 0.5 * (1.0 - x) + (1.0 - x * x));
    close("mix", &|x| -x.ln() + 0.5 * (1.0 - x));
    close(" 2 * ( shannon + tsallis ) ", &|x| {
        2.0 * (-x.ln() + 0.5 * (1.0 - x))
    });
    close("1e-1*shannon", &|x| -0.1 * x.ln());
}

#[test]
fn bad_specs_name_the_position_and_what_was_expected() {
    let cases: &[(&str, usize, &str)] = &[
        ("", 0, "shannon, tsallis"),
        ("tsalis", 0, "a regularizer name"),
        ("tsallis(q=)", 10, "a number"),
        ("tsallis(z=1)", 8, "a parameter of tsallis (k, q)"),
        ("tsallis(k=1", 11, "',' or ')'"),
        ("shannon +", 9, "shannon, tsallis"),
        ("shannon shannon", 8, "'+', '*' or the end"),
        ("min(shannon)", 11, "','"),
        ("shannon*tsallis", 8, "only one regularizer"),
        ("cos(theta=3)", 0, "theta must be in (0, pi/2]"),
        ("tsallis(k=1, k=2)", 13, "each parameter once"),
    ];
    for (spec, position, expected) in cases {
        let err = parse_spec(spec).unwrap_err();
        assert_eq!(err.position, *position, "{spec}: {err}");
        assert!(err.to_string().contains(expected), "{spec}: {err}");
        assert!(err.to_string().contains("position"), "{spec}: {err}");
    }
}

#[test]
fn names_are_specs_that_round_trip() {
    for (spec, reg) in common::all() {
        let again =
            parse_spec(&reg.name()).unwrap_or_else(|e| panic!("{spec} -> {}: {e}", reg.name()));
        for x in [0.05, 0.3, 0.9] {
            assert!(
                (again.phi(x) - reg.phi(x)).abs() < 1e-12,
                "{spec} -> {}",
                reg.name()
            );
        }
    }
}

#[test]
fn names_write_extreme_parameters_in_exponent_form_and_read_them_back_exactly() {
    let cases = [
        ("tsallis(k=1e-320, q=2)", "tsallis(k=1e-320, q=2)"),
        ("tsallis(k=2e20, q=3)", "tsallis(k=2e20, q=3)"),
        ("tsallis(k=0.00001)", "tsallis(k=1e-5, q=2)"),
        (
            "0.00002*shannon + tsallis",
            "2e-5*shannon + 1*tsallis(k=0.5, q=2)",
        ),
        // Ordinary values keep their plain form.
        ("tsallis(k=0.25, q=1.5)", "tsallis(k=0.25, q=1.5)"),
        ("cos(theta=0.0001)", "cos(theta=0.0001)"),
    ];
    let err = parse_spec("cos(theta=1e30)").unwrap_err().to_string();
    assert!(err.contains("found theta = 1e30\n"), "{err}");
    for (spec, name) in cases {
        let reg = parse_spec(spec).unwrap_or_else(|e| panic!("{spec}: {e}"));
        assert_eq!(reg.name(), name, "{spec}");
        assert_eq!(parse_spec(name).unwrap().name(), name, "{spec}");
    }
}
