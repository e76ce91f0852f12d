//! One training run as a value: what the loop reads and writes ([`Session`]), its named steps
//! (collect, update, evaluate, checkpoint) and the one place a run ends ([`Session::finish`]).
//!
//! A step either goes on, ends the run ([`End`]: total steps, `stop_return`, Ctrl-C) or halts it
//! ([`Halt`]: a divergence, which still ends with `finished.json` and the last good checkpoint,
//! or an I/O error). Opening a run, fresh or resumed, is [`open`]'s.

pub(crate) mod diverged;
pub(crate) mod env;
pub(crate) mod episode_log;
pub(crate) mod learner;
mod open;
pub(crate) mod progress;
pub(crate) mod run;
mod snapshot;
pub mod stacked;
pub mod stop;

use crate::stats::mean_std;
use crate::train::checkpoint;
use crate::train::checkpoint::run_dir::RunLock;
use crate::train::checkpoint::RunIdentity;
use crate::train::eval::evaluate;
use crate::train::logs::csv::Csv;
use crate::train::logs::finished::{write_finished, Reason};
use crate::train::session::diverged::{check_action, stop_diverged};
use crate::train::session::episode_log::EpisodeLog;
use crate::train::session::learner::{random_action, Mode};
use crate::train::session::progress::Progress;
use crate::train::session::stop::{stop_requested, Interrupted};
use crate::train::settings::config::RunConfig;
use crate::train::Logger;
use anyhow::Result;
use burn::tensor::Device;
use rac_agent::learner::agent::Agent;
use rac_agent::learner::update::{NonFinite, UpdateMetrics};
use rac_agent::replay::{Replay, Transition};
use rac_envs::wrappers::RecordEpisodeStatistics;
use rac_envs::{Action, Env, Obs, Space};
use rand::Rng;
use rand_chacha::ChaCha8Rng;
use std::path::PathBuf;
use std::time::Instant;

/// How a run ends without an error.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum End {
    /// It ran `total_steps`.
    TotalSteps,
    /// The evaluation of step `.0` reached `stop_return`.
    StopReturn(usize),
    /// Ctrl-C after step `.0`.
    Interrupted(usize),
    /// A member of a stacked population that stopped at step `.0` because another member
    /// halted: its state there is not saved (the stack went back with the failing member), its
    /// last checkpoint is kept and resumes it (`stacked`).
    Abandoned(usize),
}

/// Why a step could not go on.
pub(super) enum Halt {
    /// Training went non-finite at step `step`. `weights_finite`: the learner refused the update
    /// and still holds finite weights (its state before the step is saved); otherwise the weights
    /// are broken and the last checkpoint is kept as it was.
    Diverged {
        step: usize,
        weights_finite: bool,
        cause: anyhow::Error,
    },
    /// Anything else (I/O, a failing env): the run stops with this error.
    Error(anyhow::Error),
}

impl From<anyhow::Error> for Halt {
    fn from(e: anyhow::Error) -> Self {
        Halt::Error(e)
    }
}

/// A step's result: `Ok(())` goes on.
pub(super) type Step<T = ()> = std::result::Result<T, Halt>;

/// What a run is built with, its learner aside: the envs, the devices and the replay buffer.
pub(super) struct Parts {
    /// The env and spaces, recorded in every checkpoint.
    identity: RunIdentity,
    env: RecordEpisodeStatistics<Box<dyn Env>>,
    /// The envs the evaluations play on, `eval_batch` of them (at most `eval_episodes`).
    eval_envs: Vec<Box<dyn Env>>,
    action_space: Space,
    /// The acting device (`valid()` copies) and the learner's autodiff device.
    base: Device,
    learner_dev: Device,
    /// The replay buffer, on the host or with its copy on the learner's device
    /// (`replay = "device"`).
    replay: Box<dyn Replay>,
}

/// Everything one run holds between steps.
pub(super) struct Session<'a> {
    opts: &'a RunConfig,
    run_dir: PathBuf,
    /// The envs, the devices and the replay buffer.
    parts: Parts,
    learner: Box<dyn Agent>,
    /// The loop's random stream: warm-up actions, exploration, minibatches, evaluation noise.
    rng: ChaCha8Rng,
    log: Logger,
    eval_csv: Csv,
    progress: Progress,
    /// The observation the next action is taken in.
    obs: Obs,
    /// The calls made on `env` since its last real reset (its state, in every checkpoint).
    episode: EpisodeLog,
    /// The first step this process runs (1, or the checkpoint's step + 1 on resume).
    pub(super) first_step: usize,
    /// The step of the checkpoint on disk (kept when a run diverges with broken weights).
    last_saved: Option<usize>,
    /// The evaluation of the last step was cut short by a signal (see [`Self::evaluate`]).
    pub(super) eval_due: bool,
    start: Instant,
    /// The directory's lock, released when the session ends.
    lock: RunLock,
}

impl<'a> Session<'a> {
    /// 1. Collect: act (uniform random for the first `learning_starts` steps, then a sample of
    ///    the policy), step the env, store the transition with `terminated` (a truncation still
    ///    bootstraps), reset at the end of an episode.
    pub(super) fn collect(&mut self, t: usize) -> Step {
        let action = self.action(t)?;
        self.take(t, action)
    }

    /// The action of step `t`: uniform random during the warm-up, else a sample of the policy.
    fn action(&mut self, t: usize) -> Step<Action> {
        Ok(if t <= self.opts.learning_starts {
            random_action(&self.parts.action_space, &mut self.rng)
        } else {
            self.learner
                .act(&self.obs, Mode::Explore, &self.parts.base, &mut self.rng)
                .map_err(|cause| Halt::Diverged {
                    step: t,
                    weights_finite: false,
                    cause: cause.into(),
                })?
        })
    }

    /// The rest of step 1 with `action`: checked, played, stored, the episode's end handled.
    fn take(&mut self, t: usize, action: Action) -> Step {
        check_action(&action).map_err(|cause| Halt::Diverged {
            step: t,
            weights_finite: false,
            cause,
        })?;
        let step = self.parts.env.step(&action).map_err(anyhow::Error::from)?;
        self.episode.step(&action);
        let stored = match &action {
            Action::Continuous(a) => a.clone(),
            Action::Discrete(i) => vec![*i as f64],
        };
        self.parts.replay.push(&Transition {
            obs: &self.obs,
            action: &stored,
            reward: step.reward,
            next_obs: &step.obs,
            terminated: step.terminated,
        });
        if let Some(ep) = step.info.episode {
            self.log.scalar("rollout/ep_return", t, ep.ret)?;
            self.log.scalar("rollout/ep_length", t, ep.length as f64)?;
            self.progress.episode(ep.ret);
        }
        self.obs = if step.done() {
            if step.info.episode.is_some() {
                // A real end: the next episode gets its own seed from the loop's generator.
                let seed = self.rng.random::<u64>();
                self.episode = EpisodeLog::new(seed);
                self.parts.env.reset(Some(seed)).0
            } else {
                // A lost life inside an episode (EpisodicLife): the game goes on.
                self.episode.soft_reset();
                self.parts.env.reset(None).0
            }
        } else {
            step.obs
        };
        Ok(())
    }

    /// 2. Update: every `train_freq` steps after `learning_starts`, `gradient_steps` minibatch
    ///    updates of the learner (Algorithm 1); a non-finite loss is refused by the learner and
    ///    halts the run.
    pub(super) fn update(&mut self, t: usize) -> Step {
        let o = self.opts;
        if !self.update_due(t) {
            return Ok(());
        }
        let logged = o.logged_update(t);
        for _ in 0..o.gradient_steps {
            if logged {
                self.learner.request_diagnostics();
            }
            let m = self
                .update_once(o.batch_size)
                .map_err(|cause| Halt::Diverged {
                    step: t,
                    // A refused update changed nothing: its state is the one before step t. A
                    // device check that went back `undone` updates holds an older state than
                    // the buffer's: the last checkpoint is kept instead.
                    weights_finite: cause.undone == 0 && self.learner.params_finite(),
                    cause: cause.into(),
                })?;
            if logged {
                for (tag, value) in m.diagnostics.named() {
                    self.log.scalar(tag, t, value)?;
                }
                if let Some(sparsity) = m.sparsity {
                    self.log.scalar("train/policy_sparsity", t, sparsity)?;
                }
                self.log_losses(t, [m.critic_loss, m.actor_loss, m.q_mean, m.lambda])?;
            }
        }
        Ok(())
    }

    /// Whether step `t` updates: after `learning_starts`, with the buffer holding what updates
    /// wait for, every `train_freq` steps.
    fn update_due(&self, t: usize) -> bool {
        let o = self.opts;
        t > o.learning_starts
            && self.parts.replay.host().len() >= o.min_fill()
            && t.is_multiple_of(o.train_freq)
    }

    /// `train/critic_loss`, `train/actor_loss`, `train/q_mean` and `train/lambda` of step `t`.
    fn log_losses(&mut self, t: usize, [critic, actor, q_mean, lambda]: [f64; 4]) -> Result<()> {
        self.log.scalar("train/critic_loss", t, critic)?;
        self.log.scalar("train/actor_loss", t, actor)?;
        self.log.scalar("train/q_mean", t, q_mean)?;
        self.log.scalar("train/lambda", t, lambda)
    }

    /// One update of the learner on a minibatch of `batch` transitions, drawn from the host
    /// buffer or its device copy (the same draw either way).
    fn update_once(&mut self, batch: usize) -> Result<UpdateMetrics, NonFinite> {
        let drawn = self.parts.replay.draw(batch, &mut self.rng);
        self.learner
            .update(drawn.minibatch(), &self.parts.learner_dev, &mut self.rng)
    }

    /// 3. Evaluate: every `eval_every` steps and at the last, `eval_episodes` greedy episodes on
    ///    the evaluation env (episode k reset with seed `seed + 1000000 + k`), a row of
    ///    `eval.csv`. Returns whether the mean reached `stop_return`.
    ///
    ///    A signal cuts a long evaluation short. Its row is not written and `eval_due` is set:
    ///    the checkpoint of the stop records it, and the resumed run does this evaluation again
    ///    before its first step ([`Self::evaluate_due`]). The greedy episodes draw nothing from
    ///    the loop's generator and reset the evaluation env with fixed seeds, so the row is the
    ///    one the run would have written without the stop.
    pub(super) fn evaluate(&mut self, t: usize) -> Step<bool> {
        let sps = self.sps(t);
        if t.is_multiple_of(1000) {
            self.log.scalar("perf/sps", t, sps)?;
        }
        self.progress.step(t, sps);
        if !self.opts.evaluation_due(t) {
            return Ok(false);
        }
        self.evaluate_now(t)
    }

    /// Steps per second since this process started, as `perf/sps` logs it.
    fn sps(&self, t: usize) -> f64 {
        (t + 1 - self.first_step) as f64 / self.start.elapsed().as_secs_f64()
    }

    /// A resumed run whose stop cut the evaluation of the checkpoint's step short does it now,
    /// then saves the checkpoint again so that it no longer asks for it. Returns whether the
    /// mean reached `stop_return`.
    pub(super) fn evaluate_due(&mut self) -> Step<bool> {
        let t = self.first_step - 1;
        self.progress.println(&format!(
            "step {t}: the evaluation cut short by the stop, again"
        ));
        let reached = self.evaluate_now(t)?;
        if !self.eval_due {
            self.checkpoint(t, true)?;
        }
        Ok(reached)
    }

    /// The evaluation of step `t` (see [`Self::evaluate`]).
    fn evaluate_now(&mut self, t: usize) -> Step<bool> {
        // The speed since this process started; none for the evaluation a resumed run redoes
        // before its first step.
        let speed = if t >= self.first_step {
            format!("{:.0} steps/s", self.sps(t))
        } else {
            "redone after the stop".to_string()
        };
        let evaluation = evaluate(
            self.learner.as_ref(),
            &mut self.parts.eval_envs,
            self.opts.eval_episodes,
            self.opts.seed.wrapping_add(1_000_000),
            self.opts.gamma,
            &self.parts.base,
        )
        .map_err(|cause| {
            // A greedy action from broken weights fails in the env: a divergence too.
            if self.learner.params_finite() {
                Halt::Error(cause)
            } else {
                Halt::Diverged {
                    step: t,
                    weights_finite: false,
                    cause,
                }
            }
        })?;
        if stop_requested() {
            // A signal cut the evaluation short: discard it (the run stops after this step, and
            // its checkpoint asks the resumed run to do it again).
            self.eval_due = true;
            self.progress.println(&format!(
                "step {t}: the evaluation was cut short by the signal; the resumed run does it again"
            ));
            return Ok(false);
        }
        self.eval_due = false;
        let (mean, std) = mean_std(&evaluation.returns);
        self.eval_csv.row(format_args!("{t},{mean},{std}"))?;
        self.log.scalar("eval/return", t, mean)?;
        if let Some(q) = evaluation.q_bias {
            self.log.scalar("eval/q_estimate", t, q.q_estimate)?;
            self.log.scalar("eval/mc_return", t, q.mc_return)?;
            self.log.scalar("eval/q_bias", t, q.bias())?;
        }
        self.log.flush()?;
        self.progress.eval(
            mean,
            &format!(
                "step {t:>8}: eval return {mean:10.2} +- {std:8.2}  ({speed}, {} transitions stored)",
                self.parts.replay.host().len()
            ),
        );
        Ok(self.opts.stop_return.is_some_and(|goal| mean >= goal))
    }

    /// 4. Checkpoint: every `checkpoint_every` steps, at the last step and when `force`d (the run
    ///    ends here). Broken weights never replace a good checkpoint: they halt the run.
    pub(super) fn checkpoint(&mut self, t: usize, force: bool) -> Step {
        if !(force || self.opts.checkpoint_due(t)) {
            return Ok(());
        }
        // The device path's divergence check runs now, so that only checked weights are saved.
        self.learner.sync().map_err(|cause| Halt::Diverged {
            step: t,
            weights_finite: false,
            cause: cause.into(),
        })?;
        if !self.learner.params_finite() {
            return Err(Halt::Diverged {
                step: t,
                weights_finite: false,
                cause: anyhow::anyhow!("a network weight is not finite at the checkpoint"),
            });
        }
        self.save(t)?;
        self.last_saved = Some(t);
        Ok(())
    }

    /// Writes `RUN_DIR/checkpoint/` as of step `t`, and logs how long it took and its size
    /// (`perf/checkpoint_seconds`, `perf/checkpoint_mb`). The logs are flushed first, so that
    /// the checkpoint covers every row written before it: a run killed right after a save
    /// resumes with all its rows (a resume cuts only the rows after the checkpoint's step).
    fn save(&mut self, t: usize) -> Result<()> {
        self.lock.check_held()?;
        self.log.flush()?;
        let started = Instant::now();
        self.snapshot().save(t)?;
        let seconds = started.elapsed().as_secs_f64();
        let bytes = snapshot::dir_bytes(&checkpoint::checkpoint_dir(&self.run_dir));
        self.log.scalar("perf/checkpoint_seconds", t, seconds)?;
        self.log.scalar("perf/checkpoint_mb", t, bytes as f64 / 1e6)
    }

    /// 5. Stop: the one place a run ends. Flushes the logs, closes the progress bar and writes
    ///    `finished.json` (total steps, `stop_return`, or `non_finite` with the last good
    ///    checkpoint); an interrupted run is not finished and says how to resume it.
    pub(super) fn finish(mut self, outcome: Step<End>) -> Result<()> {
        self.lock.check_held()?;
        let end = match outcome {
            Ok(end) => end,
            Err(Halt::Error(e)) => return Err(e),
            Err(Halt::Diverged {
                step,
                weights_finite,
                cause,
            }) => {
                // The logs first, so that a saved state covers every row before it.
                if let Err(e) = self.log.flush() {
                    return Err(e.context(format!("step {step}: training diverged ({cause:#})")));
                }
                let saved = weights_finite.then(|| self.snapshot().save(step - 1));
                return Err(stop_diverged(
                    &self.progress,
                    &self.run_dir,
                    saved,
                    step,
                    self.last_saved,
                    cause,
                ));
            }
        };
        match end {
            End::TotalSteps => {
                self.progress.finish();
                self.log.flush()?;
                write_finished(&self.run_dir, self.opts.total_steps, Reason::TotalSteps)
            }
            End::StopReturn(t) => {
                self.progress.println(&format!(
                    "step {t}: the eval return reached stop_return = {}; stopping (checkpoint saved)",
                    self.opts.stop_return.unwrap_or_default()
                ));
                self.progress.finish();
                self.log.flush()?;
                write_finished(&self.run_dir, t, Reason::StopReturn)
            }
            End::Abandoned(t) => {
                let step = self.last_saved.unwrap_or(0);
                self.progress.println(&format!(
                    "step {t}: the stacked population stopped (another member halted); this run keeps its checkpoint of step {step}"
                ));
                self.stopped_at(step)
            }
            End::Interrupted(t) => {
                // Never replace a good checkpoint with broken weights.
                let step = if self.learner.sync().is_ok() && self.learner.params_finite() {
                    self.save(t)?;
                    t
                } else {
                    crate::note!("a network weight is not finite: the last checkpoint is kept");
                    self.last_saved.unwrap_or(0)
                };
                self.stopped_at(step)
            }
        }
    }

    /// The end of a run stopped before its end with its checkpoint of `step`: the logs flushed,
    /// the progress bar closed, and [`Interrupted`] (the same command resumes it).
    fn stopped_at(&mut self, step: usize) -> Result<()> {
        self.log.flush()?;
        self.progress.finish();
        Err(Interrupted {
            step,
            run_dir: self.run_dir.clone(),
            population: false,
        }
        .into())
    }
}
