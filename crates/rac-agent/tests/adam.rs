//! The fused Adam against Burn's own `Adam` (the reference): the same network, the same loss,
//! the same gradients, 20 steps; and a save/load round trip that continues bit for bit.
//!
//! Both optimizers step from the same parameters each time (the fused one's), so that they see
//! the same gradients and only their arithmetic is compared: two separately evolving copies part
//! chaotically (a rounding difference in one step changes the next gradient, which Adam's
//! normalised step amplifies where a gradient is near zero; seen here as 4e-5 after 16 steps on
//! a clean build, 1e-6 on another).

use burn::module::{Module, ModuleVisitor, Param};
use burn::optim::{AdamConfig, GradientsParams};
use burn::tensor::{Device, Distribution, Tensor};
use rac_agent::nets::init::hold;
use rac_agent::nets::mlp::{Mlp, MlpConfig};
use rac_agent::optim::adam::{AdamConstants, FusedAdam};

struct Flat(Vec<f64>);

impl ModuleVisitor for Flat {
    fn visit_float<const D: usize>(&mut self, p: &Param<Tensor<D>>) {
        let v = p
            .val()
            .into_data()
            .convert::<f64>()
            .try_to_vec::<f64>()
            .unwrap();
        self.0.extend(v);
    }
}

fn flat(m: &Mlp) -> Vec<f64> {
    let mut f = Flat(Vec::new());
    m.visit(&mut f);
    f.0
}

/// A loss with gradients of varied sign and size: mean((net(x) - 3)^2 * w).
fn grads(net: &Mlp, x: &Tensor<2>, w: &Tensor<2>) -> GradientsParams {
    let loss = (net.forward(x.clone()).sub_scalar(3.0).square() * w.clone()).mean();
    GradientsParams::from_grads(loss.backward(), net)
}

fn setup() -> (Device, Mlp, Tensor<2>, Tensor<2>) {
    let dev = Device::flex().autodiff();
    dev.seed(7);
    let net = MlpConfig::new(5, &[16, 16], 2).init(&dev);
    let x = Tensor::random([32, 5], Distribution::Normal(0.0, 1.0), &dev);
    let w = Tensor::random([32, 2], Distribution::Uniform(0.1, 10.0), &dev);
    (dev, net, x, w)
}

#[test]
fn fused_adam_matches_burns_adam_step_for_step() {
    let _generator = hold();
    let (_dev, net, x, w) = setup();
    for eps in [1e-8, 1.5e-3] {
        let mut b = net.clone();
        let mut burn_adam = AdamConfig::new().with_epsilon(eps as f32).init();
        let mut fused = FusedAdam::new(&b, AdamConstants::new(eps));
        for step in 0..20 {
            let lr = if step < 10 { 1e-2 } else { 3e-4 };
            let a = burn_adam.step(lr, b.clone(), grads(&b, &x, &w));
            b = fused.step(lr, b.clone(), grads(&b, &x, &w));
            let (fa, fb) = (flat(&a), flat(&b));
            let worst = fa
                .iter()
                .zip(&fb)
                .map(|(p, q)| (p - q).abs() / (1.0 + p.abs()))
                .fold(0.0f64, f64::max);
            // The same update in f32 arithmetic of another order: 1e-5 relative, every step.
            assert!(
                worst < 1e-5,
                "eps {eps}, step {step}: worst difference {worst}"
            );
        }
        assert_eq!(fused.time(), 20);
        // The parameters moved (the test would pass trivially otherwise).
        let moved = flat(&net)
            .iter()
            .zip(flat(&b))
            .map(|(p, q)| (p - q).abs())
            .fold(0.0f64, f64::max);
        assert!(moved > 1e-2, "parameters moved by {moved}");
    }
}

#[test]
fn fused_adam_state_survives_save_and_load() {
    let _generator = hold();
    let (_dev, net, x, w) = setup();
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("fused_adam");
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let mut a = net.clone();
    let mut opt = FusedAdam::new(&a, AdamConstants::new(1e-8));
    for _ in 0..3 {
        a = opt.step(1e-2, a.clone(), grads(&a, &x, &w));
    }
    opt.save(&dir, "opt").unwrap();
    let mut loaded = FusedAdam::new(&a, AdamConstants::new(1e-8));
    loaded.load(&dir, "opt").unwrap();
    assert_eq!(loaded.time(), 3);
    let mut b = a.clone();
    for _ in 0..3 {
        a = opt.step(1e-2, a.clone(), grads(&a, &x, &w));
        b = loaded.step(1e-2, b.clone(), grads(&b, &x, &w));
    }
    assert_eq!(flat(&a), flat(&b));

    // A state for another architecture is refused with the file's name.
    let other = MlpConfig::new(5, &[8], 2).init(&Device::flex().autodiff());
    let mut wrong = FusedAdam::new(&other, AdamConstants::new(1e-8));
    let e = wrong.load(&dir, "opt").unwrap_err();
    assert!(e.to_string().contains("opt.bpk"), "{e}");
}
