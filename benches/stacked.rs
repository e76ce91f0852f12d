//! Wall-clock bench of the population building block: K critic-sized MLPs (input 14 = Hopper's
//! obs 11 + act 3, hidden 256-256, output 1, batch 256) stacked as one [`StackedMlp`], against
//! the same K networks as separate [`Mlp`]s run one after another, in the same process and the
//! same rounds. Each case is one training step: forward, a mean-squared loss, backward and a
//! fused Adam step (what dominates an update). The table gives the median time per step of all
//! K members and the ratio separate / stacked (above 1: the stack is faster).
//!
//! Method: a plain `main` printing one Markdown table; `WARMUP` untimed steps, then `TIMED` timed
//! steps per case, taken round-robin over the cases in `ROUNDS` rounds so that a slow period of
//! a shared machine hits all cases alike.
//!
//! Run: `cargo bench -p rac-agent --bench stacked --profile dev`
//! Overrides: `RAC_BENCH_WARMUP` (default 5), `RAC_BENCH_TIMED` (default 30),
//! `RAC_BENCH_ROUNDS` (default 5), `RAC_BENCH_K` (default `1,4,8,16`), `RAC_BENCH_PART`
//! (`step`, the default; `forward`: the forward pass alone; `backward`: forward and backward),
//! `RAC_BENCH_DEVICE` (`flex`, the default, or `cuda` with `--features cuda`: whether one
//! launch for K members pays on a GPU, `benches/gpu.sh`; the `step` part's fused Adam is a host
//! pass, so on a GPU `backward` is the part to read).

#[path = "support.rs"]
mod support;
use burn::module::Module;
use burn::optim::GradientsParams;
use burn::tensor::{Distribution, Tensor};
use rac_agent::nets::mlp::{Mlp, MlpConfig};
use rac_agent::nets::stacked::StackedMlp;
use rac_agent::optim::adam::{AdamConstants, FusedAdam};
use std::time::Instant;
use support::{bench_device, env_usize, median};

const INPUT: usize = 14;
const HIDDEN: [usize; 2] = [256, 256];
const BATCH: usize = 256;

/// K networks trained as a stack.
struct Stacked {
    net: StackedMlp,
    opt: FusedAdam,
    x: Tensor<3>,
    y: Tensor<3>,
}

/// The same K networks, one after another.
struct Separate {
    nets: Vec<(Mlp, FusedAdam)>,
    x: Vec<Tensor<2>>,
    y: Vec<Tensor<2>>,
}

/// What one timed step does: `step` (forward, loss, backward, Adam), `forward` (the forward
/// pass alone, on the plain device) or `backward` (forward, loss and backward, no Adam); read
/// once, outside the timed steps.
fn part() -> &'static str {
    static PART: std::sync::OnceLock<String> = std::sync::OnceLock::new();
    PART.get_or_init(|| std::env::var("RAC_BENCH_PART").unwrap_or_else(|_| "step".into()))
}

impl Stacked {
    fn step(&mut self) {
        match part() {
            "forward" => {
                let _ = self.net.valid().forward(self.x.clone().inner());
                return;
            }
            "backward" => {
                let out = self.net.forward(self.x.clone());
                let loss = (out - self.y.clone()).square().mean_dim(1).sum();
                let _ = loss.backward();
                return;
            }
            _ => {}
        }
        let out = self.net.forward(self.x.clone());
        // The sum over members of each member's mean squared error: no member's gradient
        // depends on another's.
        let loss = (out - self.y.clone()).square().mean_dim(1).sum();
        let grads = GradientsParams::from_grads(loss.backward(), &self.net);
        self.net = self.opt.step(3e-4, self.net.clone(), grads);
    }
}

impl Separate {
    fn step(&mut self) {
        let part = part();
        for ((net, opt), (x, y)) in self.nets.iter_mut().zip(self.x.iter().zip(&self.y)) {
            if part == "forward" {
                let _ = net.valid().forward(x.clone().inner());
                continue;
            }
            if part == "backward" {
                let _ = (net.forward(x.clone()) - y.clone())
                    .square()
                    .mean()
                    .backward();
                continue;
            }
            let loss = (net.forward(x.clone()) - y.clone()).square().mean();
            let grads = GradientsParams::from_grads(loss.backward(), &*net);
            *net = opt.step(3e-4, net.clone(), grads);
        }
    }
}

fn main() {
    let (warmup, timed, rounds) = (
        env_usize("RAC_BENCH_WARMUP", 5),
        env_usize("RAC_BENCH_TIMED", 30),
        env_usize("RAC_BENCH_ROUNDS", 5),
    );
    let ks: Vec<usize> = std::env::var("RAC_BENCH_K")
        .unwrap_or_else(|_| "1,4,8,16".into())
        .split(',')
        .filter_map(|k| k.trim().parse().ok())
        .collect();
    let dev = bench_device().autodiff();
    let adam = AdamConstants::new(1e-8);
    let mut cases: Vec<(usize, Stacked, Separate)> = ks
        .iter()
        .map(|&k| {
            let nets: Vec<Mlp> = (0..k)
                .map(|i| {
                    dev.seed(i as u64);
                    MlpConfig::new(INPUT, &HIDDEN, 1).init(&dev)
                })
                .collect();
            let x = Tensor::<3>::random([k, BATCH, INPUT], Distribution::Normal(0.0, 1.0), &dev);
            let y = Tensor::<3>::random([k, BATCH, 1], Distribution::Normal(0.0, 1.0), &dev);
            let net = StackedMlp::stack(&nets);
            let stacked = Stacked {
                opt: FusedAdam::new(&net, adam),
                net,
                x: x.clone(),
                y: y.clone(),
            };
            let slice = |t: &Tensor<3>, i: usize| t.clone().narrow(0, i, 1).squeeze_dim::<2>(0);
            let separate = Separate {
                x: (0..k).map(|i| slice(&x, i)).collect(),
                y: (0..k).map(|i| slice(&y, i)).collect(),
                nets: nets
                    .into_iter()
                    .map(|n| {
                        let opt = FusedAdam::new(&n, adam);
                        (n, opt)
                    })
                    .collect(),
            };
            (k, stacked, separate)
        })
        .collect();
    for (_, s, p) in cases.iter_mut() {
        for _ in 0..warmup {
            s.step();
            p.step();
        }
    }
    let per_round = timed.div_ceil(rounds);
    let mut times: Vec<(Vec<f64>, Vec<f64>)> = vec![(Vec::new(), Vec::new()); cases.len()];
    for _ in 0..rounds {
        for (i, (_, s, p)) in cases.iter_mut().enumerate() {
            for _ in 0..per_round {
                let t = Instant::now();
                s.step();
                dev.sync().expect("device sync");
                times[i].0.push(t.elapsed().as_secs_f64() * 1e3);
                let t = Instant::now();
                p.step();
                dev.sync().expect("device sync");
                times[i].1.push(t.elapsed().as_secs_f64() * 1e3);
            }
        }
    }
    println!(
        "| K | stacked: ms per step of all K | separate: ms per step of all K | separate / stacked |"
    );
    println!("|---|---|---|---|");
    for ((k, _, _), (s, p)) in cases.iter().zip(times) {
        let (ms, mp) = (median(s), median(p));
        println!("| {k} | {ms:.2} | {mp:.2} | {:.2} |", mp / ms);
    }
}
