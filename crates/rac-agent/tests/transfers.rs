//! Host-device transfers per update, counted by instrumentation: `rac_agent::learner::update::
//! host_reads` counts every read back to the host the crate makes, `host_writes` every upload,
//! on every thread (this file holds one test so that no other test's transfers are counted).
//! On a GPU each read is a synchronization and each upload a copy.
//!
//! Reads: the host path reads its losses and statistics (one read) and copies every parameter
//! and its gradient to the host for the fused Adam; the device path reads nothing, except at
//! its periodic check (one read) and on an update asked to measure. Uploads: an update through
//! the `Agent` trait sends its minibatch and its noise in one transfer (a minibatch already on
//! the device: the noise alone, or nothing for the discrete learner); the host Adam adds one
//! copy back per parameter tensor.

use burn::tensor::Device;
use rac_agent::continuous::{ContinuousRac, RacConfig};
use rac_agent::discrete::DiscreteRac;
use rac_agent::learner::agent::{Agent, Learner, Minibatch};
use rac_agent::learner::config::Placement;
use rac_agent::learner::temperature::LambdaSetting;
use rac_agent::learner::update::{host_reads, host_writes};
use rac_core::parse_spec;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

mod support;
use rac_agent::learner::agent::HostRows;
use rac_agent::nets::init::hold;
use support::data;

fn config(optimizer: Placement) -> RacConfig {
    RacConfig {
        hidden: vec![16, 16],
        optimizer,
        sync_every: 4,
        ..RacConfig::default()
    }
}

/// The (reads, uploads) of each of `n` updates of `agent` on `batch`.
fn transfers_per_update(agent: &mut dyn Agent, batch: Minibatch, n: usize) -> Vec<(u64, u64)> {
    let dev = Device::flex().autodiff();
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    (0..n)
        .map(|_| {
            let (reads, writes) = (host_reads(), host_writes());
            agent.update(batch, &dev, &mut rng).unwrap();
            (host_reads() - reads, host_writes() - writes)
        })
        .collect()
}

#[test]
fn the_device_update_reads_nothing_back_and_uploads_its_batch_once() {
    let _generator = hold();
    let dev = Device::flex().autodiff();
    let auto = LambdaSetting::Auto {
        init: 0.5,
        target: -2.0,
    };
    let wave = |k: usize| (k as f32 * 0.71).sin();
    let continuous = HostRows {
        action: (0..32 * 2).map(wave).collect(),
        ..data(32)
    };
    let mut rng = ChaCha8Rng::seed_from_u64(2);
    for lambda in [LambdaSetting::Fixed(0.2), auto] {
        for placement in [Placement::Host, Placement::Device] {
            let mut rac = ContinuousRac::new(
                4,
                2,
                parse_spec("tsallis").unwrap(),
                lambda,
                config(placement),
                &dev,
            );
            // The host path: one read of the losses, and the host Adam's two copies (weights
            // and gradient) per parameter tensor, 18 here (three linear layers of the actor and
            // of each twin critic, weight and bias), 36 copies, and its copy back of each, 18
            // uploads beside the batch's one; a learned lambda adds its value and its own
            // Adam's 2 reads and 1 upload. The device path: the batch's upload, and nothing
            // read but every fourth update's check.
            let want: Vec<(u64, u64)> = match (placement, lambda) {
                (Placement::Host, LambdaSetting::Fixed(_)) => vec![(37, 19); 8],
                (Placement::Host, LambdaSetting::Auto { .. }) => vec![(40, 20); 8],
                (Placement::Device, _) => [0, 0, 0, 1, 0, 0, 0, 1].map(|r| (r, 1)).to_vec(),
            };
            assert_eq!(
                transfers_per_update(&mut rac, continuous.batch().into(), 8),
                want,
                "{placement} {lambda:?}"
            );
            if placement == Placement::Device {
                // Asked to measure: the numbers in one read, and the check in another.
                rac.request_diagnostics();
                let before = host_reads();
                let m =
                    Learner::update(&mut rac, continuous.batch().into(), &dev, &mut rng).unwrap();
                assert!(m.measured && m.critic_loss.is_finite());
                assert!(host_reads() - before >= 2);
            }
        }
    }
    // The discrete learner, device path: one upload, no reads between checks either.
    let mut rac = DiscreteRac::new(
        &[4],
        3,
        parse_spec("tsallis").unwrap(),
        0.1,
        config(Placement::Device),
        &dev,
    );
    assert_eq!(
        transfers_per_update(&mut rac, data(32).batch().into(), 8),
        [0, 0, 0, 1, 0, 0, 0, 1].map(|r| (r, 1)).to_vec()
    );
    // A minibatch already on the device (a device replay buffer's gather): the discrete update
    // uploads nothing, the continuous one its noise alone.
    let on_device = data(32).batch().upload(&[], &dev).batch;
    assert_eq!(
        transfers_per_update(&mut rac, Minibatch::Device(&on_device), 4),
        [0, 0, 0, 1].map(|r| (r, 0)).to_vec()
    );
    let on_device = continuous.batch().upload(&[], &dev).batch;
    let mut rac = ContinuousRac::new(
        4,
        2,
        parse_spec("tsallis").unwrap(),
        LambdaSetting::Fixed(0.2),
        config(Placement::Device),
        &dev,
    );
    assert_eq!(
        transfers_per_update(&mut rac, Minibatch::Device(&on_device), 4),
        [0, 0, 0, 1].map(|r| (r, 1)).to_vec()
    );
}
