//! Wall-clock bench of a population's update: K continuous RAC learners at Hopper sizes (obs
//! 11, act 3, hidden 256-256, batch 256; shannon, tsallis and exp in turn, lambda 0.1) updated
//! as one stacked learner ([`StackedRac`], one batched update for all K) against the same K
//! learners updated one after another ([`ContinuousRac`], each its own update), in the same
//! process and rounds, both with the same optimizer placement. The table gives the median time
//! of one update of all K members and the ratio separate / stacked (above 1: the stack is
//! faster). This is the question of how a population trains on a GPU (`benches/gpu.sh`): one
//! launch per op for K members, or K.
//!
//! Method: a plain `main` printing one Markdown table; `WARMUP` untimed updates per case, then
//! `TIMED` timed ones, round-robin over the cases in `ROUNDS` rounds so that a slow period of a
//! shared machine hits all cases alike; the device is synchronized after every timed update.
//!
//! Run: `cargo bench -p rac-agent --bench population_update --profile dev`
//! Overrides: `RAC_BENCH_WARMUP` (default 3), `RAC_BENCH_TIMED` (default 20),
//! `RAC_BENCH_ROUNDS` (default 4), `RAC_BENCH_K` (default `1,4,8`), `RAC_BENCH_OPTIMIZER`
//! (`device`, the default, or `host`), `RAC_BENCH_DEVICE` (`flex`, the default, or `cuda` with
//! `--features cuda`).

#[path = "support.rs"]
mod support;
use burn::tensor::{Distribution, Tensor};
use rac_agent::batched::{StackedBatch, StackedRac};
use rac_agent::continuous::{Batch, ContinuousRac, RacConfig};
use rac_agent::learner::config::Placement;
use rac_agent::nets::init::seeded;
use rac_core::parse_spec;
use std::time::Instant;
use support::{bench_device, env_usize, hopper_batch, median, ACT, OBS};

const BATCH: usize = 256;
const REGS: [&str; 3] = ["shannon", "tsallis", "exp"];

/// One population, both ways, with its minibatches and noise.
struct Case {
    k: usize,
    stacked: StackedRac,
    separate: Vec<ContinuousRac>,
    batches: Vec<Batch>,
    stacked_batch: StackedBatch,
    eps: Vec<Tensor<2>>,
    stacked_eps: Tensor<3>,
}

impl Case {
    fn new(k: usize, placement: Placement, dev: &burn::tensor::Device) -> Self {
        let config = RacConfig {
            optimizer: placement,
            // The check reads the flags once per this many updates; the timed ones never hit it.
            sync_every: 1_000_000,
            ..RacConfig::default()
        };
        let separate: Vec<ContinuousRac> = (0..k)
            .map(|i| {
                seeded(dev, i as u64, || {
                    let reg = parse_spec(REGS[i % REGS.len()]).expect("a preset");
                    ContinuousRac::new(OBS, ACT, reg, 0.1, config.clone(), dev)
                })
            })
            .collect();
        let refs: Vec<&ContinuousRac> = separate.iter().collect();
        let stacked = StackedRac::stack(&refs).expect("fresh learners of one shape stack");
        let batches: Vec<Batch> = (0..k).map(|_| hopper_batch(BATCH, dev)).collect();
        let plain = dev.clone().inner();
        let normal = Distribution::Normal(0.0, 1.0);
        let stacked_eps = Tensor::<3>::random([k, BATCH, ACT], normal, &plain);
        let eps = (0..k)
            .map(|i| stacked_eps.clone().narrow(0, i, 1).squeeze_dim::<2>(0))
            .collect();
        Case {
            k,
            stacked,
            separate,
            stacked_batch: StackedBatch::stack(&batches),
            batches,
            eps,
            stacked_eps,
        }
    }

    fn stacked_update(&mut self) {
        let e = self.stacked_eps.clone();
        self.stacked
            .update_with_noise(&self.stacked_batch, e.clone(), e)
            .expect("finite");
    }

    fn separate_updates(&mut self) {
        for (i, learner) in self.separate.iter_mut().enumerate() {
            let e = self.eps[i].clone();
            learner
                .update_with_noise(&self.batches[i], e.clone(), e)
                .expect("finite");
        }
    }
}

fn main() {
    let (warmup, timed, rounds) = (
        env_usize("RAC_BENCH_WARMUP", 3),
        env_usize("RAC_BENCH_TIMED", 20),
        env_usize("RAC_BENCH_ROUNDS", 4),
    );
    let ks: Vec<usize> = std::env::var("RAC_BENCH_K")
        .unwrap_or_else(|_| "1,4,8".into())
        .split(',')
        .filter_map(|k| k.trim().parse().ok())
        .collect();
    let placement = match std::env::var("RAC_BENCH_OPTIMIZER").as_deref() {
        Err(_) | Ok("device") => Placement::Device,
        Ok("host") => Placement::Host,
        Ok(other) => {
            eprintln!("RAC_BENCH_OPTIMIZER={other}: use device or host");
            std::process::exit(2)
        }
    };
    let dev = bench_device().autodiff();
    let mut cases: Vec<Case> = ks.iter().map(|&k| Case::new(k, placement, &dev)).collect();
    for case in cases.iter_mut() {
        for _ in 0..warmup {
            case.stacked_update();
            case.separate_updates();
        }
    }
    dev.sync().expect("device sync");
    let per_round = timed.div_ceil(rounds);
    let mut times: Vec<(Vec<f64>, Vec<f64>)> = vec![(Vec::new(), Vec::new()); cases.len()];
    for _ in 0..rounds {
        for (i, case) in cases.iter_mut().enumerate() {
            for _ in 0..per_round {
                let t = Instant::now();
                case.stacked_update();
                dev.sync().expect("device sync");
                times[i].0.push(t.elapsed().as_secs_f64() * 1e3);
                let t = Instant::now();
                case.separate_updates();
                dev.sync().expect("device sync");
                times[i].1.push(t.elapsed().as_secs_f64() * 1e3);
            }
        }
    }
    println!("| K | stacked: ms per update of all K | separate: ms per update of all K | separate / stacked |");
    println!("|---|---|---|---|");
    for (case, (s, p)) in cases.iter().zip(times) {
        let (ms, mp) = (median(s), median(p));
        println!("| {} | {ms:.2} | {mp:.2} | {:.2} |", case.k, mp / ms);
    }
    println!("(optimizer {placement}, batch {BATCH}, {timed} timed updates per case)");
}
