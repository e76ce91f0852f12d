//! Wall-clock bench of ONE continuous RAC update (`ContinuousRac::update`: critic step, actor
//! step, Polyak) at Hopper sizes (obs 11, act 3, batch 256, hidden 256-256, twin critics, Adam),
//! for each regularizer preset, on the flex CPU backend (`Device::flex().autodiff()`).
//!
//! Reference rows, built from the public API on the same sizes with the shannon regularizer
//! (shannon RAC = SAC with `alpha = lambda`): the critic step alone (target from the target
//! critics and a fresh `a' ~ pi`, twin-critic loss, backward, Adam), the actor step alone
//! (reparameterized sample, min-Q through constant critics, backward, Adam), and the Polyak
//! update alone. They mirror the three parts of `update` (including its read-backs of the loss
//! values), so they should add up to roughly the shannon row. One more row runs the shannon
//! update with the optimizer on the device (`--optimizer device`: Adam as tensor ops, nothing
//! read back), the placement meant for GPUs, against the host Adam on this backend. The last
//! rows run tsallis, cos and exp on their raw face (no density extension), to set against their
//! rows with it: the extension's cost, measured in one binary.
//!
//! Method: a plain `main` (no criterion), so that it prints one Markdown table. Each case gets
//! `WARMUP` untimed updates, then `TIMED` timed updates, one `Instant` per update (with a device
//! sync before the clock stops), taken round-robin over the cases in `ROUNDS` rounds so that a
//! slow period of a shared machine hits all cases alike. The table reports the median; a second
//! table gives the spread (min, p10, p90) to judge the noise.
//!
//! Run (the optimized dev profile, so burn is not rebuilt for the release profile):
//! `cargo bench -p rac-agent --bench update --profile dev`
//! Overrides: `RAC_BENCH_WARMUP` (default 10), `RAC_BENCH_TIMED` (default 50), `RAC_BENCH_ROUNDS`
//! (default 5; `TIMED` is rounded up to a multiple of it).

#[path = "support.rs"]
mod support;
use std::time::Instant;
use support::{env_usize, hopper_batch, ACT, OBS};

use burn::module::Module;
use burn::optim::{AdamConfig, GradientsParams, ModuleOptimizer};
use burn::tensor::{Device, Tensor};
use rac_agent::continuous::losses::{actor_loss, critic_loss, critic_target, discount};
use rac_agent::continuous::{Batch, ContinuousRac, RacConfig};
use rac_agent::learner::config::Placement;
use rac_agent::optim::polyak::polyak_update;
use rac_core::{parse_spec, DensityExtension, DensityPhi, SharedRegularizer};

const BATCH: usize = 256;
/// `lambda` (SAC's usual `alpha = 0.2`); the cost of an update does not depend on it.
const LAMBDA: f64 = 0.2;
const SPECS: [&str; 6] = ["shannon", "tsallis", "cos", "exp", "min", "mix"];
/// The presets whose density phi the extension changes (shannon's `-ln x` it leaves as it is).
const RAW_SPECS: [&str; 3] = ["tsallis", "cos", "exp"];

fn first(t: Tensor<1>) -> f64 {
    t.into_data().convert::<f64>().try_to_vec::<f64>().unwrap()[0]
}

fn batch(dev: &Device) -> Batch {
    hopper_batch(BATCH, dev)
}

fn learner(spec: &str, dev: &Device) -> ContinuousRac {
    learner_with(spec, dev, RacConfig::default())
}

fn learner_with(spec: &str, dev: &Device, config: RacConfig) -> ContinuousRac {
    let reg: SharedRegularizer = parse_spec(spec).unwrap_or_else(|e| panic!("{e}"));
    ContinuousRac::new(OBS, ACT, reg, LAMBDA, config, dev)
}

type Step<'a> = Box<dyn FnMut() + 'a>;

/// The full update for one regularizer.
fn full_update<'a>(spec: &str, dev: &Device, data: &'a Batch) -> Step<'a> {
    let mut rac = learner(spec, dev);
    Box::new(move || {
        rac.update(data).expect("finite losses");
    })
}

/// The full update for one regularizer on its raw face (`DensityExtension::Raw`: the paper's
/// phi without the tangent continuation beyond density 1).
fn raw_update<'a>(spec: &str, dev: &Device, data: &'a Batch) -> Step<'a> {
    let config = RacConfig {
        density_extension: DensityExtension::Raw,
        ..RacConfig::default()
    };
    let mut rac = learner_with(spec, dev, config);
    Box::new(move || {
        rac.update(data).expect("finite losses");
    })
}

/// The full shannon update with the optimizer on the device (`Placement::Device`: Adam as
/// tensor ops, nothing read back), to set against the host Adam's shannon row on this backend.
fn device_update<'a>(dev: &Device, data: &'a Batch) -> Step<'a> {
    let config = RacConfig {
        optimizer: Placement::Device,
        ..RacConfig::default()
    };
    let mut rac = learner_with("shannon", dev, config);
    Box::new(move || {
        rac.update(data).expect("finite losses");
    })
}

/// The critic part of `update`, alone (shannon target), with its own Adam.
fn critic_step<'a>(dev: &Device, data: &'a Batch) -> Step<'a> {
    let mut rac = learner("shannon", dev);
    let mut opt: ModuleOptimizer = AdamConfig::new().init();
    Box::new(move || {
        let (gamma, lr) = (rac.config.gamma, rac.config.lr);
        let next_obs = data.next_obs.clone().inner();
        let next = rac.state.actor.valid().sample(next_obs.clone());
        let next_q_min = rac.state.critic_target.min_q(next_obs, next.action);
        let y = critic_target(
            data.reward.clone().inner(),
            discount(data.terminated.clone().inner(), gamma),
            next_q_min,
            next.log_prob,
            &DensityPhi::from(rac.reg.clone()),
            LAMBDA,
        );
        let (q1, q2) = rac
            .state
            .critic
            .forward(data.obs.clone(), data.action.clone());
        let q_mean = first((q1.clone() + q2.clone()).mean().mul_scalar(0.5).inner());
        let loss = critic_loss(q1, q2, y.autodiff());
        let value = first(loss.clone().inner());
        assert!(value.is_finite() && q_mean.is_finite());
        let grads = GradientsParams::from_grads(loss.backward(), &rac.state.critic);
        rac.state.critic = opt.step(lr, rac.state.critic.clone(), grads);
    })
}

/// The actor part of `update`, alone (shannon), with its own Adam.
fn actor_step<'a>(dev: &Device, data: &'a Batch) -> Step<'a> {
    let mut rac = learner("shannon", dev);
    let mut opt: ModuleOptimizer = AdamConfig::new().init();
    Box::new(move || {
        let sample = rac.state.actor.sample(data.obs.clone());
        let q_min = rac
            .state
            .critic
            .valid()
            .min_q(data.obs.clone().inner(), sample.action.clone());
        let loss = actor_loss(
            sample.log_prob,
            q_min,
            &DensityPhi::from(rac.reg.clone()),
            LAMBDA,
        );
        assert!(first(loss.clone().inner()).is_finite());
        let grads = GradientsParams::from_grads(loss.backward(), &rac.state.actor);
        rac.state.actor = opt.step(rac.config.lr, rac.state.actor.clone(), grads);
    })
}

/// The Polyak update of the target critics, alone.
fn polyak_step<'a>(dev: &Device) -> Step<'a> {
    let mut rac = learner("shannon", dev);
    Box::new(move || {
        rac.state.critic_target = polyak_update(
            rac.state.critic_target.clone(),
            &rac.state.critic,
            rac.config.tau,
        );
    })
}

fn quantile(sorted: &[f64], q: f64) -> f64 {
    // Linear interpolation between the closest ranks.
    let pos = q * (sorted.len() - 1) as f64;
    let (lo, hi) = (pos.floor() as usize, pos.ceil() as usize);
    sorted[lo] + (sorted[hi] - sorted[lo]) * (pos - lo as f64)
}

fn main() {
    let warmup = env_usize("RAC_BENCH_WARMUP", 10);
    let rounds = env_usize("RAC_BENCH_ROUNDS", 5);
    let per_round = env_usize("RAC_BENCH_TIMED", 50).div_ceil(rounds);

    let dev = Device::flex().autodiff();
    dev.seed(0);
    let data = batch(&dev);

    let mut cases: Vec<(String, Step)> = SPECS
        .iter()
        .map(|s| (s.to_string(), full_update(s, &dev, &data)))
        .collect();
    let n_full = cases.len();
    // The regularizers whose phi the density extension changes, on their raw face: the
    // extension's cost is the difference to their rows above, in one binary.
    let mut raw: Vec<(String, Step)> = RAW_SPECS
        .iter()
        .map(|s| (format!("{s}, raw face"), raw_update(s, &dev, &data)))
        .collect();
    cases.push((
        "shannon, optimizer device".into(),
        device_update(&dev, &data),
    ));
    cases.push((
        "ref: critic step only (shannon)".into(),
        critic_step(&dev, &data),
    ));
    cases.push((
        "ref: actor step only (shannon)".into(),
        actor_step(&dev, &data),
    ));
    cases.push(("ref: Polyak update only".into(), polyak_step(&dev)));
    cases.append(&mut raw);
    let n_refs = 3;

    let threads = std::thread::available_parallelism()
        .map(|n| n.get())
        .unwrap_or(1);
    eprintln!(
        "RAC update bench: obs {OBS}, act {ACT}, batch {BATCH}, hidden 256-256, twin critics, Adam, flex CPU \
         ({threads} threads available); {warmup} warm-up + {} timed updates per case, round-robin in {rounds} rounds",
        per_round * rounds
    );

    for (name, step) in cases.iter_mut() {
        let t = Instant::now();
        for _ in 0..warmup {
            step();
        }
        dev.sync().expect("device sync");
        eprintln!(
            "warm-up {name}: {:.1} ms/update",
            t.elapsed().as_secs_f64() * 1e3 / warmup as f64
        );
    }

    let mut samples: Vec<Vec<f64>> = vec![Vec::new(); cases.len()];
    for _ in 0..rounds {
        for ((_, step), times) in cases.iter_mut().zip(samples.iter_mut()) {
            for _ in 0..per_round {
                let t = Instant::now();
                step();
                dev.sync().expect("device sync");
                times.push(t.elapsed().as_secs_f64() * 1e3);
            }
        }
    }

    let stats: Vec<(&str, Vec<f64>)> = cases
        .iter()
        .zip(samples)
        .map(|((name, _), mut t)| {
            t.sort_by(f64::total_cmp);
            (name.as_str(), t)
        })
        .collect();

    println!();
    println!("| regularizer | ms per update (median) | updates/s |");
    println!("|---|---:|---:|");
    for (name, t) in &stats {
        let median = quantile(t, 0.5);
        println!("| {name} | {median:.2} | {:.0} |", 1e3 / median);
    }
    let base = quantile(&stats[0].1, 0.5);
    let parts: f64 = stats[n_full + 1..n_full + 1 + n_refs]
        .iter()
        .map(|(_, t)| quantile(t, 0.5))
        .sum();
    println!();
    println!(
        "Sum of the three reference parts: {parts:.2} ms (shannon full update: {base:.2} ms)."
    );
    println!();
    println!("Spread (ms per update):");
    println!();
    println!("| case | min | p10 | median | p90 | vs shannon (median) |");
    println!("|---|---:|---:|---:|---:|---:|");
    for (name, t) in &stats {
        let median = quantile(t, 0.5);
        println!(
            "| {name} | {:.2} | {:.2} | {median:.2} | {:.2} | {:+.1}% |",
            t[0],
            quantile(t, 0.1),
            quantile(t, 0.9),
            100.0 * (median / base - 1.0)
        );
    }
}
