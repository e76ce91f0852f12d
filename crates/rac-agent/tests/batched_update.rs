//! The stacked population learner (`rac_agent::batched::StackedRac`) against the members
//! trained one by one: K continuous learners with different regularizers and lambdas, stacked,
//! then given the same minibatches and noise as the same learners updated separately. Each
//! member's actor, critics and target critics must stay those of its own learner (tolerance:
//! the largest difference of any weight at most 1e-5 of the largest weight of that network;
//! the two sum the batch in different orders, so bit-equality is not promised). Also: the
//! guard finds the member that diverged and puts the population back, and what cannot be
//! stacked is refused with the reason.

use burn::tensor::{Device, Distribution, Tensor};
use rac_agent::batched::{BatchError, StackedBatch, StackedRac};
use rac_agent::continuous::{Batch, ContinuousRac, RacConfig};
use rac_agent::learner::config::Placement;
use rac_agent::learner::temperature::LambdaSetting;
use rac_agent::nets::init::{hold, seeded};
use rac_core::parse_spec;

mod support;
use support::flat;

/// The largest |a - b| over the largest |b|.
fn relative_difference(a: &[f32], b: &[f32]) -> f64 {
    assert_eq!(a.len(), b.len(), "parameter counts differ");
    let scale = b.iter().fold(0f64, |m, &x| m.max(f64::from(x).abs()));
    let diff = a.iter().zip(b).fold(0f64, |m, (&x, &y)| {
        m.max((f64::from(x) - f64::from(y)).abs())
    });
    diff / scale.max(1e-12)
}

fn config(placement: Placement, sync_every: u64) -> RacConfig {
    RacConfig {
        hidden: vec![16, 16],
        lr: 1e-2,
        tau: 0.05,
        target_update_interval: 2,
        optimizer: placement,
        sync_every,
        ..RacConfig::default()
    }
}

const BATCH: usize = 32;

fn batch(dev: &Device, reward: f32) -> Batch {
    let u = || Distribution::Uniform(-1.0, 1.0);
    let terminated: Vec<f32> = (0..BATCH).map(|i| f32::from(i % 7 == 0)).collect();
    Batch {
        obs: Tensor::random([BATCH, 3], u(), dev),
        action: Tensor::random([BATCH, 2], u(), dev),
        reward: Tensor::random([BATCH], u(), dev).mul_scalar(reward),
        next_obs: Tensor::random([BATCH, 3], u(), dev),
        terminated: Tensor::from_floats(terminated.as_slice(), dev),
    }
}

fn noise(dev: &Device) -> Tensor<2> {
    let plain = dev.clone().inner();
    Tensor::random([BATCH, 2], Distribution::Normal(0.0, 1.0), &plain)
}

fn stack_noise(parts: &[Tensor<2>]) -> Tensor<3> {
    Tensor::cat(
        parts.iter().map(|t| t.clone().unsqueeze_dim(0)).collect(),
        0,
    )
}

/// Member `k`: its regularizer, lambda and initialization seed. Two share shannon (one group).
const MEMBERS: [(&str, f64, u64); 4] = [
    ("shannon", 0.2, 1),
    ("tsallis", 0.1, 2),
    ("exp", 0.5, 3),
    ("shannon", 0.05, 4),
];

fn learner(
    spec: &str,
    lambda: LambdaSetting,
    seed: u64,
    cfg: RacConfig,
    dev: &Device,
) -> ContinuousRac {
    seeded(dev, seed, || {
        ContinuousRac::new(3, 2, parse_spec(spec).unwrap(), lambda, cfg, dev)
    })
}

fn members(cfg: &RacConfig, dev: &Device) -> Vec<ContinuousRac> {
    MEMBERS
        .iter()
        .map(|&(spec, lambda, seed)| learner(spec, lambda.into(), seed, cfg.clone(), dev))
        .collect()
}

/// `updates` updates of each learner of `separate` and of `stacked`, member `k` on the
/// minibatch and noise learner `k` gets.
fn train_both(
    separate: &mut [ContinuousRac],
    stacked: &mut StackedRac,
    updates: usize,
    dev: &Device,
) {
    for _ in 0..updates {
        let batches: Vec<Batch> = (0..separate.len()).map(|_| batch(dev, 1.0)).collect();
        let e1: Vec<Tensor<2>> = (0..separate.len()).map(|_| noise(dev)).collect();
        let e2: Vec<Tensor<2>> = (0..separate.len()).map(|_| noise(dev)).collect();
        for (k, m) in separate.iter_mut().enumerate() {
            m.update_with_noise(&batches[k], e1[k].clone(), e2[k].clone())
                .unwrap();
        }
        stacked
            .update_with_noise(
                &StackedBatch::stack(&batches),
                stack_noise(&e1),
                stack_noise(&e2),
            )
            .unwrap();
    }
}

#[test]
fn each_stacked_member_trains_as_its_own_learner_does() {
    let _generator = hold();
    let dev = Device::flex().autodiff();
    for placement in [Placement::Host, Placement::Device] {
        let cfg = config(placement, 5);
        let mut separate = members(&cfg, &dev);
        let refs: Vec<&ContinuousRac> = separate.iter().collect();
        let mut stacked = StackedRac::stack(&refs).unwrap();
        assert_eq!(stacked.members(), 4);
        assert_eq!(stacked.regularizer_groups(), 3, "two members share shannon");
        dev.seed(11);
        train_both(&mut separate, &mut stacked, 20, &dev);
        assert_eq!(stacked.updates(), 20);
        let mut worst = 0f64;
        for (k, m) in separate.iter().enumerate() {
            let (actor, critic, target) = stacked.member(k);
            for (name, own, theirs) in [
                ("actor", flat(&actor), flat(&m.state.actor)),
                ("critic", flat(&critic), flat(&m.state.critic)),
                ("target critic", flat(&target), flat(&m.state.critic_target)),
            ] {
                let d = relative_difference(&own, &theirs);
                worst = worst.max(d);
                assert!(
                    d <= 1e-5,
                    "{placement}: member {k}'s {name} differs by {d:e}"
                );
            }
            // The networks did move: the comparison is of trained weights.
            let fresh = learner(
                MEMBERS[k].0,
                MEMBERS[k].1.into(),
                MEMBERS[k].2,
                cfg.clone(),
                &dev,
            );
            assert!(relative_difference(&flat(&actor), &flat(&fresh.state.actor)) > 1e-3);
        }
        println!("{placement}: largest relative weight difference {worst:e} (tolerance 1e-5)");
    }
}

#[test]
fn the_guard_names_the_member_that_diverged_and_puts_the_population_back() {
    let _generator = hold();
    let dev = Device::flex().autodiff();
    let cfg = config(Placement::Device, 3);
    let learners = members(&cfg, &dev);
    let refs: Vec<&ContinuousRac> = learners.iter().collect();
    let mut stacked = StackedRac::stack(&refs).unwrap();
    dev.seed(2);
    // Member 1's rewards are NaN in update 5 only.
    let step = |stacked: &mut StackedRac, bad: bool| {
        let batches: Vec<Batch> = (0..4)
            .map(|k| batch(&dev, if bad && k == 1 { f32::NAN } else { 1.0 }))
            .collect();
        let e: Vec<Tensor<2>> = (0..4).map(|_| noise(&dev)).collect();
        stacked.update_with_noise(
            &StackedBatch::stack(&batches),
            stack_noise(&e),
            stack_noise(&e),
        )
    };
    for _ in 0..3 {
        step(&mut stacked, false).unwrap();
    }
    let good: Vec<Vec<f32>> = (0..4).map(|k| flat(&stacked.member(k).1)).collect();
    step(&mut stacked, false).unwrap();
    step(&mut stacked, true).unwrap();
    let err = step(&mut stacked, false).unwrap_err();
    assert_eq!(
        err,
        BatchError::Diverged {
            members: vec![1],
            undone: 3
        }
    );
    assert!(err.to_string().contains("members [1]"), "{err}");
    assert_eq!(stacked.updates(), 3);
    for (k, g) in good.iter().enumerate() {
        assert_eq!(&flat(&stacked.member(k).1), g, "member {k} is not back");
    }
    // The flags were read: training goes on from the good state.
    assert!(stacked.check().is_ok());
    step(&mut stacked, false).unwrap();
}

#[test]
fn learners_a_stack_cannot_hold_are_refused_with_the_reason() {
    let _generator = hold();
    let dev = Device::flex().autodiff();
    let cfg = config(Placement::Device, 3);
    let why = |learners: &[ContinuousRac]| {
        let refs: Vec<&ContinuousRac> = learners.iter().collect();
        match StackedRac::stack(&refs) {
            Err(BatchError::Unstackable(why)) => why,
            Err(other) => panic!("{other}"),
            Ok(_) => panic!("stacked"),
        }
    };
    assert!(why(&[]).contains("at least one member"));
    let auto = LambdaSetting::Auto {
        init: 0.5,
        target: -2.0,
    };
    let fixed = learner("shannon", 0.2.into(), 1, cfg.clone(), &dev);
    let learned = learner("shannon", auto, 2, cfg.clone(), &dev);
    assert!(why(&[fixed, learned]).contains("member 1 learns lambda"));
    let other_lr = RacConfig {
        lr: 3e-4,
        ..cfg.clone()
    };
    let a = learner("shannon", 0.2.into(), 1, cfg.clone(), &dev);
    let b = learner("shannon", 0.2.into(), 2, other_lr, &dev);
    assert!(why(&[a, b]).contains("member 1's settings differ"));
    let fresh = learner("shannon", 0.2.into(), 1, cfg.clone(), &dev);
    let mut trained = learner("shannon", 0.2.into(), 2, cfg.clone(), &dev);
    dev.seed(3);
    trained
        .update_with_noise(&batch(&dev, 1.0), noise(&dev), noise(&dev))
        .unwrap();
    assert!(why(&[fresh, trained]).contains("stand at one update"));
}

/// Trained learners (a resumed population's) stack with their Adam moments and update count,
/// and come back out as they went in: member `k` written back into a fresh learner holds
/// exactly learner `k`'s networks. Trained on, stack and learners stay within the tolerance of
/// the first test; moments lost in the stack would break it (Adam's bias correction alone
/// scales the first steps of fresh moments several times over).
#[test]
fn trained_learners_stack_with_their_moments_and_come_back_out_unchanged() {
    let _generator = hold();
    let dev = Device::flex().autodiff();
    for placement in [Placement::Host, Placement::Device] {
        let cfg = config(placement, 1);
        let mut separate = members(&cfg, &dev);
        dev.seed(21);
        for _ in 0..5 {
            for m in separate.iter_mut() {
                m.update_with_noise(&batch(&dev, 1.0), noise(&dev), noise(&dev))
                    .unwrap();
            }
        }
        let refs: Vec<&ContinuousRac> = separate.iter().collect();
        let mut stacked = StackedRac::stack(&refs).unwrap();
        assert_eq!(stacked.updates(), 5);
        let fresh = |k: usize| {
            let (spec, lambda, seed) = MEMBERS[k];
            learner(spec, lambda.into(), seed + 100, cfg.clone(), &dev)
        };
        for (k, m) in separate.iter().enumerate() {
            let mut out = fresh(k);
            stacked.write_member(k, &mut out);
            assert_eq!(
                flat(&out.state.actor),
                flat(&m.state.actor),
                "{placement}: member {k}"
            );
            assert_eq!(flat(&out.state.critic), flat(&m.state.critic));
            assert_eq!(flat(&out.state.critic_target), flat(&m.state.critic_target));
            assert_eq!(out.state.updates, m.state.updates);
        }
        train_both(&mut separate, &mut stacked, 10, &dev);
        for (k, m) in separate.iter_mut().enumerate() {
            let mut out = fresh(k);
            stacked.write_member(k, &mut out);
            for (name, own, theirs) in [
                ("actor", flat(&out.state.actor), flat(&m.state.actor)),
                ("critic", flat(&out.state.critic), flat(&m.state.critic)),
            ] {
                let d = relative_difference(&own, &theirs);
                assert!(
                    d <= 1e-5,
                    "{placement}: member {k}'s {name} differs by {d:e}"
                );
            }
            // Written back, the member trains on as its own learner: one more update each.
            let (b, e1, e2) = (batch(&dev, 1.0), noise(&dev), noise(&dev));
            out.update_with_noise(&b, e1.clone(), e2.clone()).unwrap();
            m.update_with_noise(&b, e1, e2).unwrap();
            let d = relative_difference(&flat(&out.state.actor), &flat(&m.state.actor));
            assert!(
                d <= 1e-5,
                "{placement}: member {k} written back then updated: {d:e}"
            );
        }
    }
}
