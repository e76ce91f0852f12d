//! Opening a run, in named steps: take the directory's lock and check it is free for a fresh
//! run ([`Session::open`]), build what the run trains with ([`Built::new`]), restore it from the
//! checkpoint on resume ([`Restored::from_checkpoint`]) after every check, bring the env to
//! where the run stands ([`start_env`]), and only then write the directory ([`write_start`]).

use crate::train::budget::{buffer_for_space, check_device_copy, check_network_memory};
use crate::train::checkpoint::numerics::{self, Provenance};
use crate::train::checkpoint::run_dir::{
    check_recorded, check_run_files, prepare_fresh, RunLock, Start,
};
use crate::train::checkpoint::{self, RunIdentity};
use crate::train::eval::eval_envs;
use crate::train::logs::csv::{cut_after, Csv};
use crate::train::logs::event_files::cut_event_files;
use crate::train::logs::finished::{clear_finished, read_finished, Reason};
use crate::train::session::env::make_env;
use crate::train::session::episode_log::EpisodeLog;
use crate::train::session::learner::{make_agent, stored_action_dim};
use crate::train::session::progress::Progress;
use crate::train::session::Parts;
use crate::train::session::Session;
use crate::train::settings::config::RunConfig;
use crate::train::settings::save_buffer::SaveBuffer;
use crate::train::Logger;
use anyhow::{bail, Result};
use rac_agent::learner::agent::Agent;
use rac_agent::learner::config::Placement;
use rac_agent::learner::temperature::{continuous_target, discrete_target, LambdaSetting};
use rac_agent::replay::{DeviceReplay, Replay};
use rac_core::{DensityPhi, SharedRegularizer};
use rac_envs::wrappers::RecordEpisodeStatistics;
use rac_envs::{Env, Obs, Space};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use std::path::Path;
use std::time::Instant;

impl<'a> Session<'a> {
    /// Builds the run (envs, learner, buffer, logs, `config.json`) or, with [`Start::Resume`],
    /// restores it from `RUN_DIR/checkpoint/`. The directory's lock is taken first, and every
    /// check (a run already there, the checkpoint's files, its env and spaces, its step against
    /// `total_steps`) comes before anything in the directory is written. `fixed_lambda` is the
    /// checked `--lambda` (`None`: auto); `provenance` the numerics the run is computed with
    /// (recorded in a fresh run, checked against the recorded ones on resume).
    pub(in crate::train) fn open(
        opts: &'a RunConfig,
        reg: SharedRegularizer,
        fixed_lambda: Option<f64>,
        start: Start,
        provenance: Provenance,
    ) -> Result<Self> {
        let run_dir = opts.resolved_run_dir();
        let lock = RunLock::acquire(&run_dir)?;
        let resume = start == Start::Resume;
        if !resume {
            prepare_fresh(&run_dir, start == Start::Overwrite)?;
        }
        let mut built = Built::new(opts, reg, fixed_lambda)?;
        let mut restored = if resume {
            Restored::from_checkpoint(&run_dir, opts, &mut built, &provenance)?
        } else {
            Restored::fresh(opts)
        };
        let (episode, obs) = start_env(
            &mut built.parts.env,
            restored.episode.clone(),
            opts,
            restored.first_step,
        )?;
        // Checked; from here on the directory is written.
        let (eval_csv, log) =
            write_start(&run_dir, opts, resume, restored.last_saved, &provenance)?;
        announce(&run_dir, opts, &built, &restored, resume);
        let learner = match restored.learner.take() {
            Some(loaded) => loaded,
            None => built.learner.take().expect("built"),
        };
        Ok(Session {
            opts,
            run_dir,
            parts: built.parts,
            learner,
            rng: restored.rng,
            log,
            eval_csv,
            progress: Progress::new(restored.first_step - 1, opts.total_steps),
            obs,
            episode,
            first_step: restored.first_step,
            last_saved: restored.last_saved,
            eval_due: restored.eval_due,
            start: Instant::now(),
            lock,
        })
    }
}

/// What a run trains with, before any checkpoint is read: the parts the session keeps
/// ([`Parts`]), the learner as initialized from the seed and its lambda.
struct Built {
    parts: Parts,
    lambda: LambdaSetting,
    learner: Option<Box<dyn Agent>>,
}

impl Built {
    /// The envs, then (their sizes checked against memory) the learner on `opts.device` and the
    /// replay buffer.
    fn new(opts: &RunConfig, reg: SharedRegularizer, fixed_lambda: Option<f64>) -> Result<Self> {
        let env = RecordEpisodeStatistics::new(make_env(&opts.env)?);
        let eval_envs = eval_envs(&opts.env, opts.eval_batch, opts.eval_episodes)?;
        let action_space = env.action_space().clone();
        let act_dim = stored_action_dim(&action_space);
        let identity = RunIdentity::of(env.id(), env.observation_space(), &action_space);
        let n_actions = match &action_space {
            Space::Discrete { n } => *n,
            Space::Box(_) => act_dim,
        };
        check_network_memory(env.observation_space().flat_dim(), n_actions, &opts.hidden)?;
        let base = opts.device.device()?;
        let learner_dev = base.clone().autodiff();
        let lambda = lambda_setting(opts, &reg, fixed_lambda, &action_space);
        let learner = make_agent(
            env.observation_space(),
            &action_space,
            reg,
            lambda,
            opts.rac_config(),
            &learner_dev,
            opts.seed,
        );
        let capacity = opts.buffer_capacity();
        if opts.replay.replay() == Placement::Device && opts.device.is_cpu() {
            check_device_copy(capacity, env.observation_space(), act_dim)?;
        }
        let buffer = buffer_for_space(capacity, env.observation_space(), act_dim)?;
        let replay: Box<dyn Replay> = match opts.replay.replay() {
            Placement::Device => Box::new(DeviceReplay::new(buffer, &base)?),
            Placement::Host => Box::new(buffer),
        };
        Ok(Built {
            parts: Parts {
                identity,
                env,
                eval_envs,
                action_space,
                base,
                learner_dev,
                replay,
            },
            lambda,
            learner: Some(learner),
        })
    }
}

/// Where the run stands: at its start, or where its checkpoint left it.
struct Restored {
    learner: Option<Box<dyn Agent>>,
    rng: ChaCha8Rng,
    first_step: usize,
    last_saved: Option<usize>,
    eval_due: bool,
    /// The env's episode so far (`None`: a checkpoint from before episodes were saved).
    episode: Option<EpisodeLog>,
    /// What the resume says of the buffer.
    refill: String,
}

impl Restored {
    /// A fresh run: step 1, the loop's generator from the seed, the first episode's seed.
    fn fresh(opts: &RunConfig) -> Self {
        Restored {
            learner: None,
            rng: ChaCha8Rng::seed_from_u64(opts.seed),
            first_step: 1,
            last_saved: None,
            eval_due: false,
            episode: Some(EpisodeLog::new(opts.seed)),
            refill: String::new(),
        }
    }

    /// The checkpoint of `run_dir`, after its checks (the numerics, the run files, a finished
    /// run, a crash mid-save, the files' manifest, the env and spaces, the settings it
    /// records, its step against `total_steps`); the learner and buffer of `built` are
    /// replaced by the saved ones.
    fn from_checkpoint(
        run_dir: &Path,
        opts: &RunConfig,
        built: &mut Built,
        provenance: &Provenance,
    ) -> Result<Self> {
        numerics::check_resume(run_dir, provenance)?;
        check_run_files(run_dir)?;
        check_finished(run_dir, opts)?;
        checkpoint::recover(run_dir)?;
        let initial = built.learner.take().expect("built");
        let (mut learner, state) = checkpoint::load(run_dir, initial)?;
        state.check_identity(&built.parts.identity)?;
        if let Some(recorded) = &state.settings {
            check_recorded(recorded, opts)?;
        }
        // A stop that cut the last step's evaluation short leaves only that evaluation; a
        // stop after the last step's evaluation and checkpoint (no finished.json yet) leaves
        // nothing but the finishing, which the loop then does with no step to run.
        let last_eval_due = state.eval_due && state.step == opts.total_steps;
        let only_finish = state.step == opts.total_steps && !state.eval_due;
        if state.step >= opts.total_steps && !last_eval_due && !only_finish {
            bail!("the checkpoint is at step {} and total_steps is {}: pass a larger --total-steps to continue", state.step, opts.total_steps);
        }
        learner.set_updates(state.updates);
        let refill = if checkpoint::load_buffer(run_dir, built.parts.replay.host_mut())? {
            format!("{} transitions restored", built.parts.replay.host().len())
        } else {
            "the replay buffer was not saved: it refills first, so the run goes on from \
             here but not as it would have without the stop"
                .into()
        };
        Ok(Restored {
            learner: Some(learner),
            rng: state.rng()?,
            first_step: state.step + 1,
            last_saved: Some(state.step),
            eval_due: state.eval_due,
            episode: state.episode.clone(),
            refill,
        })
    }
}

/// The env as the checkpoint left it (the replay of its episode), or its first reset (a fresh
/// run's log holds just the seed); a checkpoint from before episodes were saved starts a new
/// one.
fn start_env(
    env: &mut RecordEpisodeStatistics<Box<dyn Env>>,
    episode: Option<EpisodeLog>,
    opts: &RunConfig,
    first_step: usize,
) -> Result<(EpisodeLog, Obs)> {
    Ok(match episode {
        Some(log) => {
            let obs = log.replay(env)?;
            (log, obs)
        }
        None => {
            let seed = opts.seed.wrapping_add(first_step as u64 - 1);
            (EpisodeLog::new(seed), env.reset(Some(seed)).0)
        }
    })
}

/// The first writes into the checked directory: `finished.json` cleared (a resumed run with
/// more steps is not finished), the rows and events after the checkpoint cut (they are written
/// again from it), `numerics.json` (fresh runs), `config.json`, and `eval.csv` and the logs
/// opened.
fn write_start(
    run_dir: &Path,
    opts: &RunConfig,
    resume: bool,
    last_saved: Option<usize>,
    provenance: &Provenance,
) -> Result<(Csv, Logger)> {
    clear_finished(run_dir);
    if let Some(step) = last_saved {
        for csv in ["eval.csv", "metrics.csv", "perf.csv"] {
            cut_after(&run_dir.join(csv), step)?;
        }
        cut_event_files(run_dir, step)?;
    }
    if !resume {
        numerics::write(run_dir, provenance)?;
    }
    let resolved = RunConfig {
        run_dir: Some(run_dir.to_path_buf()),
        ..opts.clone()
    };
    std::fs::write(run_dir.join("config.json"), resolved.saved_json()?)?;
    let eval_csv = Csv::open(
        run_dir.join("eval.csv"),
        "step,mean_return,std_return",
        resume,
    )?;
    let log = if resume {
        Logger::resume(run_dir)?
    } else {
        Logger::new(run_dir)?
    };
    Ok((eval_csv, log))
}

/// The run's first lines on stderr.
fn announce(run_dir: &Path, opts: &RunConfig, built: &Built, restored: &Restored, resume: bool) {
    if resume {
        crate::note!(
            "resuming {} at step {} ({})",
            run_dir.display(),
            restored.first_step,
            restored.refill
        );
    }
    crate::note!(
        "training {} with {} (lambda {:?}) on {:?} for {} steps -> {} (replay buffer {:.1} MB)",
        built.parts.env.id(),
        opts.reg,
        built.lambda,
        opts.device,
        opts.total_steps,
        run_dir.display(),
        built.parts.replay.host().bytes() as f64 / 1e6
    );
    if opts.save_buffer == SaveBuffer::Auto
        && !opts.save_buffer.saves(built.parts.replay.host().bytes())
    {
        crate::note!(
            "note: the replay buffer ({:.1} GB) is over the 2 GB of save_buffer = auto: \
             checkpoints leave it out, so a resumed run refills it (--save-buffer always \
             keeps it)",
            built.parts.replay.host().bytes() as f64 / 1e9
        );
    }
}

/// A finished run (`finished.json`: its total steps, or `stop_return`) resumes only with a
/// `--total-steps` larger than the one it was given (`config.json`'s); a run that stopped on a
/// non-finite value resumes from its last good checkpoint as before.
fn check_finished(run_dir: &Path, wanted: &RunConfig) -> Result<()> {
    let Some(f) = read_finished(run_dir) else {
        return Ok(());
    };
    if f.reason == Reason::NonFinite {
        return Ok(());
    }
    let given = RunConfig::from_run_dir(run_dir).map_or(f.step, |c| c.total_steps);
    if wanted.total_steps <= given {
        bail!(
            "{} is finished (step {}, {:?}): pass a --total-steps larger than its {given} to continue it",
            run_dir.display(),
            f.step,
            f.reason
        );
    }
    Ok(())
}

/// Lambda as the run uses it: `--lambda X` fixed, or `auto` with `--lambda-target` or the
/// default target of the action space (`discrete_target`, `continuous_target`).
fn lambda_setting(
    opts: &RunConfig,
    reg: &SharedRegularizer,
    fixed_lambda: Option<f64>,
    action_space: &Space,
) -> LambdaSetting {
    match fixed_lambda {
        Some(value) => LambdaSetting::Fixed(value),
        None => {
            let target = opts.lambda_target.unwrap_or_else(|| match action_space {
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
    }
}
