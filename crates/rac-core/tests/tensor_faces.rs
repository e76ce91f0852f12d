//! The tensor face of every regularizer against its scalar face, finiteness at the edges, and
//! autodiff gradients against the scalar derivatives / finite differences.

mod common;

use burn::tensor::{Device, Tensor};
use rac_core::regularizer::RegularizerExt;

fn device() -> Device {
    Device::flex()
}

fn values(t: Tensor<1>) -> Vec<f64> {
    t.into_data().convert::<f64>().try_to_vec::<f64>().unwrap()
}

fn tensor(xs: &[f64], dev: &Device) -> Tensor<1> {
    let xs: Vec<f32> = xs.iter().map(|x| *x as f32).collect();
    Tensor::from_floats(xs.as_slice(), dev)
}

/// f32 tensor ops against the f64 scalar face: |tensor - scalar| <= 2e-5 (1 + |scalar|).
fn assert_close(name: &str, what: &str, xs: &[f64], got: &[f64], want: impl Fn(f64) -> f64) {
    for (x, g) in xs.iter().zip(got) {
        let w = want(*x);
        assert!(
            (g - w).abs() <= 2e-5 * (1.0 + w.abs()),
            "{name} {what}({x}): tensor {g} vs scalar {w}"
        );
    }
}

#[test]
fn tensor_face_equals_scalar_face() {
    let dev = device();
    let xs: Vec<f64> = (1..=50)
        .map(|i| i as f64 / 50.0)
        .chain([1e-3, 1e-2, 0.05])
        .collect();
    let log_ps: Vec<f64> = (-20..=2).map(|i| i as f64 * 0.5).collect();
    for (name, reg) in common::all() {
        assert_close(
            &name,
            "phi",
            &xs,
            &values(reg.phi_tensor(tensor(&xs, &dev))),
            |x| reg.phi(x),
        );
        assert_close(
            &name,
            "f",
            &xs,
            &values(reg.f_tensor(tensor(&xs, &dev))),
            |x| reg.f(x),
        );
        assert_close(
            &name,
            "phi_from_log_prob",
            &log_ps,
            &values(reg.phi_from_log_prob(tensor(&log_ps, &dev))),
            |lp| reg.phi(lp.exp()),
        );
        // f(0) = 0 exactly (Assumption 2), also on tensors.
        assert_eq!(
            values(reg.f_tensor(tensor(&[0.0], &dev))),
            vec![0.0],
            "{name}"
        );
    }
}

#[test]
fn rank_generic_helpers_keep_shapes() {
    let dev = device();
    let reg = common::reg("tsallis");
    let p: Tensor<2> = Tensor::from_floats([[0.2f32, 0.8], [0.5, 0.5], [1.0, 0.0]], &dev);
    let f = reg.f_t(p.clone());
    assert_eq!(f.dims(), [3, 2]);
    let got = values(f.reshape([-1]));
    let want: Vec<f64> = [0.2, 0.8, 0.5, 0.5, 1.0, 0.0]
        .iter()
        .map(|x| reg.f(*x))
        .collect();
    for (g, w) in got.iter().zip(&want) {
        assert!((g - w).abs() < 1e-6);
    }
    assert_eq!(reg.phi_t(p.clone()).dims(), [3, 2]);
    assert_eq!(reg.phi_from_log_prob_t(p.log()).dims(), [3, 2]);
}

/// Values and gradients are finite for p in [0, 1] and log p in [-50, 50] (saturating where
/// phi would overflow), on the autodiff device.
#[test]
fn finite_values_and_gradients_at_the_edges() {
    let dev = device().autodiff();
    let ps = [0.0, 1e-30, 1e-12, 1e-6, 0.5, 1.0 - 1e-7, 1.0];
    let log_ps: Vec<f64> = (-50..=50).map(|i| i as f64).collect();
    for (name, reg) in common::all() {
        for (what, xs) in [("p", ps.to_vec()), ("log p", log_ps.clone())] {
            let x = tensor(&xs, &dev).require_grad();
            let out = match what {
                "p" => reg.phi_tensor(x.clone()) + reg.f_tensor(x.clone()),
                _ => reg.phi_from_log_prob(x.clone()),
            };
            let vals = values(out.clone().inner());
            assert!(
                vals.iter().all(|v| v.is_finite()),
                "{name} {what}: values {vals:?}"
            );
            let grads = out.sum().backward();
            let g = values(x.grad(&grads).expect("input has a gradient"));
            assert!(
                g.iter().all(|v| v.is_finite()),
                "{name} {what}: gradients {g:?}"
            );
        }
    }
}

/// Autodiff gradients of phi and f against the scalar derivatives (phi', f', analytic for the
/// built-ins) and against central finite differences of the scalar face, relative 1e-3.
#[test]
fn autodiff_gradients_match_finite_differences() {
    let dev = device().autodiff();
    let xs: Vec<f64> = (1..20).map(|i| i as f64 / 20.0).collect();
    for (name, reg) in common::all() {
        let x = tensor(&xs, &dev).require_grad();
        let grads = reg.f_tensor(x.clone()).sum().backward();
        let df = values(x.grad(&grads).unwrap());
        let x = tensor(&xs, &dev).require_grad();
        let grads = reg.phi_tensor(x.clone()).sum().backward();
        let dphi = values(x.grad(&grads).unwrap());
        for (i, &xv) in xs.iter().enumerate() {
            let h = 1e-6;
            let fd_f = (reg.f(xv + h) - reg.f(xv - h)) / (2.0 * h);
            let fd_phi = (reg.phi(xv + h) - reg.phi(xv - h)) / (2.0 * h);
            if name.starts_with("min")
                && (reg.f_prime(xv - 1e-3) - reg.f_prime(xv + 1e-3)).abs() > 0.05
            {
                continue; // at the kink of a min the derivative is one-sided
            }
            for (what, ad, fd, exact) in [
                ("f'", df[i], fd_f, reg.f_prime(xv)),
                ("phi'", dphi[i], fd_phi, reg.phi_prime(xv)),
            ] {
                let tol = 1e-3 * (1.0 + fd.abs());
                assert!(
                    (ad - fd).abs() <= tol,
                    "{name} {what}({xv}): autodiff {ad} vs finite difference {fd}"
                );
                assert!(
                    (exact - fd).abs() <= 1e-5 * (1.0 + fd.abs()),
                    "{name} {what}({xv}): scalar {exact} vs finite difference {fd}"
                );
            }
        }
    }
}

/// f'' (analytic for built-ins) against finite differences of f', and g inverts f'.
#[test]
fn second_derivative_and_inverse() {
    for (name, reg) in common::all() {
        for i in 1..20 {
            let x = i as f64 / 20.0;
            let h = 1e-5;
            if name.starts_with("min")
                && (reg.f_prime(x - 1e-3) - reg.f_prime(x + 1e-3)).abs() > 0.05
            {
                continue;
            }
            let fd = (reg.f_prime(x + h) - reg.f_prime(x - h)) / (2.0 * h);
            assert!(
                (reg.f_second(x) - fd).abs() <= 1e-4 * (1.0 + fd.abs()),
                "{name} f''({x})"
            );
            let y = reg.f_prime(x);
            assert!(
                (reg.g(y) - x).abs() <= 1e-9,
                "{name}: g(f'({x})) = {}",
                reg.g(y)
            );
        }
        assert_eq!(reg.g(reg.f_prime(1.0) - 1.0), 1.0, "{name}: g clamps to 1");
        if reg.can_be_sparse() {
            assert_eq!(
                reg.g(reg.f_prime_at_zero() + 1e-9),
                0.0,
                "{name}: g cuts off at f'(0)"
            );
        }
    }
}
