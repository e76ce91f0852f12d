//! Where an update's time goes, for K learners at once (a population's members, each on its own
//! thread, as `rac-train --seeds 0..K` runs them): the full continuous update at Hopper sizes
//! (obs 11, act 3, batch 256, hidden 256-256, twin critics, shannon) beside its parts, each timed
//! alone on the same thread:
//!
//! - `critic: forward + backward`: the target (`a' ~ pi(.|s')`, the target critics), the twin
//!   critics on the batch, `L_Q` and its backward pass: the critic half's matmuls;
//! - `actor: forward + backward`: the reparameterized sample, `min Q` through constant critics,
//!   `J_pi` and its backward pass: the actor half's matmuls;
//! - `Adam, critics` and `Adam, actor`: one step of the fused host Adam on gradients computed
//!   outside the timer (its host copies of every weight and gradient included);
//! - `Polyak`: the target critics' average;
//! - `phi`: the regularizer on a batch of log-densities (`phi~(exp(log p))`, the continuous
//!   face), forward only;
//! - `host read`: reading one scalar back (the update reads its numbers once).
//!
//! The parts run inside a one-thread rayon pool, as the update's halves do
//! (`rac_agent::learner::threads`); the full update runs its two halves on two threads. Each of the K
//! threads times `TIMED` rounds of every case, round-robin, after `WARMUP` untimed ones; the
//! table gives the median over all threads' samples, in ms, and the members' throughput
//! `K / median(full update)`.
//!
//! Run: `cargo bench -p rac-agent --bench update_parts --profile dev`; `RAC_BENCH_KS` (default
//! `1,2,4,8`), `RAC_BENCH_WARMUP` (5), `RAC_BENCH_TIMED` (30).

#[path = "support.rs"]
mod support;
use burn::module::Module;
use burn::optim::GradientsParams;
use burn::tensor::{Device, Distribution, Tensor};
use rac_agent::continuous::losses::{actor_loss, critic_loss, critic_target, discount};
use rac_agent::continuous::{Batch, ContinuousRac, RacConfig};
use rac_agent::optim::adam::{AdamConstants, FusedAdam};
use rac_agent::optim::polyak::polyak_update;
use rac_core::{parse_spec, DensityPhi};
use std::time::Instant;
use support::{env_usize, hopper_batch, ACT, OBS};

const BATCH: usize = 256;
const LAMBDA: f64 = 0.2;
const PARTS: [&str; 8] = [
    "full update (two threads)",
    "critic: forward + backward",
    "actor: forward + backward",
    "Adam, critics",
    "Adam, actor",
    "Polyak",
    "phi",
    "host read",
];

fn batch(dev: &Device) -> Batch {
    hopper_batch(BATCH, dev)
}

/// One member's learner, batch and the parts' own optimizers.
struct Member {
    rac: ContinuousRac,
    data: Batch,
    phi: DensityPhi,
    critic_opt: FusedAdam,
    actor_opt: FusedAdam,
}

impl Member {
    fn new(dev: &Device) -> Self {
        let reg = parse_spec("shannon").expect("a preset");
        let rac = ContinuousRac::new(OBS, ACT, reg.clone(), LAMBDA, RacConfig::default(), dev);
        let adam = AdamConstants::new(1e-8);
        Member {
            critic_opt: FusedAdam::new(&rac.state.critic, adam),
            actor_opt: FusedAdam::new(&rac.state.actor, adam),
            data: batch(dev),
            phi: DensityPhi::from(reg),
            rac,
        }
    }

    fn critic_grads(&self) -> GradientsParams {
        let (rac, data) = (&self.rac, &self.data);
        let next_obs = data.next_obs.clone().inner();
        let next = rac.state.actor.valid().sample(next_obs.clone());
        let y = critic_target(
            data.reward.clone().inner(),
            discount(data.terminated.clone().inner(), rac.config.gamma),
            rac.state.critic_target.min_q(next_obs, next.action),
            next.log_prob,
            &self.phi,
            LAMBDA,
        );
        let (q1, q2) = rac
            .state
            .critic
            .forward(data.obs.clone(), data.action.clone());
        GradientsParams::from_grads(
            critic_loss(q1, q2, y.autodiff()).backward(),
            &rac.state.critic,
        )
    }

    fn actor_grads(&self) -> GradientsParams {
        let (rac, data) = (&self.rac, &self.data);
        let sample = rac.state.actor.sample(data.obs.clone());
        let q_min = rac
            .state
            .critic
            .valid()
            .min_q(data.obs.clone().inner(), sample.action.clone());
        let loss = actor_loss(sample.log_prob, q_min, &self.phi, LAMBDA);
        GradientsParams::from_grads(loss.backward(), &rac.state.actor)
    }

    /// Runs part `i` once and returns its time in ms (work outside the timer excluded).
    fn time(&mut self, i: usize, dev: &Device) -> f64 {
        let clock = |f: &mut dyn FnMut()| {
            let t = Instant::now();
            f();
            dev.sync().expect("device sync");
            t.elapsed().as_secs_f64() * 1e3
        };
        match i {
            0 => clock(&mut || {
                self.rac.update(&self.data).expect("finite losses");
            }),
            1 => clock(&mut || drop(self.critic_grads())),
            2 => clock(&mut || drop(self.actor_grads())),
            3 => {
                let grads = self.critic_grads();
                adam_step(
                    &mut self.critic_opt,
                    &mut self.rac.state.critic,
                    grads,
                    &clock,
                )
            }
            4 => {
                let grads = self.actor_grads();
                adam_step(
                    &mut self.actor_opt,
                    &mut self.rac.state.actor,
                    grads,
                    &clock,
                )
            }
            5 => {
                let rac = &mut self.rac;
                clock(&mut || {
                    rac.state.critic_target =
                        polyak_update(rac.state.critic_target.clone(), &rac.state.critic, 0.005);
                })
            }
            6 => {
                let log_p = Tensor::<1>::random(
                    [BATCH],
                    Distribution::Normal(0.0, 3.0),
                    &dev.clone().inner(),
                );
                let phi = &self.phi;
                clock(&mut || drop(phi.phi_from_log_prob_t(log_p.clone()).mean()))
            }
            _ => {
                let x = Tensor::<1>::ones([1], &dev.clone().inner());
                clock(&mut || {
                    let v = x.clone().mul_scalar(2.0).into_data();
                    assert_eq!(v.try_to_vec::<f32>().ok(), Some(vec![2.0]));
                })
            }
        }
    }
}

/// One timed step of `opt` on `module` along `grads` (computed before the clock starts).
fn adam_step<M: Module>(
    opt: &mut FusedAdam,
    module: &mut M,
    grads: GradientsParams,
    clock: &dyn Fn(&mut dyn FnMut()) -> f64,
) -> f64 {
    let mut grads = Some(grads);
    clock(&mut || {
        let g = grads.take().expect("one step");
        *module = opt.step(3e-4, module.clone(), g);
    })
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

/// The samples (ms) of every part, over `k` members on `k` threads.
fn measure(k: usize, warmup: usize, timed: usize) -> Vec<Vec<f64>> {
    let handles: Vec<_> = (0..k)
        .map(|seed| {
            std::thread::spawn(move || {
                let dev = Device::flex().autodiff();
                let pool = rayon::ThreadPoolBuilder::new()
                    .num_threads(1)
                    .build()
                    .expect("a one-thread pool");
                let mut member = {
                    dev.seed(seed as u64);
                    Member::new(&dev)
                };
                let mut samples = vec![Vec::new(); PARTS.len()];
                for round in 0..warmup + timed {
                    for (i, s) in samples.iter_mut().enumerate() {
                        // The full update makes its own two threads; the parts run on one.
                        let ms = if i == 0 {
                            member.time(0, &dev)
                        } else {
                            pool.install(|| member.time(i, &dev))
                        };
                        if round >= warmup {
                            s.push(ms);
                        }
                    }
                }
                samples
            })
        })
        .collect();
    let mut all = vec![Vec::new(); PARTS.len()];
    for h in handles {
        for (a, s) in all.iter_mut().zip(h.join().expect("a member thread")) {
            a.extend(s);
        }
    }
    all
}

fn main() {
    let ks: Vec<usize> = std::env::var("RAC_BENCH_KS")
        .unwrap_or_else(|_| "1,2,4,8".into())
        .split(',')
        .filter_map(|s| s.trim().parse().ok())
        .collect();
    let (warmup, timed) = (
        env_usize("RAC_BENCH_WARMUP", 5),
        env_usize("RAC_BENCH_TIMED", 30),
    );
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    eprintln!(
        "update parts: Hopper sizes, shannon, batch {BATCH}, flex, {cores} cores; K = {ks:?}, \
         {warmup} warm-up + {timed} timed rounds per member"
    );
    let results: Vec<Vec<f64>> = ks
        .iter()
        .map(|&k| {
            let r: Vec<f64> = measure(k, warmup, timed).into_iter().map(median).collect();
            eprintln!("K = {k}: {r:.2?}");
            r
        })
        .collect();
    let header: Vec<String> = ks.iter().map(|k| format!("K = {k}")).collect();
    println!("\n| ms per call (median) | {} |", header.join(" | "));
    println!("|---|{}|", vec!["---:"; ks.len()].join("|"));
    for (i, part) in PARTS.iter().enumerate() {
        let cells: Vec<String> = results.iter().map(|r| format!("{:.3}", r[i])).collect();
        println!("| {part} | {} |", cells.join(" | "));
    }
    let sum: Vec<String> = results
        .iter()
        .map(|r| format!("{:.2}", r[1..].iter().sum::<f64>()))
        .collect();
    println!("| sum of the parts (one thread) | {} |", sum.join(" | "));
    let rate: Vec<String> = ks
        .iter()
        .zip(&results)
        .map(|(&k, r)| format!("{:.0}", k as f64 * 1e3 / r[0]))
        .collect();
    println!(
        "| member-updates/s (K / full update) | {} |",
        rate.join(" | ")
    );
}
