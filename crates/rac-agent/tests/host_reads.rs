//! Host reads per update, counted by instrumentation (`rac_agent::update::host_reads` counts
//! every read back to the host the crate makes, on every thread; this file holds one test so
//! that no other test's reads are counted). The host path reads its losses and statistics (one
//! read) and copies every parameter and its gradient to the host for the fused Adam; the device
//! path reads nothing, except at its periodic check (one read) and on an update asked to
//! measure. On a GPU each read is a synchronization.

use burn::tensor::{Device, Distribution, Int, Tensor};
use rac_agent::agent::Agent;
use rac_agent::config::Placement;
use rac_agent::continuous::{Batch, ContinuousRac, RacConfig};
use rac_agent::discrete::{DiscreteBatch, DiscreteRac};
use rac_agent::temperature::LambdaSetting;
use rac_agent::update::host_reads;
use rac_core::parse_spec;

fn config(optimizer: Placement) -> RacConfig {
    RacConfig {
        hidden: vec![16, 16],
        optimizer,
        sync_every: 4,
        ..RacConfig::default()
    }
}

/// The reads of each of `n` calls of `update`.
fn reads_per_update(n: usize, mut update: impl FnMut(usize)) -> Vec<u64> {
    (0..n)
        .map(|i| {
            let before = host_reads();
            update(i);
            host_reads() - before
        })
        .collect()
}

#[test]
fn the_device_update_reads_nothing_back_between_its_checks() {
    let dev = Device::flex().autodiff();
    let u = || Distribution::Uniform(-1.0, 1.0);
    let auto = LambdaSetting::Auto {
        init: 0.5,
        target: -2.0,
    };
    for lambda in [LambdaSetting::Fixed(0.2), auto] {
        for placement in [Placement::Host, Placement::Device] {
            let mut rac = ContinuousRac::new(
                3,
                2,
                parse_spec("tsallis").unwrap(),
                lambda,
                config(placement),
                &dev,
            );
            let batch = Batch {
                obs: Tensor::random([32, 3], u(), &dev),
                action: Tensor::random([32, 2], u(), &dev),
                reward: Tensor::random([32], u(), &dev),
                next_obs: Tensor::random([32, 3], u(), &dev),
                terminated: Tensor::zeros([32], &dev),
            };
            let reads = reads_per_update(8, |_| {
                rac.update(&batch).unwrap();
            });
            // The host path: one read of the losses, and the host Adam's two copies (weights
            // and gradient) per parameter tensor: 18 tensors here (three linear layers of the
            // actor and of each twin critic, weight and bias), 36 copies; a learned lambda adds
            // its value and its own Adam's 2. The device path: nothing but every fourth
            // update's check.
            let want: Vec<u64> = match (placement, lambda) {
                (Placement::Host, LambdaSetting::Fixed(_)) => vec![37; 8],
                (Placement::Host, LambdaSetting::Auto { .. }) => vec![40; 8],
                (Placement::Device, _) => vec![0, 0, 0, 1, 0, 0, 0, 1],
            };
            assert_eq!(reads, want, "{placement} {lambda:?}");
            if placement == Placement::Device {
                // Asked to measure: the numbers in one read, and the check in another.
                rac.request_diagnostics();
                let before = host_reads();
                let m = rac.update(&batch).unwrap();
                assert!(m.measured && m.critic_loss.is_finite());
                assert!(host_reads() - before >= 2);
            }
        }
    }
    // The discrete learner, device path: no reads between checks either.
    let mut rac = DiscreteRac::new(
        &[4],
        3,
        parse_spec("tsallis").unwrap(),
        0.1,
        config(Placement::Device),
        &dev,
    );
    let batch = DiscreteBatch {
        obs: Tensor::random([32, 4], u(), &dev),
        action: Tensor::<1, Int>::from_ints([0, 1, 2, 1].repeat(8).as_slice(), &dev),
        reward: Tensor::random([32], u(), &dev),
        next_obs: Tensor::random([32, 4], u(), &dev),
        terminated: Tensor::zeros([32], &dev),
    };
    let reads = reads_per_update(8, |_| {
        rac.update(&batch).unwrap();
    });
    assert_eq!(reads, vec![0, 0, 0, 1, 0, 0, 0, 1]);
}
