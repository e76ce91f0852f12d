//! Host-device transfers per update of the stacked population learner, counted by the crate's
//! instrumentation (`rac_agent::learner::update::host_reads`, `host_writes`; one test in this file, so
//! that no other test's transfers are counted): with the device optimizer an update of all K
//! members reads nothing back and uploads nothing, except the divergence check every
//! `sync_every` updates (one read of all members' flags).

use burn::tensor::{Device, Distribution, Tensor};
use rac_agent::batched::{StackedBatch, StackedRac};
use rac_agent::continuous::{Batch, ContinuousRac, RacConfig};
use rac_agent::learner::config::Placement;
use rac_agent::learner::update::{host_reads, host_writes};
use rac_agent::nets::init::{hold, seeded};
use rac_core::parse_spec;

#[test]
fn a_population_update_reads_nothing_back_between_its_checks() {
    let _generator = hold();
    let dev = Device::flex().autodiff();
    let cfg = RacConfig {
        hidden: vec![16, 16],
        optimizer: Placement::Device,
        sync_every: 4,
        ..RacConfig::default()
    };
    let learners: Vec<ContinuousRac> = ["shannon", "tsallis", "cos"]
        .iter()
        .enumerate()
        .map(|(k, spec)| {
            seeded(&dev, k as u64, || {
                ContinuousRac::new(3, 2, parse_spec(spec).unwrap(), 0.1, cfg.clone(), &dev)
            })
        })
        .collect();
    let refs: Vec<&ContinuousRac> = learners.iter().collect();
    let mut population = StackedRac::stack(&refs).unwrap();
    let (k, b) = (3, 32);
    let u = || Distribution::Uniform(-1.0, 1.0);
    let batches: Vec<Batch> = (0..k)
        .map(|_| Batch {
            obs: Tensor::random([b, 3], u(), &dev),
            action: Tensor::random([b, 2], u(), &dev),
            reward: Tensor::random([b], u(), &dev),
            next_obs: Tensor::random([b, 3], u(), &dev),
            terminated: Tensor::zeros([b], &dev),
        })
        .collect();
    let batch = StackedBatch::stack(&batches);
    let plain = dev.clone().inner();
    let eps = Tensor::<3>::random([k, b, 2], Distribution::Normal(0.0, 1.0), &plain);
    let per_update: Vec<(u64, u64)> = (0..8)
        .map(|_| {
            let (reads, writes) = (host_reads(), host_writes());
            population
                .update_with_noise(&batch, eps.clone(), eps.clone())
                .unwrap();
            (host_reads() - reads, host_writes() - writes)
        })
        .collect();
    assert_eq!(
        per_update,
        [
            (0, 0),
            (0, 0),
            (0, 0),
            (1, 0),
            (0, 0),
            (0, 0),
            (0, 0),
            (1, 0)
        ],
        "(reads, uploads) per update"
    );
}
