//! Host-to-device copies per update, counted by instrumentation (`rac_agent::update::
//! host_writes` counts every upload the crate makes, on every thread; this file holds one test
//! so that no other test's uploads are counted). An update through the `Agent` trait uploads
//! its minibatch and its noise in one transfer; the host Adam adds one copy back per parameter
//! tensor (a learned lambda's one more). On a GPU each is a transfer.

use burn::tensor::Device;
use rac_agent::agent::{Agent, HostBatch};
use rac_agent::config::Placement;
use rac_agent::continuous::{ContinuousRac, RacConfig};
use rac_agent::discrete::DiscreteRac;
use rac_agent::temperature::LambdaSetting;
use rac_agent::update::host_writes;
use rac_core::parse_spec;
use rand::{Rng, SeedableRng};

fn config(optimizer: Placement) -> RacConfig {
    RacConfig {
        hidden: vec![16, 16],
        optimizer,
        sync_every: 4,
        ..RacConfig::default()
    }
}

/// A random minibatch of `b` rows: observations of 3 values, actions of `act` values (indices
/// below `n_actions` when that is given).
struct Rows {
    obs: Vec<f32>,
    action: Vec<f32>,
    reward: Vec<f32>,
    next_obs: Vec<f32>,
    terminated: Vec<f32>,
}

impl Rows {
    fn new(b: usize, act: usize, n_actions: Option<usize>) -> Rows {
        let mut rng = rand::rngs::StdRng::seed_from_u64(7);
        let mut u =
            |n: usize| -> Vec<f32> { (0..n).map(|_| rng.random_range(-1.0..1.0)).collect() };
        let action = match n_actions {
            Some(k) => (0..b).map(|i| (i % k) as f32).collect(),
            None => u(b * act),
        };
        Rows {
            obs: u(b * 3),
            action,
            reward: u(b),
            next_obs: u(b * 3),
            terminated: (0..b).map(|i| (i % 5 == 0) as u8 as f32).collect(),
        }
    }

    fn batch(&self) -> HostBatch<'_> {
        HostBatch {
            obs: &self.obs,
            action: &self.action,
            reward: &self.reward,
            next_obs: &self.next_obs,
            terminated: &self.terminated,
        }
    }
}

/// The uploads of each of `n` updates of `agent` on `rows`.
fn writes_per_update(agent: &mut dyn Agent, rows: &Rows, n: usize) -> Vec<u64> {
    let dev = Device::flex().autodiff();
    let mut rng = rand::rngs::StdRng::seed_from_u64(1);
    (0..n)
        .map(|_| {
            let before = host_writes();
            agent.update(&rows.batch(), &dev, &mut rng).unwrap();
            host_writes() - before
        })
        .collect()
}

#[test]
fn an_update_uploads_its_batch_and_noise_in_one_transfer() {
    let dev = Device::flex().autodiff();
    let auto = LambdaSetting::Auto {
        init: 0.5,
        target: -2.0,
    };
    let rows = Rows::new(32, 2, None);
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
            // The host path: the batch, then the host Adam's copy back of each of the 18
            // parameter tensors (three linear layers of the actor and of each twin critic,
            // weight and bias); a learned lambda adds its own Adam's copy back (its statistic
            // `h_phi` is computed on the device).
            let want = match (placement, lambda) {
                (Placement::Host, LambdaSetting::Fixed(_)) => 1 + 18,
                (Placement::Host, LambdaSetting::Auto { .. }) => 1 + 18 + 1,
                (Placement::Device, _) => 1,
            };
            assert_eq!(
                writes_per_update(&mut rac, &rows, 6),
                vec![want; 6],
                "{placement} {lambda:?}"
            );
        }
    }
    let rows = Rows::new(32, 1, Some(3));
    let mut rac = DiscreteRac::new(
        &[3],
        3,
        parse_spec("tsallis").unwrap(),
        0.1,
        config(Placement::Device),
        &dev,
    );
    assert_eq!(writes_per_update(&mut rac, &rows, 6), vec![1; 6]);
}
