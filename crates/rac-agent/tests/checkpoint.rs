//! Save, load into a fresh learner, and the next update is the same as the original's: the
//! networks, the target critics and the Adam states (moments, step count) all come back.

use burn::tensor::{Device, Distribution, Tensor};
use rac_agent::continuous::{Batch, ContinuousRac, RacConfig};
use rac_agent::learner::temperature::LambdaSetting;
use rac_agent::nets::init::{hold, seeded};
use rac_core::parse_spec;

fn values<const D: usize>(t: Tensor<D>) -> Vec<f64> {
    t.into_data().convert::<f64>().try_to_vec::<f64>().unwrap()
}

#[test]
fn a_loaded_learner_continues_exactly() {
    let _generator = hold();
    let dev = Device::flex().autodiff();
    dev.seed(0);
    let config = RacConfig {
        hidden: vec![16, 16],
        lr: 1e-2,
        ..RacConfig::default()
    };
    let make = || {
        ContinuousRac::new(
            3,
            2,
            parse_spec("tsallis").unwrap(),
            LambdaSetting::Auto {
                init: 0.5,
                target: -2.0,
            },
            config.clone(),
            &dev,
        )
    };
    let b = 32;
    let batch = Batch {
        obs: Tensor::random([b, 3], Distribution::Uniform(-1.0, 1.0), &dev),
        action: Tensor::random([b, 2], Distribution::Uniform(-1.0, 1.0), &dev),
        reward: Tensor::random([b], Distribution::Uniform(-1.0, 1.0), &dev),
        next_obs: Tensor::random([b, 3], Distribution::Uniform(-1.0, 1.0), &dev),
        terminated: Tensor::zeros([b], &dev),
    };
    let mut a = make();
    for _ in 0..5 {
        a.update(&batch).unwrap();
    }
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("agent_checkpoint");
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    a.save(&dir).unwrap();
    let mut b2 = make().load(&dir).unwrap();
    // The loaded learner holds its state in memory: the files may go at once (a resumed run
    // swaps its checkpoint directory; `eval` may load one a training run then replaces).
    std::fs::remove_dir_all(&dir).unwrap();
    let probe = Tensor::<2>::random([4, 3], Distribution::Uniform(-1.0, 1.0), &dev).inner();
    assert_eq!(
        values(a.state.actor.valid_deterministic(probe.clone())),
        values(b2.state.actor.valid_deterministic(probe.clone()))
    );
    assert_eq!(a.state.temperature.value(), b2.state.temperature.value());
    // The same noise for both next updates: identical results need the Adam states back.
    let ma = seeded(&dev, 7, || a.update(&batch).unwrap());
    let mb = seeded(&dev, 7, || b2.update(&batch).unwrap());
    assert_eq!(ma.critic_loss, mb.critic_loss);
    let (pa, pb) = (
        values(a.state.actor.valid_deterministic(probe.clone())),
        values(b2.state.actor.valid_deterministic(probe)),
    );
    for (x, y) in pa.iter().zip(&pb) {
        assert!(
            (x - y).abs() < 1e-6,
            "after one more update: {x} vs {y} (tol 1e-6)"
        );
    }
    assert!((a.state.temperature.value() - b2.state.temperature.value()).abs() < 1e-6);
    // A missing file is an error naming it, not a panic.
    let missing = make()
        .load(&dir.join("nope"))
        .err()
        .expect("an error")
        .to_string();
    assert!(missing.contains("actor.bpk"), "{missing}");
}
