//! A population trained stacked: K continuous-action runs stepped together, their updates one
//! batched update of stacked networks ([`rac_agent::batched::StackedRac`]), so that every
//! matmul of an update serves all K members (one kernel launch instead of K on a GPU).
//!
//! Each member is an ordinary run: its own [`Session`] (env, replay buffer, generator, logs,
//! run directory, lock and checkpoints), and only the networks live in the stack. Per step `t`:
//!
//! 1. collect: every member acts (its own uniform warm-up, then one stacked forward pass of
//!    the actors on the K observations with each member's noise drawn from its own generator,
//!    as its own learner's `act` draws it), steps its env and stores its transition;
//! 2. update: each member draws its minibatch and the noise of its two samples from its own
//!    generator, as its own learner does, and the stack takes one update for all (eq. (9) and
//!    (10) per member, `learner::losses`); on the logged updates each member logs its
//!    `train/*` losses (a stacked update measures no `diag/*`);
//! 3. evaluate and 4. checkpoint, when due: each member's state is cut out of the stack into
//!    its own learner ([`StackedRac::write_member`]), which evaluates and saves as a separate
//!    run would, so a member's checkpoint is an ordinary one.
//!
//! So member `k` draws exactly the random numbers its separate run draws; only the stacked
//! sums round in another order, and its numbers equal the separate run's within float
//! tolerance (`tests/stacked_population.rs`), under their own numerics (`.../stacked`,
//! `checkpoint::numerics::STACKED`), so that a comparison never mixes the two by accident.
//!
//! The members share every setting but `seed`, `lambda`, `reg` and `run_dir`, and take fixed
//! lambdas and no `stop_return` (the stack steps every member to `total_steps`). A resumed
//! population restacks its members' checkpoints; members whose checkpoints stand at different
//! steps (a kill between two members' saves) train as one stack per step, one after another.
//! When a member
//! halts (a divergence), the population stops: that member ends as a separate run would, the
//! others keep their last checkpoint (the stack went back with the failing member) and resume
//! from it when the same command runs again.

use crate::train::checkpoint::numerics::Provenance;
use crate::train::checkpoint::run_dir::Start;
use crate::train::session::env::make_env;
use crate::train::session::run::validate;
use crate::train::session::stop::{install_stop_handler, stop_requested};
use crate::train::session::{End, Halt, Session, Step};
use crate::train::settings::config::RunConfig;
use anyhow::{anyhow, bail, Result};
use rac_agent::batched::batch::{upload_noise, StackedNoise};
use rac_agent::batched::{BatchError, StackedBatch, StackedRac};
use rac_agent::continuous::{Batch, ContinuousRac};
use rac_agent::learner::agent::{f32_row, normal_values, HostBatch};
use rac_agent::learner::config::UpdateOrder;
use rac_agent::learner::update::upload;
use rac_agent::replay::Drawn;
use rac_core::{RegularizerExt, SharedRegularizer};
use rac_envs::{Action, Space};
use std::collections::BTreeMap;

/// One member of a stacked population: its settings, its regularizer and how it starts.
pub struct StackedMember<'a> {
    /// The member's settings.
    pub opts: &'a RunConfig,
    /// Its regularizer (`opts.reg` parsed).
    pub reg: SharedRegularizer,
    /// Fresh, resumed or overwriting.
    pub start: Start,
}

/// The settings in which a stack's members may differ.
const OWN_SETTINGS: [&str; 4] = ["seed", "lambda", "reg", "run_dir"];

/// Trains `members` stacked (see the module doc). `Err`: the population could not start (its
/// members cannot be stacked, or a member's run does not open), nothing trained; else each
/// member's outcome, in order, as [`crate::train::train_in`] would return it.
pub fn train_stacked(members: &[StackedMember]) -> Result<Vec<Result<()>>> {
    install_stop_handler();
    let lambdas = check_members(members)?;
    let mut sessions = Vec::with_capacity(members.len());
    for (m, &lambda) in members.iter().zip(&lambdas) {
        let provenance = Provenance::current(m.opts.device).stacked();
        sessions.push(Session::open(
            m.opts,
            m.reg.clone(),
            Some(lambda),
            m.start,
            provenance,
        )?);
    }
    // Members resumed from checkpoints of different steps (a kill between two members' saves)
    // are stacked by step, one stack after another.
    let mut by_step: BTreeMap<usize, Vec<(usize, Session, f64)>> = BTreeMap::new();
    for (k, (session, lambda)) in sessions.into_iter().zip(lambdas).enumerate() {
        by_step
            .entry(session.first_step)
            .or_default()
            .push((k, session, lambda));
    }
    let mut outcomes: Vec<Option<Result<()>>> = (0..members.len()).map(|_| None).collect();
    for group in by_step.into_values() {
        let (ks, (sessions, lambdas)): (Vec<usize>, (Vec<Session>, Vec<f64>)) =
            group.into_iter().map(|(k, s, l)| (k, (s, l))).unzip();
        let mut population = Stacked::new(sessions, lambdas)?;
        let ends = population.run();
        for ((k, session), end) in ks.into_iter().zip(population.sessions).zip(ends) {
            outcomes[k] = Some(session.finish(end));
        }
    }
    Ok(outcomes
        .into_iter()
        .map(|o| o.expect("every member in one stack"))
        .collect())
}

/// The members' fixed lambdas, after the checks a stack needs before any run opens: each
/// member's own (its regularizer, its settings), a fixed lambda, no `stop_return`, and every
/// setting but [`OWN_SETTINGS`] the same as the first member's.
fn check_members(members: &[StackedMember]) -> Result<Vec<f64>> {
    let Some(first) = members.first() else {
        bail!("a stacked population has at least one member");
    };
    let shared = |opts: &RunConfig| -> Result<toml::Table> {
        let mut table = match toml::Value::try_from(opts)? {
            toml::Value::Table(t) => t,
            _ => unreachable!("a struct serializes to a table"),
        };
        for key in OWN_SETTINGS {
            table.remove(key);
        }
        Ok(table)
    };
    let first_shared = shared(first.opts)?;
    let mut lambdas = Vec::with_capacity(members.len());
    for m in members {
        let dir = m.opts.resolved_run_dir();
        m.reg.validate()?;
        let Some(lambda) = validate(m.opts)? else {
            bail!(
                "{}: lambda = auto: a stacked population takes fixed lambdas (give each member a number, e.g. --lambda 0.1,0.2), or train it without --stacked",
                dir.display()
            );
        };
        if !matches!(make_env(&m.opts.env)?.action_space(), Space::Box(_)) {
            bail!(
                "{}: {} has discrete actions: a stacked population takes continuous-action envs; train it without --stacked",
                dir.display(),
                m.opts.env
            );
        }
        if m.opts.update_order != UpdateOrder::SideBySide {
            bail!(
                "{}: update_order = critic-first: a stacked population updates side by side (the default order); train it without --stacked",
                dir.display()
            );
        }
        if m.opts.stop_return.is_some() {
            bail!(
                "{}: stop_return is set: a stacked population steps every member to total_steps; drop stop_return or train without --stacked",
                dir.display()
            );
        }
        let own = shared(m.opts)?;
        if let Some(key) = first_shared
            .iter()
            .find(|(k, v)| own.get(*k) != Some(*v))
            .map(|(k, _)| k.clone())
            .or_else(|| own.keys().find(|k| !first_shared.contains_key(*k)).cloned())
        {
            bail!(
                "{}: setting `{key}` differs from {}'s: a stacked population's members differ only in {}; train them without --stacked",
                dir.display(),
                first.opts.resolved_run_dir().display(),
                OWN_SETTINGS.join(", ")
            );
        }
        lambdas.push(lambda);
    }
    Ok(lambdas)
}

/// Why the population stopped at step `step`: the members that halted, with why.
struct Stopped {
    step: usize,
    halts: Vec<(usize, Halt)>,
}

/// The open members and their stack.
struct Stacked<'a> {
    sessions: Vec<Session<'a>>,
    stack: StackedRac,
    lambdas: Vec<f64>,
}

/// The continuous learner a session holds (a stack takes no other).
fn continuous<'s>(session: &'s mut Session) -> Result<&'s mut ContinuousRac> {
    let dir = session.run_dir.display().to_string();
    session
        .learner
        .as_any_mut()
        .downcast_mut::<ContinuousRac>()
        .ok_or_else(|| {
            anyhow!("{dir}: a discrete-action env: a stacked population takes continuous-action envs; train it without --stacked")
        })
}

impl<'a> Stacked<'a> {
    /// The stack of the opened `sessions`, which stand at one step.
    fn new(mut sessions: Vec<Session<'a>>, lambdas: Vec<f64>) -> Result<Self> {
        debug_assert!(sessions
            .iter()
            .all(|s| s.first_step == sessions[0].first_step));
        let mut learners = Vec::with_capacity(sessions.len());
        for s in sessions.iter_mut() {
            learners.push(&*continuous(s)?);
        }
        let stack = StackedRac::stack(&learners).map_err(|e| anyhow!("{e}"))?;
        Ok(Stacked {
            sessions,
            stack,
            lambdas,
        })
    }

    /// Every member's outcome: the population's end for all, or the halts of the members that
    /// halted and [`End::Abandoned`] for the others.
    fn run(&mut self) -> Vec<Step<End>> {
        let n = self.sessions.len();
        match self.steps() {
            Ok(end) => (0..n).map(|_| Ok(end)).collect(),
            Err(Stopped { step, halts }) => {
                let mut outcomes: Vec<Step<End>> =
                    (0..n).map(|_| Ok(End::Abandoned(step))).collect();
                for (k, halt) in halts {
                    outcomes[k] = Err(halt);
                }
                outcomes
            }
        }
    }

    /// Steps 1-4 of every member for every step, as `run::run_steps` does for one run.
    fn steps(&mut self) -> Result<End, Stopped> {
        let (first, opts) = (self.sessions[0].first_step, self.sessions[0].opts);
        if self.sessions.iter().any(|s| s.eval_due) {
            self.each(first - 1, |s| match s.eval_due {
                true => s.evaluate_due().map(|_| ()),
                false => Ok(()),
            })?;
            if stop_requested() {
                return Ok(End::Interrupted(first - 1));
            }
        }
        for t in first..=opts.total_steps {
            self.collect(t)?;
            self.update(t)?;
            if opts.evaluation_due(t) || opts.checkpoint_due(t) {
                self.write_members(t)?;
            }
            self.each(t, |s| s.evaluate(t).map(|_| ()))?;
            self.each(t, |s| s.checkpoint(t, false))?;
            if stop_requested() {
                self.write_members(t)?;
                return Ok(End::Interrupted(t));
            }
        }
        Ok(End::TotalSteps)
    }

    /// `f` on every member; the members that halted stop the population at step `t`.
    fn each(&mut self, t: usize, mut f: impl FnMut(&mut Session) -> Step) -> Result<(), Stopped> {
        let halts: Vec<(usize, Halt)> = self
            .sessions
            .iter_mut()
            .enumerate()
            .filter_map(|(k, s)| f(s).err().map(|halt| (k, halt)))
            .collect();
        match halts.is_empty() {
            true => Ok(()),
            false => Err(Stopped { step: t, halts }),
        }
    }

    /// Step 1 for every member: the warm-up's own uniform actions, then the stacked actors'
    /// samples, each member's noise from its own generator.
    fn collect(&mut self, t: usize) -> Result<(), Stopped> {
        if t <= self.sessions[0].opts.learning_starts {
            return self.each(t, |s| s.collect(t));
        }
        // Every member's observation and noise, each in one upload.
        let (k, base) = (self.sessions.len(), self.sessions[0].parts.base.clone());
        let act_dim = self.sessions[0].parts.action_space.flat_dim();
        let (mut obs, mut eps) = (Vec::new(), Vec::new());
        for s in self.sessions.iter_mut() {
            obs.extend(f32_row(&s.obs));
            eps.extend(normal_values(&mut s.rng, act_dim));
        }
        let rows = |v: Vec<f32>| upload(&v, &base).reshape([k as i32, 1, -1]);
        let actions = self.stack.explore(rows(obs), rows(eps));
        let mut rows = actions.chunks(act_dim);
        self.each(t, |s| {
            let row = rows.next().expect("one row per member");
            s.take(t, Action::Continuous(row.to_vec()))
        })
    }

    /// Step 2: when due, `gradient_steps` stacked updates, each member on its own minibatch and
    /// noise; the logged ones log each member's losses.
    fn update(&mut self, t: usize) -> Result<(), Stopped> {
        let opts = self.sessions[0].opts;
        if !self.sessions[0].update_due(t) {
            return Ok(());
        }
        for _ in 0..opts.gradient_steps {
            if opts.logged_update(t) {
                self.stack.request_metrics();
            }
            let (batch, eps) = self.draw(opts.batch_size);
            match self.stack.update_with_noise(&batch, eps.0, eps.1) {
                Ok(Some(m)) => {
                    let lambdas = self.lambdas.clone();
                    let mut k = 0;
                    self.each(t, |s| {
                        let losses = [m.critic_loss[k], m.actor_loss[k], m.q_mean[k], lambdas[k]];
                        k += 1;
                        s.log_losses(t, losses).map_err(Halt::Error)
                    })?;
                }
                Ok(None) => {}
                Err(e) => return Err(self.diverged(t, e)),
            }
        }
        Ok(())
    }

    /// Every member's minibatch of `batch` rows and the noise of its two samples, drawn from
    /// its own generator as its own learner draws them (the minibatch, then `eps_next`, then
    /// `eps_pi`), on the learner's device: host rows in one upload for all, or a device
    /// replay's gathers stacked with their noise in one upload.
    fn draw(&mut self, batch: usize) -> (StackedBatch, StackedNoise) {
        let dev = self.sessions[0].parts.learner_dev.clone();
        let n = batch * self.sessions[0].parts.action_space.flat_dim();
        let (mut drawn, mut noise) = (Vec::new(), Vec::new());
        for s in self.sessions.iter_mut() {
            drawn.push(s.parts.replay.draw(batch, &mut s.rng));
            noise.push([normal_values(&mut s.rng, n), normal_values(&mut s.rng, n)]);
        }
        let noise: Vec<[&[f32]; 2]> = noise.iter().map(|[a, b]| [&a[..], &b[..]]).collect();
        let host: Option<Vec<HostBatch>> = drawn
            .iter()
            .map(|d| match d {
                Drawn::Host(rows) => Some(rows.batch()),
                Drawn::Device(_) => None,
            })
            .collect();
        if let Some(host) = host {
            return StackedBatch::upload(&host, &noise, &dev);
        }
        let on_device: Vec<Batch> = drawn
            .into_iter()
            .map(|d| match d {
                Drawn::Device(b) => b,
                Drawn::Host(rows) => rows.batch().upload(&[], &dev).batch,
            })
            .collect();
        (
            StackedBatch::stack(&on_device),
            upload_noise(&noise, batch, &dev),
        )
    }

    /// The stack's divergence check, then every member's state cut out into its own learner
    /// (before an evaluation, a checkpoint or a stop).
    fn write_members(&mut self, t: usize) -> Result<(), Stopped> {
        if let Err(e) = self.stack.check() {
            return Err(self.diverged(t, e));
        }
        for (k, s) in self.sessions.iter_mut().enumerate() {
            let learner = continuous(s).expect("a stack holds continuous learners");
            self.stack.write_member(k, learner);
        }
        Ok(())
    }

    /// The halts of the members the stack's check found diverged at step `t`.
    fn diverged(&self, t: usize, e: BatchError) -> Stopped {
        let members = match &e {
            BatchError::Diverged { members, .. } => members.clone(),
            BatchError::Unstackable(_) => (0..self.sessions.len()).collect(),
        };
        let halts = members
            .into_iter()
            .map(|k| {
                let cause = anyhow!("{e} (member {k} of the stacked population is this run)");
                (
                    k,
                    Halt::Diverged {
                        step: t,
                        weights_finite: false,
                        cause,
                    },
                )
            })
            .collect();
        Stopped { step: t, halts }
    }
}
