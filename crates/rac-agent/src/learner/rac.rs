//! What the continuous and the discrete RAC learners share: the networks and their optimizers,
//! lambda, the update counter, and the shape of one update (Algorithm 1's inner loop):
//!
//! 1. the critic half (`L_Q = sum_i E[(Q_i(s, a) - y)^2]`, its gradients) and the actor half
//!    (`J_pi`, its gradients through constant critics) computed side by side on two threads
//!    ([`crate::learner::threads::side_by_side`]): both read the networks as they were before the update,
//!    as in SAC's reference implementation, so they are independent;
//! 2. only if both losses are finite: one Adam step of each network (again side by side), the
//!    target critics moved (Polyak, every `target_update_interval` updates), one step of a
//!    learned lambda.
//!
//! On a non-finite loss nothing is changed and the error names the loss. That is the default
//! order, `side-by-side`; `critic-first` ([`UpdateOrder`]) steps the critics before the actor
//! half reads them, as Stable-Baselines3 and CleanRL do (docs/design.md has both measured).

use crate::learner::agent::{Agent, Checkpointed, Learner, Policy};
use crate::learner::checkpoint::CheckpointError;
use crate::learner::config::{Placement, RacConfig, UpdateOrder};
use crate::learner::diagnostics::Diagnostics;
use crate::learner::guard::{non_finite, Check, Guard};
use crate::learner::halves::{take, Numbers};
pub(crate) use crate::learner::halves::{ActorHalf, CriticHalf};
use crate::learner::losses::Lambda;
use crate::learner::state::LearnerState;
use crate::learner::steps::{actor_step, critic_step, steps_side_by_side};
use crate::learner::temperature::{LambdaSetting, Temperature};
use crate::learner::threads::side_by_side;
pub use crate::learner::update::NonFinite;
use crate::learner::update::{finite, scalar, UpdateCounter, UpdateMetrics};
use crate::optim::adam::AdamConstants;
use crate::optim::optimizer::Optimizer;
use burn::module::Module;
use burn::tensor::{Device, Tensor};
use rac_core::SharedRegularizer;

/// A RAC learner: actor `A`, twin critics `C` and their target copy, in one training state.
pub struct Rac<A, C> {
    /// The networks, their optimizers, lambda and the update count ([`LearnerState`]).
    pub state: LearnerState<A, C>,
    /// The regularizer `phi`.
    pub reg: SharedRegularizer,
    /// Hyperparameters.
    pub config: RacConfig,
    /// Whether the next update measures its [`Diagnostics`] (cleared by that update).
    pub(crate) diagnose: bool,
    /// With [`Placement::Device`]: the periodic divergence check and the state that passed it.
    guard: Option<Guard<LearnerState<A, C>>>,
}

/// The [`Learner`] methods both learners answer from the state they share (the update count,
/// the diagnostics request, the guard's check), for their `impl Learner` blocks.
macro_rules! learner_state_methods {
    () => {
        fn updates(&self) -> u64 {
            self.state.updates.done
        }

        fn set_updates(&mut self, done: u64) {
            self.state.updates.done = done;
            self.reset_guard();
        }

        fn sync(&mut self) -> Result<(), crate::learner::update::NonFinite> {
            crate::learner::rac::Rac::sync(self)
        }

        fn request_diagnostics(&mut self) {
            self.diagnose = true;
        }
    };
}
pub(crate) use learner_state_methods;

impl<A, C> Checkpointed for Rac<A, C>
where
    A: Module + Sync,
    C: Module + Sync,
    Rac<A, C>: Policy + Learner + Send + 'static,
{
    fn save(&self, dir: &std::path::Path) -> Result<(), CheckpointError> {
        Rac::save(self, dir)
    }

    fn load(self: Box<Self>, dir: &std::path::Path) -> Result<Box<dyn Agent>, CheckpointError> {
        Ok(Box::new(Rac::load(*self, dir)?))
    }

    fn params_finite(&self) -> bool {
        Rac::params_finite(self)
    }
}

impl<A: Module + Sync, C: Module + Sync> Rac<A, C> {
    /// A learner from freshly built networks (the target critics start as a copy).
    pub(crate) fn assemble(
        actor: A,
        critic: C,
        reg: SharedRegularizer,
        lambda: LambdaSetting,
        config: RacConfig,
        device: &Device,
    ) -> Self {
        let adam = AdamConstants::new(config.adam_eps);
        let place = config.optimizer;
        let state = LearnerState {
            actor_opt: Optimizer::new(&actor, adam, place, device),
            critic_opt: Optimizer::new(&critic, adam, place, device),
            critic_target: critic.valid(),
            actor,
            critic,
            temperature: Temperature::with_placement(lambda, device, place),
            updates: UpdateCounter::default(),
        };
        let mut rac = Rac {
            state,
            reg,
            config,
            diagnose: false,
            guard: None,
        };
        rac.reset_guard();
        rac
    }

    /// With [`Placement::Device`]: a fresh guard whose last good state is the present one
    /// (after building, loading or setting the update count).
    pub(crate) fn reset_guard(&mut self) {
        self.guard = match self.config.optimizer {
            Placement::Host => None,
            Placement::Device => Some(Guard::new(self.config.sync_every, self.state.clone())),
        };
    }

    /// The device guard's check now ([`crate::learner::guard`]): reads the flags of the updates since
    /// the last check; on a failure puts the learner back to the last good state and names the
    /// loss. A no-op on the host path, which checks every update.
    pub fn sync(&mut self) -> Result<(), NonFinite> {
        let Some(mut guard) = self.guard.take() else {
            return Ok(());
        };
        let check = guard.check(|| self.state.clone());
        self.guard = Some(guard);
        match check {
            Check::Good => Ok(()),
            Check::Failed {
                last_good,
                undone,
                counts,
            } => {
                self.state = last_good;
                let what = if counts.first().is_some_and(|&c| c != 0.0) {
                    "the critic loss of an update since the last check"
                } else {
                    "the actor loss of an update since the last check"
                };
                Err(NonFinite {
                    what,
                    value: f64::NAN,
                    undone,
                })
            }
        }
    }

    /// One update from the two halves, in the configured [`UpdateOrder`] (see the module doc):
    /// `critic_half(critic, target, actor)` gives `L_Q`'s gradients, `actor_half(actor, critic)`
    /// `J_pi`'s. `lambda` is the one the halves used. After both network steps comes the lambda
    /// step ([`Self::lambda_step`]).
    ///
    /// On the host path ([`Placement::Host`]) the losses are read back and checked before any
    /// step. On the device path nothing is read back unless the update was asked to measure
    /// ([`crate::learner::agent::Learner::request_diagnostics`]), which also runs the guard's check, as
    /// does every `sync_every`-th update ([`Self::sync`]).
    pub(crate) fn update_with<FC, FA>(
        &mut self,
        lambda: &Lambda,
        critic_half: FC,
        actor_half: FA,
    ) -> Result<UpdateMetrics, NonFinite>
    where
        FC: FnOnce(&C, &C, &A) -> CriticHalf + Send,
        FA: FnOnce(&A, &C) -> ActorHalf + Send,
    {
        let diagnose = std::mem::take(&mut self.diagnose);
        let (c, a, read) = match self.config.update_order {
            UpdateOrder::SideBySide => self.side_by_side(lambda, critic_half, actor_half)?,
            UpdateOrder::CriticFirst => self.critic_first(lambda, critic_half, actor_half)?,
        };
        let read = self.lambda_step(&c, &a, lambda, read, diagnose)?;
        Ok(match read {
            Some(n) => n.metrics(c.diag.merge(a.diag).merge(Diagnostics {
                h_phi: diagnose.then_some(n.h_phi),
                ..Diagnostics::default()
            })),
            None => UpdateMetrics::unmeasured(),
        })
    }

    /// The Polyak rate for this update: `tau` every `target_update_interval`-th update, else
    /// none (counts the update).
    fn tick_tau(&mut self) -> Option<f64> {
        let (tau, interval) = (self.config.tau, self.config.target_update_interval);
        self.state.updates.tick(interval).then_some(tau)
    }

    /// `side-by-side`: both halves on the networks before the update, on two threads; on the host
    /// path both losses read and checked; then both Adam steps (and Polyak), again side by side.
    fn side_by_side<FC, FA>(
        &mut self,
        lambda: &Lambda,
        critic_half: FC,
        actor_half: FA,
    ) -> Result<(CriticHalf, ActorHalf, Option<Numbers>), NonFinite>
    where
        FC: FnOnce(&C, &C, &A) -> CriticHalf + Send,
        FA: FnOnce(&A, &C) -> ActorHalf + Send,
    {
        let (critic, critic_target, actor) = (
            &self.state.critic,
            &self.state.critic_target,
            &self.state.actor,
        );
        let (mut c, mut a) = side_by_side(
            || critic_half(critic, critic_target, actor),
            || actor_half(actor, critic),
        );
        let read = self.guard.is_none().then(|| Numbers::read(&c, &a, lambda));
        if let Some(n) = &read {
            n.check()?;
        }
        let tau = self.tick_tau();
        let (critic_grads, actor_grads) = (take(&mut c.grads), take(&mut a.grads));
        steps_side_by_side(
            (
                &mut self.state.actor,
                &mut self.state.actor_opt,
                actor_grads,
            ),
            (
                &mut self.state.critic,
                &mut self.state.critic_target,
                &mut self.state.critic_opt,
                critic_grads,
            ),
            self.config.lr,
            tau,
        );
        Ok((c, a, read))
    }

    /// `critic-first`: the critic half, its check (host path) and its Adam step (and Polyak),
    /// then the actor half on the stepped critics, its check and its step.
    fn critic_first<FC, FA>(
        &mut self,
        lambda: &Lambda,
        critic_half: FC,
        actor_half: FA,
    ) -> Result<(CriticHalf, ActorHalf, Option<Numbers>), NonFinite>
    where
        FC: FnOnce(&C, &C, &A) -> CriticHalf,
        FA: FnOnce(&A, &C) -> ActorHalf,
    {
        let (lr, host) = (self.config.lr, self.guard.is_none());
        let mut c = critic_half(
            &self.state.critic,
            &self.state.critic_target,
            &self.state.actor,
        );
        if host {
            finite("critic loss", scalar(c.loss.clone()))?;
        }
        let tau = self.tick_tau();
        let grads = take(&mut c.grads);
        let (critic, target) = (&mut self.state.critic, &mut self.state.critic_target);
        critic_step(critic, target, &mut self.state.critic_opt, grads, lr, tau);
        let mut a = actor_half(&self.state.actor, &self.state.critic);
        let read = host.then(|| Numbers::read(&c, &a, lambda));
        if let Some(n) = &read {
            n.check()?;
        }
        let grads = take(&mut a.grads);
        actor_step(&mut self.state.actor, &mut self.state.actor_opt, grads, lr);
        Ok((c, a, read))
    }

    /// The lambda step on `J(lambda) = lambda (H_phi - target)` ([`crate::learner::temperature`]) after
    /// both network steps. On the device path it first records this update's finiteness flags
    /// with the guard and, when measuring or due, runs the guard's check; returns the numbers
    /// read (the host path's `read`, or the device path's when measuring).
    fn lambda_step(
        &mut self,
        c: &CriticHalf,
        a: &ActorHalf,
        lambda: &Lambda,
        read: Option<Numbers>,
        diagnose: bool,
    ) -> Result<Option<Numbers>, NonFinite> {
        let lr = self.config.lr;
        let Some(guard) = self.guard.as_mut().filter(|_| read.is_none()) else {
            self.state.temperature.update_tensor(a.h_phi.clone(), lr);
            return Ok(read);
        };
        guard.record(Tensor::cat(
            vec![non_finite(c.loss.clone()), non_finite(a.loss.clone())],
            0,
        ));
        self.state.temperature.update_tensor(a.h_phi.clone(), lr);
        let read = diagnose.then(|| Numbers::read(c, a, lambda));
        if diagnose || self.guard.as_ref().is_some_and(Guard::due) {
            self.sync()?;
        }
        Ok(read)
    }

    /// True if the actor, the critics and the target critics hold only finite parameters.
    pub fn params_finite(&self) -> bool {
        use crate::nets::finite_params::all_finite;
        all_finite(&self.state.actor)
            && all_finite(&self.state.critic)
            && all_finite(&self.state.critic_target)
    }

    /// Writes the training state into `dir` ([`LearnerState::save`]).
    pub fn save(
        &self,
        dir: &std::path::Path,
    ) -> Result<(), crate::learner::checkpoint::CheckpointError> {
        self.state.save(dir)
    }

    /// Loads what [`Self::save`] wrote (the learner must have the same architecture).
    pub fn load(
        mut self,
        dir: &std::path::Path,
    ) -> Result<Self, crate::learner::checkpoint::CheckpointError> {
        self.state = self.state.load(dir)?;
        // The loaded state is the device guard's last good one (it was checked before saving).
        self.reset_guard();
        Ok(self)
    }
}
