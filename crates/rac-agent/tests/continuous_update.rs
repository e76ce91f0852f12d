//! The continuous learner's update on a small batch: losses finite, the critic fits a fixed
//! target, and a non-finite reward stops the update with a diagnostic, leaving the networks as
//! they were.

use burn::module::Module;
use burn::tensor::{Device, Distribution, Tensor};
use rac_agent::continuous::{Batch, ContinuousRac, RacConfig};
use rac_agent::nets::init::hold;
use rac_core::parse_spec;

fn batch(dev: &Device, reward_value: f32) -> Batch {
    let b = 64;
    Batch {
        obs: Tensor::random([b, 3], Distribution::Uniform(-1.0, 1.0), dev),
        action: Tensor::random([b, 1], Distribution::Uniform(-1.0, 1.0), dev),
        reward: Tensor::ones([b], dev).mul_scalar(reward_value),
        next_obs: Tensor::random([b, 3], Distribution::Uniform(-1.0, 1.0), dev),
        terminated: Tensor::ones([b], dev),
    }
}

fn values<const D: usize>(t: Tensor<D>) -> Vec<f64> {
    t.into_data().convert::<f64>().try_to_vec::<f64>().unwrap()
}

#[test]
fn the_critic_fits_terminal_rewards_and_nan_stops_the_update() {
    let _generator = hold();
    let dev = Device::flex().autodiff();
    dev.seed(0);
    for spec in ["shannon", "tsallis", "cos", "exp"] {
        let reg: rac_core::SharedRegularizer = parse_spec(spec).unwrap();
        let config = RacConfig {
            hidden: vec![32, 32],
            lr: 3e-3,
            ..RacConfig::default()
        };
        let mut rac = ContinuousRac::new(3, 1, reg, 0.1, config, &dev);
        // All transitions terminal with reward 1: the target is y = 1 whatever the policy.
        let data = batch(&dev, 1.0);
        let first = rac.update(&data).unwrap();
        let mut last = first;
        for _ in 0..200 {
            last = rac.update(&data).unwrap();
        }
        assert!(
            last.critic_loss < 0.05 * first.critic_loss.max(1e-3),
            "{spec}: critic loss {} -> {}",
            first.critic_loss,
            last.critic_loss
        );
        assert!(
            (last.q_mean - 1.0).abs() < 0.1,
            "{spec}: Q mean {} (want 1 +- 0.1)",
            last.q_mean
        );
        assert!(last.actor_loss.is_finite());

        let probe = Tensor::<2>::zeros([1, 3], &dev).inner();
        let before = values(rac.state.actor.valid_deterministic(probe.clone()));
        let q = |rac: &ContinuousRac| {
            let (obs, action) = (data.obs.clone().inner(), data.action.clone().inner());
            let target = rac.state.critic_target.min_q(obs.clone(), action.clone());
            (
                values(rac.state.critic.valid().min_q(obs, action)),
                values(target),
            )
        };
        let (q_before, updates_before) = (q(&rac), rac.state.updates.done);
        // The critic loss is NaN, the actor loss finite: nothing may step, the actor included.
        let err = rac.update(&batch(&dev, f32::NAN)).unwrap_err();
        assert_eq!(err.what, "critic loss", "{spec}");
        assert_eq!(
            values(rac.state.actor.valid_deterministic(probe)),
            before,
            "{spec}: the actor changed after a NaN loss"
        );
        assert_eq!(
            q(&rac),
            q_before,
            "{spec}: the critics changed after a NaN loss"
        );
        assert_eq!(
            rac.state.updates.done, updates_before,
            "{spec}: a refused update was counted"
        );
    }
}

#[test]
fn the_target_critics_move_only_every_target_update_interval_updates() {
    let _generator = hold();
    let dev = Device::flex().autodiff();
    dev.seed(3);
    let config = RacConfig {
        hidden: vec![16, 16],
        lr: 1e-2,
        tau: 1.0,
        target_update_interval: 3,
        ..RacConfig::default()
    };
    let mut rac = ContinuousRac::new(3, 1, parse_spec("tsallis").unwrap(), 0.1, config, &dev);
    let data = batch(&dev, 1.0);
    let probe = |rac: &ContinuousRac| {
        values(
            rac.state
                .critic_target
                .min_q(data.obs.clone().inner(), data.action.clone().inner()),
        )
    };
    let online = |rac: &ContinuousRac| {
        values(
            rac.state
                .critic
                .valid()
                .min_q(data.obs.clone().inner(), data.action.clone().inner()),
        )
    };
    let start = probe(&rac);
    for k in 1..=6 {
        rac.update(&data).unwrap();
        if k % 3 == 0 {
            // tau = 1: a copy of the online critics, exactly.
            assert_eq!(probe(&rac), online(&rac), "update {k}");
        } else if k < 3 {
            assert_eq!(
                probe(&rac),
                start,
                "update {k}: the targets must not move yet"
            );
        }
    }
    assert_eq!(rac.state.updates.done, 6);
}
