//! The training loop (see the module doc of `train`).

use super::buffer::{ReplayBuffer, Transition};
use super::checkpoint::{self, LoopState};
use super::config::RunConfig;
use super::csv::Csv;
use super::diverged::{check_action, stop_diverged};
use super::env::make_env;
use super::eval::evaluate;
use super::finished::{clear_finished, write_finished, Reason};
use super::learner::{Learner, Mode};
use super::progress::Progress;
use super::Logger;
use crate::stats::mean_std;
use crate::tabular::{check_lambda, parse_regularizer};
use anyhow::{bail, Context, Result};
use rac_agent::temperature::{continuous_target, discrete_target, LambdaSetting};
use rac_core::{DensityPhi, RegularizerExt, SharedRegularizer};
use rac_envs::wrappers::RecordEpisodeStatistics;
use rac_envs::{Action, Env, Space};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

/// Set by Ctrl-C: the loop saves a checkpoint and stops.
static STOP: AtomicBool = AtomicBool::new(false);

/// Whether Ctrl-C asked the run to stop (long evaluations check it too).
pub(crate) fn stop_requested() -> bool {
    STOP.load(Ordering::SeqCst)
}

fn install_ctrl_c() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        if let Err(e) = ctrlc::set_handler(|| STOP.store(true, Ordering::SeqCst)) {
            eprintln!("warning: Ctrl-C will not save a checkpoint ({e})");
        }
    });
}

/// Settings that must be positive or at least 1, checked before anything is built.
fn validate(opts: &RunConfig) -> Result<Option<f64>> {
    let fixed_lambda = opts.lambda.fixed()?;
    if let Some(lambda) = fixed_lambda {
        check_lambda(lambda)?;
    }
    if fixed_lambda.is_none() && !(opts.lambda_init > 0.0 && opts.lambda_init.is_finite()) {
        bail!("lambda_init must be > 0 (got {})", opts.lambda_init);
    }
    let counts = [
        ("total_steps", opts.total_steps),
        ("eval_every", opts.eval_every),
        ("eval_episodes", opts.eval_episodes),
        ("batch_size", opts.batch_size),
        ("checkpoint_every", opts.checkpoint_every),
        ("train_freq", opts.train_freq),
        ("gradient_steps", opts.gradient_steps),
        (
            "target_update_interval",
            opts.target_update_interval as usize,
        ),
    ];
    if let Some((name, _)) = counts.iter().find(|(_, v)| *v == 0) {
        bail!("{name} must be at least 1 (--{})", name.replace('_', "-"));
    }
    if !(opts.adam_eps > 0.0 && opts.adam_eps.is_finite()) {
        bail!("adam_eps must be > 0 (got {})", opts.adam_eps);
    }
    if !(opts.tau > 0.0 && opts.tau <= 1.0) {
        bail!("tau must be in (0, 1] (got {})", opts.tau);
    }
    Ok(fixed_lambda)
}

/// Everything [`train`] checks before it builds anything: the regularizer (parsed, Assumption
/// 1), lambda and the other settings, the env name.
pub fn check_config(opts: &RunConfig) -> Result<()> {
    parse_regularizer(&opts.reg)?.validate()?;
    validate(opts)?;
    make_env(&opts.env)?;
    Ok(())
}

/// Runs one training job as `opts` says (see the module doc of `train`); with `resume`, continues
/// from `RUN_DIR/checkpoint/`. The regularizer is parsed from `opts.reg`.
pub fn train(opts: &RunConfig, resume: bool) -> Result<()> {
    train_with(opts, parse_regularizer(&opts.reg)?, resume)
}

/// [`train`] with a given regularizer (a user's own `Regularizer`, say); `opts.reg` is only
/// recorded in `config.json` (set it to the regularizer's name). The regularizer is checked
/// against Assumption 1 first.
pub fn train_with(opts: &RunConfig, reg: SharedRegularizer, resume: bool) -> Result<()> {
    reg.validate()?;
    let run_dir = opts.resolved_run_dir();
    let fixed_lambda = validate(opts)?;
    let mut env = RecordEpisodeStatistics::new(make_env(&opts.env)?);
    let mut eval_env = make_env(&opts.env)?;
    let obs_dim = env.observation_space().flat_dim();
    let action_space = env.action_space().clone();
    let act_dim = Learner::stored_action_dim(&action_space);
    let base = opts.device.device()?;

    std::fs::create_dir_all(&run_dir)
        .with_context(|| format!("cannot create the run directory {}", run_dir.display()))?;
    // Written again when this run is over (a resumed run with more steps is not finished).
    clear_finished(&run_dir);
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

    base.seed(opts.seed);
    let learner_dev = base.clone().autodiff();
    let lambda = match fixed_lambda {
        Some(value) => LambdaSetting::Fixed(value),
        None => {
            let target = opts.lambda_target.unwrap_or_else(|| match &action_space {
                Space::Discrete { n } => discrete_target(reg.as_ref(), *n, opts.target_kappa),
                Space::Box(b) => continuous_target(
                    &DensityPhi::new(reg.clone(), opts.density_extension),
                    b.flat_dim(),
                ),
            });
            LambdaSetting::Auto {
                init: opts.lambda_init,
                target,
            }
        }
    };
    let mut learner = Learner::new(
        env.observation_space(),
        &action_space,
        reg,
        lambda,
        opts.rac_config(),
        &learner_dev,
    );
    let mut buffer = ReplayBuffer::for_space(
        opts.buffer_size.min(opts.total_steps).max(1),
        env.observation_space(),
        act_dim,
    )?;
    let mut rng = ChaCha8Rng::seed_from_u64(opts.seed);
    let mut first_step = 1;
    // The step of the checkpoint on disk (kept when a run diverges with broken weights).
    let mut last_saved = None;
    if resume {
        let (loaded, state) = checkpoint::load(&run_dir, learner)?;
        learner = loaded;
        learner.set_updates(state.updates);
        rng = state.rng()?;
        first_step = state.step + 1;
        last_saved = Some(state.step);
        // A new episode and new network noise: the env and device states are not saved.
        base.seed(opts.seed.wrapping_add(state.step as u64));
        let refill = if checkpoint::load_buffer(&run_dir, &mut buffer)? {
            format!("{} transitions restored", buffer.len())
        } else {
            "the replay buffer refills first".into()
        };
        eprintln!(
            "resuming {} at step {first_step} ({refill})",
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
        "training {} with {} (lambda {:?}) on {:?} for {} steps -> {} (replay buffer {:.1} MB)",
        env.id(),
        opts.reg,
        lambda,
        opts.device,
        opts.total_steps,
        run_dir.display(),
        buffer.bytes() as f64 / 1e6
    );
    let mut progress = Progress::new(first_step - 1, opts.total_steps);
    let save = |learner: &Learner, buffer: &ReplayBuffer, t: usize, rng: &ChaCha8Rng| {
        let state = LoopState::capture(t, learner, rng);
        checkpoint::save(
            &run_dir,
            learner,
            &state,
            opts.save_buffer.then_some(buffer),
        )
    };
    for t in first_step..=opts.total_steps {
        let action = if t <= opts.learning_starts {
            Learner::random_action(&action_space, &mut rng)
        } else {
            learner.act(&obs, Mode::Explore, &base, &mut rng)
        };
        if let Err(e) = check_action(&action) {
            return Err(stop_diverged(
                (&mut log, &progress),
                &run_dir,
                None,
                t,
                last_saved,
                e,
            ));
        }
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
            progress.episode(ep.ret);
        }
        obs = if step.done() {
            env.reset(None).0
        } else {
            step.obs
        };

        if t > opts.learning_starts && buffer.len() >= min_fill && t % opts.train_freq == 0 {
            for _ in 0..opts.gradient_steps {
                let sample = buffer.sample(opts.batch_size, &mut rng);
                let (m, sparsity) = match learner.update(sample, obs_dim, &learner_dev) {
                    Ok(result) => result,
                    Err(e) => {
                        // A diverged run is a result: sweeps skip it (`--resume` still works).
                        let save_state = |s| save(&learner, &buffer, s, &rng);
                        let keep: Option<&dyn Fn(usize) -> Result<()>> =
                            learner.params_finite().then_some(&save_state);
                        return Err(stop_diverged(
                            (&mut log, &progress),
                            &run_dir,
                            keep,
                            t,
                            last_saved,
                            e,
                        ));
                    }
                };
                if t % 1000 < opts.train_freq {
                    if let Some(sparsity) = sparsity {
                        log.scalar("train/policy_sparsity", t, sparsity)?;
                    }
                    log.scalar("train/critic_loss", t, m.critic_loss)?;
                    log.scalar("train/actor_loss", t, m.actor_loss)?;
                    log.scalar("train/q_mean", t, m.q_mean)?;
                    log.scalar("train/lambda", t, m.lambda)?;
                }
            }
        }
        let sps = (t + 1 - first_step) as f64 / start.elapsed().as_secs_f64();
        if t % 1000 == 0 {
            log.scalar("perf/sps", t, sps)?;
        }
        progress.step(t, sps);
        let mut reached = false;
        if t % opts.eval_every == 0 || t == opts.total_steps {
            let returns = match evaluate(
                &learner,
                eval_env.as_mut(),
                opts.eval_episodes,
                opts.seed + 1_000_000,
                &base,
                &mut rng,
            ) {
                Ok(returns) => returns,
                // A greedy action from broken weights fails in the env: a divergence too.
                Err(e) if !learner.params_finite() => {
                    return Err(stop_diverged(
                        (&mut log, &progress),
                        &run_dir,
                        None,
                        t,
                        last_saved,
                        e,
                    ));
                }
                Err(e) => return Err(e),
            };
            let (mean, std) = mean_std(&returns);
            eval_csv.row(format_args!("{t},{mean},{std}"))?;
            log.scalar("eval/return", t, mean)?;
            log.flush()?;
            progress.eval(mean, &format!("step {t:>8}: eval return {mean:10.2} +- {std:8.2}  ({sps:.0} steps/s, {} transitions stored)", buffer.len()));
            reached = opts.stop_return.is_some_and(|goal| mean >= goal);
        }
        if t % opts.checkpoint_every == 0 || t == opts.total_steps || reached {
            // Never replace a good checkpoint with broken weights.
            if !learner.params_finite() {
                let e = anyhow::anyhow!("a network weight is not finite at the checkpoint");
                return Err(stop_diverged(
                    (&mut log, &progress),
                    &run_dir,
                    None,
                    t,
                    last_saved,
                    e,
                ));
            }
            save(&learner, &buffer, t, &rng)?;
            last_saved = Some(t);
        }
        if reached {
            progress.println(&format!(
                "step {t}: the eval return reached stop_return = {}; stopping (checkpoint saved)",
                opts.stop_return.unwrap_or_default()
            ));
            progress.finish();
            log.flush()?;
            return write_finished(&run_dir, t, Reason::StopReturn);
        }
        if STOP.load(Ordering::SeqCst) {
            save(&learner, &buffer, t, &rng)?;
            log.flush()?;
            progress.finish();
            eprintln!(
                "interrupted at step {t}: checkpoint saved; continue with `rac-train --resume {}`",
                run_dir.display()
            );
            return Ok(());
        }
    }
    progress.finish();
    log.flush()?;
    write_finished(&run_dir, opts.total_steps, Reason::TotalSteps)
}
