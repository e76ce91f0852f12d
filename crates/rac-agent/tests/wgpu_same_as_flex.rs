//! The wgpu backend runs the same learner code as flex and gives the same numbers up to float
//! rounding: a continuous and a discrete learner built on flex, copied into a wgpu learner
//! through a checkpoint, then both given the same minibatches and the same noise (one seeded
//! host generator each) for 20 updates, with the optimizer on the host and on the device.
//!
//! Built only with `--features wgpu`, and then it needs a wgpu adapter: a GPU, or Mesa's
//! lavapipe (llvmpipe, a Vulkan driver on the CPU), which `bash scripts/check_wgpu_cpu.sh`
//! installs and runs this under. Without an adapter it fails, it does not pass.
//!
//! Tolerances: every loss and Q mean within `1e-4 * max(1, |flex|)`, the final greedy actions
//! and Q values on probe inputs within 1e-4 (lavapipe came within 1.5e-7; a GPU may round more).
//! The two backends sum in different orders (f32), so bitwise equality is not expected; a wrong
//! op on one backend is off by far more.
#![cfg(feature = "wgpu")]

use burn::tensor::Device;
use rac_agent::continuous::{ContinuousRac, RacConfig};
use rac_agent::discrete::DiscreteRac;
use rac_agent::learner::agent::{Act, Agent, Learner, Minibatch, Policy};
use rac_agent::learner::config::Placement;
use rac_agent::learner::temperature::LambdaSetting;
use rac_agent::learner::update::UpdateMetrics;
use rac_agent::nets::init::{hold, seeded};
use rac_core::parse_spec;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

mod support;
use rac_agent::learner::agent::HostRows;
use support::data;

const UPDATES: usize = 20;
const TOL: f64 = 1e-4;

/// The wgpu device (autodiff), or a panic that says what is missing.
fn wgpu() -> Device {
    let dev = std::panic::catch_unwind(|| {
        let dev = Device::wgpu(Default::default());
        let sum = burn::tensor::Tensor::<1>::ones([4], &dev)
            .sum()
            .into_scalar::<f32>();
        (dev, sum)
    });
    match dev {
        Ok((dev, sum)) if sum == 4.0 => dev.autodiff(),
        Ok((_, sum)) => panic!("wgpu: a sum of four ones gave {sum}"),
        Err(_) => panic!(
            "no wgpu adapter: this test needs a GPU or Mesa's lavapipe \
             (`bash scripts/check_wgpu_cpu.sh` installs it and runs this test)"
        ),
    }
}

fn config(optimizer: Placement) -> RacConfig {
    RacConfig {
        hidden: vec![32, 32],
        lr: 1e-3,
        optimizer,
        sync_every: 5,
        ..RacConfig::default()
    }
}

thread_local! {
    /// The largest `|flex - wgpu| / max(1, |flex|)` seen by [`close`] since the last report.
    static WORST: std::cell::Cell<f64> = const { std::cell::Cell::new(0.0) };
}

fn close(what: &str, flex: f64, wgpu: f64) {
    let rel = (flex - wgpu).abs() / flex.abs().max(1.0);
    WORST.with(|w| w.set(w.get().max(rel)));
    assert!(
        flex.is_finite() && (flex - wgpu).abs() <= TOL * flex.abs().max(1.0),
        "{what}: flex {flex}, wgpu {wgpu} (tolerance {TOL} relative)"
    );
}

fn close_metrics(what: &str, f: &UpdateMetrics, w: &UpdateMetrics) {
    assert!(f.measured && w.measured, "{what}: both updates measured");
    close(&format!("{what} critic loss"), f.critic_loss, w.critic_loss);
    close(&format!("{what} actor loss"), f.actor_loss, w.actor_loss);
    close(&format!("{what} Q mean"), f.q_mean, w.q_mean);
    close(&format!("{what} lambda"), f.lambda, w.lambda);
}

/// `flex` and `wgpu` (the same weights) through the same `UPDATES` updates on `batch`, then the
/// same greedy actions and Q values on `probe` observations (`rows` of them, with `actions`).
#[allow(clippy::too_many_arguments)]
fn same_run(
    what: &str,
    mut flex: Box<dyn Agent>,
    wgpu_agent: Box<dyn Agent>,
    batch: &HostRows,
    probe: &[f32],
    rows: usize,
    actions: &[f32],
    devs: (&Device, &Device),
) {
    let dir = std::env::temp_dir().join(format!("rac-wgpu-{}-{what}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    flex.save(&dir).unwrap();
    let mut wgpu_agent = wgpu_agent.load(&dir).unwrap();
    std::fs::remove_dir_all(&dir).ok();
    let (mut rf, mut rw) = (ChaCha8Rng::seed_from_u64(5), ChaCha8Rng::seed_from_u64(5));
    for step in 0..UPDATES {
        // Measure every update on both (the device path reads nothing otherwise).
        flex.request_diagnostics();
        wgpu_agent.request_diagnostics();
        let mb = || Minibatch::from(batch.batch());
        let f = flex.update(mb(), devs.0, &mut rf).unwrap();
        let w = wgpu_agent.update(mb(), devs.1, &mut rw).unwrap();
        close_metrics(&format!("{what} update {step}"), &f, &w);
    }
    let (gf, gw) = (
        flex.greedy(probe, rows, devs.0).unwrap(),
        wgpu_agent.greedy(probe, rows, devs.1).unwrap(),
    );
    for (i, (a, b)) in gf.iter().zip(&gw).enumerate() {
        match (a, b) {
            (Act::Continuous(a), Act::Continuous(b)) => {
                for (x, y) in a.iter().zip(b) {
                    assert!(
                        (x - y).abs() <= TOL,
                        "{what}: greedy row {i}: {a:?} vs {b:?}"
                    );
                }
            }
            (a, b) => assert_eq!(format!("{a:?}"), format!("{b:?}"), "{what}: greedy row {i}"),
        }
    }
    let (qf, qw) = (
        flex.q_values(probe, actions, devs.0),
        wgpu_agent.q_values(probe, actions, devs.1),
    );
    assert_eq!(qf.len(), qw.len(), "{what}: Q values");
    for (x, y) in qf.iter().zip(&qw) {
        close(&format!("{what} Q value"), *x, *y);
    }
    eprintln!(
        "{what}: largest relative difference {:.2e}",
        WORST.with(|w| w.replace(0.0))
    );
}

#[test]
fn the_wgpu_learners_give_flex_s_numbers() {
    let _generator = hold();
    let flex = Device::flex().autodiff();
    let wgpu = wgpu();
    let wave = |k: usize| (k as f32 * 0.71).sin();
    let continuous = HostRows {
        action: (0..64 * 2).map(wave).collect(),
        ..data(64)
    };
    let probe: Vec<f32> = (0..8 * 4).map(|k| (k as f32 * 0.29).cos()).collect();
    let probe_actions: Vec<f32> = (0..8 * 2).map(|k| (k as f32 * 0.41).sin()).collect();
    let discrete_actions: Vec<f32> = (0..8).map(|i| (i % 3) as f32).collect();
    let auto = LambdaSetting::Auto {
        init: 0.5,
        target: -2.0,
    };
    for placement in [Placement::Host, Placement::Device] {
        for (spec, lambda) in [("shannon", LambdaSetting::Fixed(0.2)), ("tsallis", auto)] {
            let build = |dev: &Device| {
                seeded(dev, 3, || {
                    let reg = parse_spec(spec).unwrap();
                    ContinuousRac::new(4, 2, reg, lambda, config(placement), dev)
                })
            };
            same_run(
                &format!("continuous {spec} {placement}"),
                Box::new(build(&flex)),
                Box::new(build(&wgpu)),
                &continuous,
                &probe,
                8,
                &probe_actions,
                (&flex, &wgpu),
            );
        }
        let build = |dev: &Device| {
            seeded(dev, 4, || {
                let reg = parse_spec("tsallis").unwrap();
                DiscreteRac::new(&[4], 3, reg, 0.1, config(placement), dev)
            })
        };
        same_run(
            &format!("discrete tsallis {placement}"),
            Box::new(build(&flex)),
            Box::new(build(&wgpu)),
            &data(64),
            &probe,
            8,
            &discrete_actions,
            (&flex, &wgpu),
        );
    }
}
