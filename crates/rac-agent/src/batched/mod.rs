//! K continuous RAC learners in one batched update: a population's members (seeds, lambdas,
//! regularizers) whose networks are stacked ([`networks`]), so that every matmul of an update
//! serves all K members at once. On a GPU that is one kernel launch for K members instead of
//! K; on the CPU backend K separate learners on threads are faster (docs/benchmarks.md), which
//! is why `rac-train`'s populations keep separate learners by default and train a stack only
//! with `--stacked` (its loop: rac-train's `train::session::stacked`).
//!
//! One update is Algorithm 1's inner step for every member `k` on its own minibatch:
//! - the critic target `y_k = r + gamma (1 - d) (min_i Qbar_i^k(s', a') + lambda_k phi_k(pi_k(a'|s')))`
//!   with `a' ~ pi_k(.|s')` (eq. (9)), and `L_Q^k = E[(Q_1^k - y_k)^2] + E[(Q_2^k - y_k)^2]`;
//! - the policy loss `J_pi^k = E[-lambda_k phi_k(pi_k(a|s)) - min_i Q_i^k(s, a)]` (eq. (10));
//! - one Adam step of each member's networks on the gradients of `sum_k L_Q^k` and
//!   `sum_k J_pi^k` (member `k`'s parameters enter only member `k`'s loss, so each gets its own
//!   gradient), then Polyak `theta_bar <- tau theta + (1 - tau) theta_bar`.
//!
//! Adam and Polyak are elementwise, so stacked moments are the members' own moments. Both halves
//! read the networks as they were before the update (the learners' default `side-by-side`
//! order). Nothing is read back inside an update: each member's two losses set a flag on the
//! device, read every `sync_every` updates by the divergence guard of [`crate::learner::guard`], which on
//! a failure puts the whole population back to its last good state and names the members that
//! failed. lambda is fixed per member (the paper's setting).

pub mod batch;
pub mod networks;
pub mod phi;

pub use self::batch::StackedBatch;

use self::networks::{StackedActor, StackedTwinQ};
use self::phi::MemberPhis;
use crate::continuous::actor::TanhGaussianActor;
use crate::continuous::critic::TwinQ;
use crate::continuous::ContinuousRac;
use crate::learner::config::{RacConfig, UpdateOrder};
use crate::learner::guard::{non_finite, Check, Guard};
use crate::learner::losses::{discount, policy_loss, soft_target, twin_critic_loss};
use crate::learner::state::LearnerState;
use crate::learner::steps::steps_side_by_side;
use crate::learner::threads::side_by_side;
use crate::learner::update::values;
use crate::optim::adam::AdamConstants;
use crate::optim::optimizer::Optimizer;
use burn::module::Module;
use burn::optim::GradientsParams;
use burn::tensor::Tensor;
use rac_core::DensityPhi;

/// Why learners cannot be stacked, or why a stacked update failed.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum BatchError {
    /// The learners differ in a way one stack cannot hold; the text says how.
    Unstackable(String),
    /// Members' losses were not finite since the last check: the population went back to its
    /// state then, `undone` updates ago.
    Diverged {
        /// The members (indices into the stack) whose critic or policy loss was not finite.
        members: Vec<usize>,
        /// Updates undone.
        undone: u64,
    },
}

impl std::fmt::Display for BatchError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            BatchError::Unstackable(why) => write!(f, "cannot stack these learners: {why}"),
            BatchError::Diverged { members, undone } => write!(
                f,
                "members {members:?} had a non-finite loss since the last check; the population went back {undone} updates"
            ),
        }
    }
}

impl std::error::Error for BatchError {}

/// What one stacked update measured, per member (index `k` is member `k`), when asked for
/// ([`StackedRac::request_metrics`]): the numbers a single learner's `UpdateMetrics` reports.
#[derive(Debug, Clone, PartialEq)]
pub struct StackedMetrics {
    /// `L_Q^k`.
    pub critic_loss: Vec<f64>,
    /// `J_pi^k`.
    pub actor_loss: Vec<f64>,
    /// The batch's mean Q, `(E[Q_1] + E[Q_2]) / 2`.
    pub q_mean: Vec<f64>,
}

/// Everything an update changes, what the guard keeps and puts back: a learner's training state
/// with stacked networks and no temperature (the members' fixed lambdas are in [`MemberPhis`]).
type State = LearnerState<StackedActor, StackedTwinQ, ()>;

/// K continuous RAC learners updated as one (see the module doc).
pub struct StackedRac {
    state: State,
    phis: MemberPhis,
    config: RacConfig,
    guard: Guard<State>,
    /// Whether the next update reads its [`StackedMetrics`] back (cleared by that update).
    report: bool,
}

fn unstackable<T>(why: String) -> Result<T, BatchError> {
    Err(BatchError::Unstackable(why))
}

impl StackedRac {
    /// The population of `members`, learners with the same [`RacConfig`], shapes, update count
    /// and a fixed lambda each; their regularizers and lambdas may differ. Member `k` of the
    /// stack starts from exactly `members[k]`'s training state: its networks, target critics
    /// and Adam moments (a resumed population stacks the learners its checkpoints hold).
    pub fn stack(members: &[&ContinuousRac]) -> Result<Self, BatchError> {
        let Some(first) = members.first() else {
            return unstackable("a population has at least one member".into());
        };
        let first_layer = |m: &ContinuousRac| m.state.actor.net().layers()[0].weight.dims();
        let mut lambdas = Vec::with_capacity(members.len());
        for (k, m) in members.iter().enumerate() {
            if m.config != first.config {
                return unstackable(format!("member {k}'s settings differ from member 0's"));
            }
            if first_layer(m) != first_layer(first)
                || m.state.actor.act_dim() != first.state.actor.act_dim()
            {
                return unstackable(format!(
                    "member {k}'s networks differ in shape from member 0's"
                ));
            }
            if m.state.updates.done != first.state.updates.done {
                return unstackable(format!(
                    "member {k} has done {} updates and member 0 {}: a stack's members stand at one update",
                    m.state.updates.done, first.state.updates.done
                ));
            }
            if m.state.temperature.target().is_some() {
                return unstackable(format!(
                    "member {k} learns lambda: a population stack takes fixed lambdas"
                ));
            }
            lambdas.push(m.state.temperature.value());
        }
        if first.config.update_order != UpdateOrder::SideBySide {
            return unstackable(
                "a population stack updates side by side (the default order)".into(),
            );
        }
        let device = first.state.actor.net().layers()[0].weight.val().device();
        let config = first.config.clone();
        let phis = members
            .iter()
            .map(|m| DensityPhi::new(m.reg.clone(), config.density_extension))
            .collect();
        let actors: Vec<&TanhGaussianActor> = members.iter().map(|m| &m.state.actor).collect();
        let critics: Vec<&TwinQ> = members.iter().map(|m| &m.state.critic).collect();
        let targets: Vec<&TwinQ> = members.iter().map(|m| &m.state.critic_target).collect();
        let actor = StackedActor::stack(&actors);
        let critic = StackedTwinQ::stack(&critics);
        let adam = AdamConstants::new(config.adam_eps);
        let place = config.optimizer;
        let opts = |f: fn(&ContinuousRac) -> &Optimizer| members.iter().map(|m| f(m)).collect();
        let (actor_opts, critic_opts): (Vec<&Optimizer>, Vec<&Optimizer>) =
            (opts(|m| &m.state.actor_opt), opts(|m| &m.state.critic_opt));
        let (Some(actor_opt), Some(critic_opt)) = (
            Optimizer::stack(&actor, &actor_opts, adam, place, &device),
            Optimizer::stack(&critic, &critic_opts, adam, place, &device),
        ) else {
            return unstackable("the members' optimizers stand at different steps".into());
        };
        let state = State {
            actor_opt,
            critic_opt,
            critic_target: StackedTwinQ::stack(&targets),
            actor,
            critic,
            temperature: (),
            updates: first.state.updates,
        };
        Ok(StackedRac {
            guard: Guard::new(config.sync_every, state.clone()),
            phis: MemberPhis::new(phis, &lambdas, &device),
            state,
            config,
            report: false,
        })
    }

    /// Members in the stack.
    pub fn members(&self) -> usize {
        self.state.actor.member_count()
    }

    /// Distinct regularizers among the members (the `phi` evaluations per loss).
    pub fn regularizer_groups(&self) -> usize {
        self.phis.groups()
    }

    /// Updates done.
    pub fn updates(&self) -> u64 {
        self.state.updates.done
    }

    /// The stacked actors (for acting: [`StackedActor::deterministic`] on `[K, rows, obs]`).
    pub fn actor(&self) -> &StackedActor {
        &self.state.actor
    }

    /// Member `k`'s actor, critics and target critics (copies).
    pub fn member(&self, k: usize) -> (TanhGaussianActor, TwinQ, TwinQ) {
        let s = &self.state;
        (
            s.actor.member(k),
            s.critic.member(k),
            s.critic_target.member(k),
        )
    }

    /// Writes member `k`'s training state (networks, target critics, Adam moments, update
    /// count) into `learner`, the learner it was stacked from (or one like it): afterwards that
    /// learner acts, evaluates and saves a checkpoint as member `k` stands, the checkpoint of a
    /// separate learner.
    pub fn write_member(&self, k: usize, learner: &mut ContinuousRac) {
        let (actor, critic, critic_target) = self.member(k);
        let (count, adam, place) = (
            self.members(),
            AdamConstants::new(self.config.adam_eps),
            self.config.optimizer,
        );
        let device = actor.net().layers()[0].weight.val().device();
        let s = &mut learner.state;
        s.actor_opt = self
            .state
            .actor_opt
            .member(k, count, &actor, adam, place, &device);
        s.critic_opt = self
            .state
            .critic_opt
            .member(k, count, &critic, adam, place, &device);
        (s.actor, s.critic, s.critic_target) = (actor, critic, critic_target);
        s.updates = self.state.updates;
        learner.reset_guard();
    }

    /// Exploration actions of every member, one observation each: `obs` `[K, 1, obs_dim]` and
    /// the standard-normal `eps` `[K, 1, act_dim]` (member `k`'s slice is what its own
    /// learner's exploring `act` draws), on the plain device; returns `tanh(mu + sigma eps)`,
    /// `[K * act_dim]` on the host, member by member.
    pub fn explore(&self, obs: Tensor<3>, eps: Tensor<3>) -> Vec<f64> {
        values(self.state.actor.valid().sample_with(obs, eps).action)
    }

    /// The next update reads its per-member losses and mean Q back ([`StackedMetrics`]).
    pub fn request_metrics(&mut self) {
        self.report = true;
    }

    /// One update of every member (see the module doc), with the standard-normal noise of the
    /// two reparameterized samples given, `[K, batch, act_dim]` each on the plain device:
    /// `eps_next` for `a' ~ pi(.|s')`, `eps_pi` for `a ~ pi(.|s)` (member `k`'s slice is what
    /// its own learner's `update_with_noise` would take). Nothing is read back, except every
    /// `sync_every`-th update, whose check may find members that diverged, and the metrics of
    /// an update they were asked for on ([`Self::request_metrics`]), returned.
    pub fn update_with_noise(
        &mut self,
        batch: &StackedBatch,
        eps_next: Tensor<3>,
        eps_pi: Tensor<3>,
    ) -> Result<Option<StackedMetrics>, BatchError> {
        let (gamma, lr, phis) = (self.config.gamma, self.config.lr, &self.phis);
        let [k, b] = batch.reward.dims();
        // The critic half, eq. (9), for every member.
        let critic_half = |critic: &StackedTwinQ, target: &StackedTwinQ, actor: &StackedActor| {
            let next_obs = batch.next_obs.clone().inner();
            let next = actor.valid().sample_with(next_obs.clone(), eps_next);
            let terminated = batch.terminated.clone().inner().reshape([(k * b) as i32]);
            let disc = discount(terminated, gamma).reshape([k, b]);
            // y = r + gamma (1 - d) (min_i Qbar_i(s', a') + lambda phi(pi(a'|s'))).
            let soft = target.min_q(next_obs, next.action) + phis.lambda_phi(next.log_prob);
            let y = soft_target(batch.reward.clone().inner(), disc, soft).autodiff();
            // L_Q^k = E[(Q_1 - y)^2] + E[(Q_2 - y)^2], per member.
            let (q1, q2) = critic.forward(batch.obs.clone(), batch.action.clone());
            let q_mean = (q1.clone().inner() + q2.clone().inner())
                .mean_dim(1)
                .mul_scalar(0.5)
                .reshape([k]);
            let per = twin_critic_loss(q1, q2, y, |t| t.mean_dim(1)).reshape([k]);
            let grads = GradientsParams::from_grads(per.clone().sum().backward(), critic);
            (grads, per.inner(), q_mean)
        };
        // The actor half, eq. (10), for every member, through constant critics.
        let actor_half = |actor: &StackedActor, critic: &StackedTwinQ| {
            let sample = actor.sample_with(batch.obs.clone(), eps_pi.autodiff());
            let q_min = critic
                .valid()
                .min_q(batch.obs.clone().inner(), sample.action);
            // J_pi^k = E[-lambda phi(pi(a|s)) - min_i Q_i(s, a)], per member.
            let neg_bonus = phis.lambda_phi(sample.log_prob).neg();
            let per = policy_loss(neg_bonus, q_min, |t| t.mean_dim(1)).reshape([k]);
            let grads = GradientsParams::from_grads(per.clone().sum().backward(), actor);
            (grads, per.inner())
        };
        let s = &mut self.state;
        let ((critic_grads, loss_q, q_mean), (actor_grads, loss_pi)) = side_by_side(
            || critic_half(&s.critic, &s.critic_target, &s.actor),
            || actor_half(&s.actor, &s.critic),
        );
        let tau = s
            .updates
            .tick(self.config.target_update_interval)
            .then_some(self.config.tau);
        steps_side_by_side(
            (&mut s.actor, &mut s.actor_opt, actor_grads),
            (
                &mut s.critic,
                &mut s.critic_target,
                &mut s.critic_opt,
                critic_grads,
            ),
            lr,
            tau,
        );
        let metrics = std::mem::take(&mut self.report).then(|| StackedMetrics {
            critic_loss: values(loss_q.clone()),
            actor_loss: values(loss_pi.clone()),
            q_mean: values(q_mean),
        });
        // Flags: entry k for member k's critic loss, entry K + k for its policy loss.
        self.guard.record(Tensor::cat(
            vec![non_finite(loss_q), non_finite(loss_pi)],
            0,
        ));
        if self.guard.due() {
            self.check()?;
        }
        Ok(metrics)
    }

    /// The guard's check now (one read of the flags): all finite since the last check, or the
    /// population back at its state then and the members that failed.
    pub fn check(&mut self) -> Result<(), BatchError> {
        let state = &self.state;
        match self.guard.check(|| state.clone()) {
            Check::Good => Ok(()),
            Check::Failed {
                last_good,
                undone,
                counts,
            } => {
                self.state = last_good;
                let k = self.members();
                let members = (0..k)
                    .filter(|&i| counts[i] != 0.0 || counts[k + i] != 0.0)
                    .collect();
                Err(BatchError::Diverged { members, undone })
            }
        }
    }
}
