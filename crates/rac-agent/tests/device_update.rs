//! The device-resident update (`Placement::Device`) against the host one: the same numbers on
//! flex, bit for bit (a fixed and a learned lambda), a checkpoint that moves between the two,
//! and the periodic divergence check that puts the learner back to its last good state.

use burn::tensor::{Device, Distribution, Int, Tensor};
use rac_agent::continuous::{Batch, ContinuousRac, RacConfig};
use rac_agent::discrete::{DiscreteBatch, DiscreteRac};
use rac_agent::learner::agent::Learner;
use rac_agent::learner::config::Placement;
use rac_agent::learner::temperature::LambdaSetting;
use rac_agent::nets::init::{hold, seeded};
use rac_core::parse_spec;

mod support;
use support::flat;

fn config(placement: Placement, sync_every: u64) -> RacConfig {
    RacConfig {
        hidden: vec![16, 16],
        lr: 1e-2,
        optimizer: placement,
        sync_every,
        ..RacConfig::default()
    }
}

fn batch(dev: &Device, reward_scale: f32) -> Batch {
    let b = 32;
    let u = || Distribution::Uniform(-1.0, 1.0);
    Batch {
        obs: Tensor::random([b, 3], u(), dev),
        action: Tensor::random([b, 2], u(), dev),
        reward: Tensor::random([b], u(), dev).mul_scalar(reward_scale),
        next_obs: Tensor::random([b, 3], u(), dev),
        terminated: Tensor::zeros([b], dev),
    }
}

fn noise(dev: &Device) -> Tensor<2> {
    Tensor::random(
        [32, 2],
        Distribution::Normal(0.0, 1.0),
        &dev.clone().inner(),
    )
}

fn continuous(spec: &str, lambda: LambdaSetting, cfg: RacConfig, dev: &Device) -> ContinuousRac {
    seeded(dev, 7, || {
        ContinuousRac::new(3, 2, parse_spec(spec).unwrap(), lambda, cfg, dev)
    })
}

#[test]
fn the_device_update_gives_the_host_update_s_numbers_on_flex() {
    let _generator = hold();
    let dev = Device::flex().autodiff();
    let auto = LambdaSetting::Auto {
        init: 0.5,
        target: -2.0,
    };
    for (spec, lambda) in [
        ("shannon", LambdaSetting::Fixed(0.2)),
        ("tsallis", LambdaSetting::Fixed(0.2)),
        ("exp", auto),
        ("cos", auto),
    ] {
        let mut host = continuous(spec, lambda, config(Placement::Host, 100), &dev);
        let mut device = continuous(spec, lambda, config(Placement::Device, 100), &dev);
        assert_eq!(flat(&host.state.actor), flat(&device.state.actor));
        dev.seed(11);
        for step in 0..30 {
            let (b, e1, e2) = (batch(&dev, 1.0), noise(&dev), noise(&dev));
            let h = host.update_with_noise(&b, e1.clone(), e2.clone()).unwrap();
            // Every fifth update measured, as the loop's logged updates are.
            if step % 5 == 0 {
                device.request_diagnostics();
            }
            let d = device.update_with_noise(&b, e1, e2).unwrap();
            assert!(h.measured);
            assert_eq!(d.measured, step % 5 == 0, "{spec} step {step}");
            if d.measured {
                assert_eq!(
                    (h.critic_loss, h.actor_loss, h.q_mean, h.lambda),
                    (d.critic_loss, d.actor_loss, d.q_mean, d.lambda),
                    "{spec} step {step}"
                );
            } else {
                assert!(d.critic_loss.is_nan() && d.actor_loss.is_nan());
            }
        }
        let pairs = [
            (flat(&host.state.actor), flat(&device.state.actor)),
            (flat(&host.state.critic), flat(&device.state.critic)),
            (
                flat(&host.state.critic_target),
                flat(&device.state.critic_target),
            ),
        ];
        for (h, d) in pairs {
            assert_eq!(h, d, "{spec}: not bit for bit");
        }
        assert_eq!(
            host.state.temperature.value(),
            device.state.temperature.value(),
            "{spec}"
        );
    }
}

#[test]
fn the_discrete_device_update_is_the_host_update_bit_for_bit() {
    let _generator = hold();
    let dev = Device::flex().autodiff();
    for spec in ["shannon", "tsallis"] {
        let make = |p| {
            seeded(&dev, 3, || {
                DiscreteRac::new(
                    &[4],
                    3,
                    parse_spec(spec).unwrap(),
                    0.1,
                    config(p, 100),
                    &dev,
                )
            })
        };
        let (mut host, mut device) = (make(Placement::Host), make(Placement::Device));
        dev.seed(5);
        for _ in 0..20 {
            let b = 32;
            let u = || Distribution::Uniform(-1.0, 1.0);
            let batch = DiscreteBatch {
                obs: Tensor::random([b, 4], u(), &dev),
                action: Tensor::<1, Int>::from_ints([0, 1, 2, 1].repeat(8).as_slice(), &dev),
                reward: Tensor::random([b], u(), &dev),
                next_obs: Tensor::random([b, 4], u(), &dev),
                terminated: Tensor::zeros([b], &dev),
            };
            host.update(&batch).unwrap();
            device.update(&batch).unwrap();
        }
        assert_eq!(flat(&host.state.actor), flat(&device.state.actor), "{spec}");
        assert_eq!(
            flat(&host.state.critic),
            flat(&device.state.critic),
            "{spec}"
        );
    }
}

#[test]
fn a_non_finite_loss_is_found_at_the_next_check_and_the_last_good_state_comes_back() {
    let _generator = hold();
    let dev = Device::flex().autodiff();
    let fixed = LambdaSetting::Fixed(0.2);
    let mut rac = continuous("tsallis", fixed, config(Placement::Device, 3), &dev);
    dev.seed(1);
    let step = |rac: &mut ContinuousRac, scale: f32| {
        let (b, e1, e2) = (batch(&dev, scale), noise(&dev), noise(&dev));
        rac.update_with_noise(&b, e1, e2)
    };
    // Updates 1-3 are finite; the third is the check, which keeps this state.
    for _ in 0..3 {
        step(&mut rac, 1.0).unwrap();
    }
    let good = (
        flat(&rac.state.actor),
        flat(&rac.state.critic),
        flat(&rac.state.critic_target),
    );
    assert_eq!(rac.state.updates.done, 3);
    // Update 4 is finite, update 5 has a NaN reward: neither reads anything, so both pass...
    step(&mut rac, 1.0).unwrap();
    step(&mut rac, f32::NAN).unwrap();
    assert!(!rac.params_finite(), "the NaN batch did reach the weights");
    // ...and update 6 is the check: the learner goes back to its state after update 3.
    let err = step(&mut rac, 1.0).unwrap_err();
    assert_eq!(
        err.what,
        "the critic loss of an update since the last check"
    );
    assert_eq!(err.undone, 3);
    assert!(err.to_string().contains("went back 3 updates"), "{err}");
    assert!(rac.params_finite());
    assert_eq!(rac.state.updates.done, 3);
    let back = (
        flat(&rac.state.actor),
        flat(&rac.state.critic),
        flat(&rac.state.critic_target),
    );
    assert!(back == good, "not the state of the last good check");
    // The flags were read: training could go on from here.
    assert!(rac.sync().is_ok());
    step(&mut rac, 1.0).unwrap();

    // An explicit check (the loop's, before each checkpoint) finds a failure at once.
    step(&mut rac, f32::NAN).unwrap();
    let err = rac.sync().unwrap_err();
    assert_eq!(err.undone, 2);
    assert!(rac.params_finite());

    // A measured update reads its numbers and checks at once.
    rac.request_diagnostics();
    let err = step(&mut rac, f32::NAN).unwrap_err();
    assert_eq!(err.undone, 1);
    // The host path refuses the update itself and changes nothing.
    let mut host = continuous("tsallis", fixed, config(Placement::Host, 3), &dev);
    let before = flat(&host.state.actor);
    let err = step(&mut host, f32::NAN).unwrap_err();
    assert_eq!((err.what, err.undone), ("critic loss", 0));
    assert_eq!(flat(&host.state.actor), before);
}

#[test]
fn a_checkpoint_moves_between_the_host_and_the_device_optimizer() {
    let _generator = hold();
    let dev = Device::flex().autodiff();
    let auto = LambdaSetting::Auto {
        init: 0.5,
        target: -2.0,
    };
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("device_checkpoint");
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let mut device = continuous("shannon", auto, config(Placement::Device, 100), &dev);
    dev.seed(2);
    let fixed_batches: Vec<_> = (0..6)
        .map(|_| (batch(&dev, 1.0), noise(&dev), noise(&dev)))
        .collect();
    for (b, e1, e2) in &fixed_batches[..3] {
        device.update_with_noise(b, e1.clone(), e2.clone()).unwrap();
    }
    device.save(&dir).unwrap();
    // Into a host learner, and into a fresh device learner: both continue as the original.
    let host = continuous("shannon", auto, config(Placement::Host, 100), &dev);
    let mut host = host.load(&dir).unwrap();
    let fresh = continuous("shannon", auto, config(Placement::Device, 100), &dev);
    let mut reloaded = fresh.load(&dir).unwrap();
    assert_eq!(
        host.state.temperature.value(),
        device.state.temperature.value()
    );
    for (b, e1, e2) in &fixed_batches[3..] {
        device.update_with_noise(b, e1.clone(), e2.clone()).unwrap();
        host.update_with_noise(b, e1.clone(), e2.clone()).unwrap();
        reloaded
            .update_with_noise(b, e1.clone(), e2.clone())
            .unwrap();
    }
    // A loaded device learner's last good state is the loaded one, not its initial networks.
    let mut again = continuous("shannon", auto, config(Placement::Device, 100), &dev)
        .load(&dir)
        .unwrap();
    let loaded = flat(&again.state.actor);
    let (b, e1, e2) = (batch(&dev, f32::NAN), noise(&dev), noise(&dev));
    again.update_with_noise(&b, e1, e2).unwrap();
    assert_eq!(again.sync().unwrap_err().undone, 1);
    assert_eq!(flat(&again.state.actor), loaded);
    for other in [&host, &reloaded] {
        assert_eq!(flat(&other.state.actor), flat(&device.state.actor));
        assert_eq!(flat(&other.state.critic), flat(&device.state.critic));
        assert_eq!(
            other.state.temperature.value(),
            device.state.temperature.value()
        );
    }
}
