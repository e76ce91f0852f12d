//! The training loop (see the module doc of `train`).

use super::buffer::{ReplayBuffer, Transition};
use super::checkpoint::{self, LoopState};
use super::config::RunConfig;
use super::learner::{Learner, Mode};
use super::Logger;
use crate::stats::mean_std;
use crate::tabular::{check_lambda, parse_regularizer};
use anyhow::{bail, Context, Result};
use burn::tensor::Device;
use rac_agent::continuous::RacConfig;
use rac_agent::temperature::{continuous_target, discrete_target, LambdaSetting};
use rac_envs::wrappers::{RecordEpisodeStatistics, RescaleAction};
use rac_envs::{make, Action, Env, Space};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use std::io::Write;
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

/// `make(name)`, with the agent's [-1, 1] actions rescaled to the env's bounds for a `Box`.
fn make_env(name: &str) -> Result<Box<dyn Env>> {
    let env = make(name)?;
    Ok(match env.action_space() {
        Space::Box(_) => Box::new(RescaleAction::new(env, -1.0, 1.0)?),
        Space::Discrete { .. } => env,
    })
}

/// Appends lines to a CSV file of the run directory.
struct Csv(std::io::BufWriter<std::fs::File>);

impl Csv {
    /// Opens `path` for appending (a resumed run), or creates it with `header`.
    fn open(path: PathBuf, header: &str, append: bool) -> Result<Self> {
        if !(append && path.exists()) {
            return Self::create(path, header);
        }
        let file = std::fs::OpenOptions::new()
            .append(true)
            .open(&path)
            .with_context(|| format!("cannot open {}", path.display()))?;
        Ok(Csv(std::io::BufWriter::new(file)))
    }

    fn create(path: PathBuf, header: &str) -> Result<Self> {
        let file = std::fs::File::create(&path)
            .with_context(|| format!("cannot create {}", path.display()))?;
        let mut w = std::io::BufWriter::new(file);
        writeln!(w, "{header}")?;
        Ok(Csv(w))
    }
    fn row(&mut self, line: std::fmt::Arguments) -> Result<()> {
        writeln!(self.0, "{line}")?;
        Ok(())
    }
}

/// Runs `episodes` episodes with the greedy policy (`tanh(mean)` or the argmax); episode k
/// resets with `seed + k`.
fn evaluate(
    learner: &Learner,
    env: &mut dyn Env,
    episodes: usize,
    seed: u64,
    dev: &Device,
    rng: &mut ChaCha8Rng,
) -> Result<Vec<f64>> {
    let mut returns = Vec::with_capacity(episodes);
    for k in 0..episodes {
        let (mut obs, _) = env.reset(Some(seed + k as u64));
        let mut ret = 0.0;
        loop {
            let step = env.step(&learner.act(&obs, Mode::Greedy, dev, rng))?;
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

/// Set by Ctrl-C: the loop saves a checkpoint and stops.
static STOP: AtomicBool = AtomicBool::new(false);

fn install_ctrl_c() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        if let Err(e) = ctrlc::set_handler(|| STOP.store(true, Ordering::SeqCst)) {
            eprintln!("warning: Ctrl-C will not save a checkpoint ({e})");
        }
    });
}

/// Runs one training job as `opts` says (see the module doc of `train`); with `resume`, continues
/// from `RUN_DIR/checkpoint/`.
pub fn train(opts: &RunConfig, resume: bool) -> Result<()> {
    let run_dir = opts.resolved_run_dir();
    let fixed_lambda = opts.lambda.fixed()?;
    if let Some(lambda) = fixed_lambda {
        check_lambda(lambda)?;
    }
    if fixed_lambda.is_none() && !(opts.lambda_init > 0.0 && opts.lambda_init.is_finite()) {
        bail!("lambda_init must be > 0 (got {})", opts.lambda_init);
    }
    let reg = parse_regularizer(&opts.reg)?;
    if opts.total_steps == 0
        || opts.eval_every == 0
        || opts.eval_episodes == 0
        || opts.batch_size == 0
        || opts.checkpoint_every == 0
    {
        bail!("--total-steps, --eval-every, --eval-episodes, --checkpoint-every and the batch size must be at least 1");
    }
    let mut env = RecordEpisodeStatistics::new(make_env(&opts.env)?);
    let mut eval_env = make_env(&opts.env)?;
    let obs_dim = env.observation_space().flat_dim();
    let action_space = env.action_space().clone();
    let act_dim = Learner::stored_action_dim(&action_space);

    std::fs::create_dir_all(&run_dir)
        .with_context(|| format!("cannot create the run directory {}", run_dir.display()))?;
    let resolved = RunConfig {
        run_dir: Some(run_dir.clone()),
        ..opts.clone()
    };
    std::fs::write(
        run_dir.join("config.json"),
        serde_json::to_string_pretty(&resolved)?,
    )?;
    let mut eval_csv = Csv::open(
        run_dir.join("eval.csv"),
        "step,mean_return,std_return",
        resume,
    )?;
    let mut log = if resume {
        Logger::resume(&run_dir)?
    } else {
        Logger::new(&run_dir)?
    };

    let base = Device::flex();
    base.seed(opts.seed);
    let learner_dev = base.clone().autodiff();
    let lambda = match fixed_lambda {
        Some(value) => LambdaSetting::Fixed(value),
        None => {
            let target = opts.lambda_target.unwrap_or_else(|| match &action_space {
                Space::Discrete { n } => discrete_target(reg.as_ref(), *n, opts.target_kappa),
                Space::Box(b) => continuous_target(reg.as_ref(), b.flat_dim()),
            });
            LambdaSetting::Auto {
                init: opts.lambda_init,
                target,
            }
        }
    };
    let mut learner = Learner::new(
        obs_dim,
        &action_space,
        reg,
        lambda,
        RacConfig {
            gamma: opts.gamma,
            tau: opts.tau,
            lr: opts.lr,
            hidden: opts.hidden.clone(),
        },
        &learner_dev,
    );
    let mut buffer = ReplayBuffer::new(
        opts.buffer_size.min(opts.total_steps).max(1),
        obs_dim,
        act_dim,
    );
    let mut rng = ChaCha8Rng::seed_from_u64(opts.seed);
    let mut first_step = 1;
    if resume {
        let (loaded, state) = checkpoint::load(&run_dir, learner)?;
        learner = loaded;
        rng = state.rng()?;
        first_step = state.step + 1;
        // A new episode and new network noise: the env and device states are not saved.
        base.seed(opts.seed.wrapping_add(state.step as u64));
        eprintln!(
            "resuming {} at step {first_step} (the replay buffer refills first)",
            run_dir.display()
        );
    }
    if first_step > opts.total_steps {
        bail!("the checkpoint is at step {} and total_steps is {}: pass a larger --total-steps to continue", first_step - 1, opts.total_steps);
    }
    install_ctrl_c();
    let min_fill = opts.batch_size.min(opts.learning_starts).max(1);

    let (mut obs, _) = env.reset(Some(opts.seed.wrapping_add(first_step as u64 - 1)));
    let start = Instant::now();
    eprintln!(
        "training {} with {} (lambda {:?}) for {} steps -> {} (replay buffer {:.1} MB)",
        env.id(),
        opts.reg,
        lambda,
        opts.total_steps,
        run_dir.display(),
        buffer.bytes() as f64 / 1e6
    );
    for t in first_step..=opts.total_steps {
        let action = if t <= opts.learning_starts {
            Learner::random_action(&action_space, &mut rng)
        } else {
            learner.act(&obs, Mode::Explore, &base, &mut rng)
        };
        let step = env.step(&action)?;
        let stored = match &action {
            Action::Continuous(a) => a.clone(),
            Action::Discrete(i) => vec![*i as f64],
        };
        buffer.push(&Transition {
            obs: &obs,
            action: &stored,
            reward: step.reward,
            next_obs: &step.obs,
            terminated: step.terminated,
        });
        if let Some(ep) = step.info.episode {
            log.scalar("rollout/ep_return", t, ep.ret)?;
            log.scalar("rollout/ep_length", t, ep.length as f64)?;
        }
        obs = if step.done() {
            env.reset(None).0
        } else {
            step.obs
        };

        if t > opts.learning_starts && buffer.len() >= min_fill {
            let sample = buffer.sample(opts.batch_size, &mut rng);
            let (m, sparsity) = match learner.update(sample, obs_dim, &learner_dev) {
                Ok(result) => result,
                Err(e) => {
                    // The failed update changed nothing: the learner is the last good state.
                    checkpoint::save(&run_dir, &learner, &LoopState::capture(t - 1, &rng))?;
                    log.flush()?;
                    return Err(e.context(format!(
                        "step {t}: training stopped; the last good state is saved in {} (resume with --resume {})",
                        checkpoint::checkpoint_dir(&run_dir).display(), run_dir.display()
                    )));
                }
            };
            if t % 1000 == 0 {
                if let Some(sparsity) = sparsity {
                    log.scalar("train/policy_sparsity", t, sparsity)?;
                }
                log.scalar("train/critic_loss", t, m.critic_loss)?;
                log.scalar("train/actor_loss", t, m.actor_loss)?;
                log.scalar("train/q_mean", t, m.q_mean)?;
                log.scalar("train/lambda", t, m.lambda)?;
            }
        }
        if t % 1000 == 0 {
            log.scalar("perf/sps", t, t as f64 / start.elapsed().as_secs_f64())?;
        }
        if t % opts.eval_every == 0 || t == opts.total_steps {
            let returns = evaluate(
                &learner,
                eval_env.as_mut(),
                opts.eval_episodes,
                opts.seed + 1_000_000,
                &base,
                &mut rng,
            )?;
            let (mean, std) = mean_std(&returns);
            eval_csv.row(format_args!("{t},{mean},{std}"))?;
            log.scalar("eval/return", t, mean)?;
            eval_csv.0.flush()?;
            log.flush()?;
            let sps = t as f64 / start.elapsed().as_secs_f64();
            eprintln!("step {t:>8}: eval return {mean:10.2} +- {std:8.2}  ({sps:.0} steps/s, {} transitions stored)", buffer.len());
        }
        if t % opts.checkpoint_every == 0 || t == opts.total_steps {
            checkpoint::save(&run_dir, &learner, &LoopState::capture(t, &rng))?;
        }
        if STOP.load(Ordering::SeqCst) {
            checkpoint::save(&run_dir, &learner, &LoopState::capture(t, &rng))?;
            log.flush()?;
            eprintln!(
                "interrupted at step {t}: checkpoint saved; continue with `rac-train --resume {}`",
                run_dir.display()
            );
            return Ok(());
        }
    }
    log.flush()?;
    Ok(())
}

/// `rac-train eval --checkpoint DIR`: the saved policy's greedy returns.
pub fn eval_checkpoint(dir: &std::path::Path, episodes: usize, seed: u64) -> Result<()> {
    if episodes == 0 {
        bail!("--episodes must be at least 1");
    }
    let run_dir = if dir.ends_with("checkpoint") {
        dir.parent().unwrap_or(dir).to_path_buf()
    } else {
        dir.to_path_buf()
    };
    let opts = RunConfig::from_run_dir(&run_dir)?;
    let reg = parse_regularizer(&opts.reg)?;
    let mut env = make_env(&opts.env)?;
    let obs_dim = env.observation_space().flat_dim();
    let action_space = env.action_space().clone();
    let base = Device::flex();
    base.seed(seed);
    let config = RacConfig {
        gamma: opts.gamma,
        tau: opts.tau,
        lr: opts.lr,
        hidden: opts.hidden.clone(),
    };
    let fresh = Learner::new(
        obs_dim,
        &action_space,
        reg,
        LambdaSetting::Fixed(1.0),
        config,
        &base.clone().autodiff(),
    );
    // A fixed-lambda learner ignores the temperature files: acting needs only the networks.
    let learner = checkpoint::load(&run_dir, fresh)?.0;
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let returns = evaluate(&learner, env.as_mut(), episodes, seed, &base, &mut rng)?;
    let (mean, std) = mean_std(&returns);
    println!(
        "{}",
        serde_json::json!({"mean_return": mean, "std_return": std, "episodes": episodes, "env": opts.env, "reg": opts.reg})
    );
    Ok(())
}
