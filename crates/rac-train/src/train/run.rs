//! The training loop (see the module doc of `train`).

use super::buffer::{ReplayBuffer, Transition};
use crate::tabular::{check_lambda, parse_regularizer};
use anyhow::{bail, Context, Result};
use burn::tensor::{Device, Tensor};
use rac_agent::continuous::{Batch, ContinuousRac, RacConfig};
use rac_envs::wrappers::{RecordEpisodeStatistics, RescaleAction};
use rac_envs::{make, Action, Env, Space};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::Serialize;
use std::io::Write;
use std::path::PathBuf;
use std::time::Instant;

/// Everything a run needs; saved as `config.json` in the run directory.
#[derive(Debug, Clone, Serialize)]
pub struct TrainOptions {
    pub env: String,
    pub reg: String,
    pub lambda: f64,
    pub total_steps: usize,
    pub seed: u64,
    pub run_dir: PathBuf,
    pub eval_every: usize,
    pub eval_episodes: usize,
    /// Uniform-random steps before learning starts.
    pub learning_starts: usize,
    pub batch_size: usize,
    pub buffer_size: usize,
    pub agent: RacConfig,
}

fn to_batch(s: super::buffer::Sample, obs_dim: usize, act_dim: usize, dev: &Device) -> Batch {
    let b = s.reward.len() as i32;
    let m = |v: Vec<f32>, d: usize| Tensor::<1>::from_floats(v.as_slice(), dev).reshape([b, d as i32]);
    Batch {
        obs: m(s.obs, obs_dim),
        action: m(s.action, act_dim),
        reward: Tensor::from_floats(s.reward.as_slice(), dev),
        next_obs: m(s.next_obs, obs_dim),
        terminated: Tensor::from_floats(s.terminated.as_slice(), dev),
    }
}

fn obs_tensor(obs: &[f64], dev: &Device) -> Tensor<2> {
    let v: Vec<f32> = obs.iter().map(|&x| x as f32).collect();
    Tensor::<1>::from_floats(v.as_slice(), dev).reshape([1, obs.len() as i32])
}

fn values(t: Tensor<2>) -> Vec<f64> {
    t.into_data().convert::<f64>().try_to_vec::<f64>().unwrap_or_default()
}

/// Mean and population standard deviation.
fn mean_std(xs: &[f64]) -> (f64, f64) {
    let n = xs.len().max(1) as f64;
    let mean = xs.iter().sum::<f64>() / n;
    (mean, (xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n).sqrt())
}

/// Appends lines to a CSV file of the run directory.
struct Csv(std::io::BufWriter<std::fs::File>);

impl Csv {
    fn create(path: PathBuf, header: &str) -> Result<Self> {
        let file = std::fs::File::create(&path).with_context(|| format!("cannot create {}", path.display()))?;
        let mut w = std::io::BufWriter::new(file);
        writeln!(w, "{header}")?;
        Ok(Csv(w))
    }
    fn row(&mut self, line: std::fmt::Arguments) -> Result<()> {
        writeln!(self.0, "{line}")?;
        Ok(())
    }
}

/// Runs `episodes` episodes with the deterministic policy; episode k resets with `seed + k`.
fn evaluate(rac: &ContinuousRac, env: &mut dyn Env, episodes: usize, seed: u64, dev: &Device) -> Result<Vec<f64>> {
    let actor = rac.actor.valid_deterministic_module();
    let mut returns = Vec::with_capacity(episodes);
    for k in 0..episodes {
        let (mut obs, _) = env.reset(Some(seed + k as u64));
        let mut ret = 0.0;
        loop {
            let action = values(actor.deterministic(obs_tensor(&obs, dev)));
            let step = env.step(&Action::Continuous(action))?;
            ret += step.reward;
            if step.done() {
                break;
            }
            obs = step.obs;
        }
        returns.push(ret);
    }
    Ok(returns)
}

pub fn train(opts: &TrainOptions) -> Result<()> {
    check_lambda(opts.lambda)?;
    let reg = parse_regularizer(&opts.reg)?;
    if opts.total_steps == 0 || opts.eval_every == 0 || opts.eval_episodes == 0 || opts.batch_size == 0 {
        bail!("--total-steps, --eval-every, --eval-episodes and the batch size must be at least 1");
    }
    let raw = make(&opts.env)?;
    if matches!(raw.action_space(), Space::Discrete { .. }) {
        bail!("{} has discrete actions; the discrete RAC agent is not implemented yet (issue 4 in progress): use a continuous env (Pendulum, MountainCarContinuous, Hopper, ...)", raw.id());
    }
    let mut env = RecordEpisodeStatistics::new(RescaleAction::new(raw, -1.0, 1.0)?);
    let mut eval_env = RescaleAction::new(make(&opts.env)?, -1.0, 1.0)?;
    let obs_dim = env.observation_space().flat_dim();
    let act_dim = env.action_space().flat_dim();

    std::fs::create_dir_all(&opts.run_dir).with_context(|| format!("cannot create the run directory {}", opts.run_dir.display()))?;
    std::fs::write(opts.run_dir.join("config.json"), serde_json::to_string_pretty(opts)?)?;
    let mut eval_csv = Csv::create(opts.run_dir.join("eval.csv"), "step,mean_return,std_return")?;
    let mut metrics = Csv::create(opts.run_dir.join("metrics.csv"), "step,tag,value")?;

    let base = Device::flex();
    base.seed(opts.seed);
    let learner_dev = base.clone().autodiff();
    let mut rac = ContinuousRac::new(obs_dim, act_dim, reg, opts.lambda, opts.agent.clone(), &learner_dev);
    let mut buffer = ReplayBuffer::new(opts.buffer_size.min(opts.total_steps).max(1), obs_dim, act_dim);
    let mut rng = ChaCha8Rng::seed_from_u64(opts.seed);

    let (mut obs, _) = env.reset(Some(opts.seed));
    let start = Instant::now();
    eprintln!(
        "training {} with {} (lambda {}) for {} steps -> {} (replay buffer {:.1} MB)",
        env.id(), opts.reg, opts.lambda, opts.total_steps, opts.run_dir.display(), buffer.bytes() as f64 / 1e6
    );
    for t in 1..=opts.total_steps {
        let action: Vec<f64> = if t <= opts.learning_starts {
            (0..act_dim).map(|_| rng.random_range(-1.0..1.0)).collect()
        } else {
            values(rac.actor.valid_sample(obs_tensor(&obs, &base)))
        };
        let step = env.step(&Action::Continuous(action.clone()))?;
        buffer.push(&Transition { obs: &obs, action: &action, reward: step.reward, next_obs: &step.obs, terminated: step.terminated });
        if let Some(ep) = step.info.episode {
            metrics.row(format_args!("{t},rollout/ep_return,{}", ep.ret))?;
            metrics.row(format_args!("{t},rollout/ep_length,{}", ep.length))?;
        }
        obs = if step.done() { env.reset(None).0 } else { step.obs };

        if t > opts.learning_starts && !buffer.is_empty() {
            let batch = to_batch(buffer.sample(opts.batch_size, &mut rng), obs_dim, act_dim, &learner_dev);
            let m = rac.update(&batch).map_err(|e| anyhow::anyhow!("step {t}: {e}. The run stops; see {}", opts.run_dir.display()))?;
            if t % 1000 == 0 {
                metrics.row(format_args!("{t},train/critic_loss,{}", m.critic_loss))?;
                metrics.row(format_args!("{t},train/actor_loss,{}", m.actor_loss))?;
                metrics.row(format_args!("{t},train/q_mean,{}", m.q_mean))?;
                metrics.row(format_args!("{t},train/lambda,{}", m.lambda))?;
            }
        }
        if t % 1000 == 0 {
            metrics.row(format_args!("{t},perf/sps,{}", t as f64 / start.elapsed().as_secs_f64()))?;
        }
        if t % opts.eval_every == 0 || t == opts.total_steps {
            let returns = evaluate(&rac, &mut eval_env, opts.eval_episodes, opts.seed + 1_000_000, &base)?;
            let (mean, std) = mean_std(&returns);
            eval_csv.row(format_args!("{t},{mean},{std}"))?;
            metrics.row(format_args!("{t},eval/return,{mean}"))?;
            eval_csv.0.flush()?;
            metrics.0.flush()?;
            let sps = t as f64 / start.elapsed().as_secs_f64();
            eprintln!("step {t:>8}: eval return {mean:10.2} +- {std:8.2}  ({sps:.0} steps/s, {} transitions stored)", buffer.len());
        }
    }
    Ok(())
}
