//! The interface a training loop drives, whatever the action space, as three narrow traits:
//! [`Policy`] (acting), [`Learner`] (learning) and [`Checkpointed`] (saving and loading), and
//! [`Agent`], all three, which every type with the three has. The continuous and the discrete
//! learner implement them. The loop hands an agent host data (an observation, a row-major
//! minibatch) and its random generator, and the agent builds its tensors, so that every random
//! number of a run comes from the loop's generator. Actions are rac-envs' [`Action`], the one
//! action type from the env to the replay buffer.

use crate::learner::checkpoint::CheckpointError;
use crate::learner::update::{Batch, NonFinite, UpdateMetrics};
use burn::tensor::{Device, Tensor};
use rand::{Rng, RngCore};
use rand_distr::StandardNormal;
use std::path::Path;

/// How to act: sample the policy (training) or take its mode (evaluation).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mode {
    /// A sample of the policy.
    Explore,
    /// The deterministic action: `tanh(mean)`, or the most probable action.
    Greedy,
}

pub use rac_envs::Action;

/// A minibatch as the replay buffer draws it on the host, owned: the row format the learner
/// reads ([`HostRows::batch`] lends it as a [`HostBatch`]), filled by the buffer. The device
/// form is [`Batch::from_packed`]'s `s | a | r | s' | d` rows.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct HostRows {
    /// Observations `s`, `[batch * obs_dim]`.
    pub obs: Vec<f32>,
    /// Actions `a`, `[batch * act_dim]` (the index, as a float, for discrete actions).
    pub action: Vec<f32>,
    /// Rewards `r`, `[batch]`.
    pub reward: Vec<f32>,
    /// Next observations `s'`, `[batch * obs_dim]`.
    pub next_obs: Vec<f32>,
    /// 1 for a terminal transition, else 0, `[batch]`.
    pub terminated: Vec<f32>,
}

impl HostRows {
    /// Room for `batch` rows of these sizes.
    pub fn with_capacity(batch: usize, obs_dim: usize, act_dim: usize) -> Self {
        HostRows {
            obs: Vec::with_capacity(batch * obs_dim),
            action: Vec::with_capacity(batch * act_dim),
            reward: Vec::with_capacity(batch),
            next_obs: Vec::with_capacity(batch * obs_dim),
            terminated: Vec::with_capacity(batch),
        }
    }

    /// The rows as the learner takes them.
    pub fn batch(&self) -> HostBatch<'_> {
        HostBatch {
            obs: &self.obs,
            action: &self.action,
            reward: &self.reward,
            next_obs: &self.next_obs,
            terminated: &self.terminated,
        }
    }
}

/// A minibatch as the replay buffer samples it: row-major `f32`, `batch` rows each. `action`
/// holds `dim(A)` values per row (the index, as a float, for discrete actions); `terminated`
/// is 1 for a terminal transition (no bootstrap), 0 otherwise, time-limit truncations included.
#[derive(Debug, Clone, Copy)]
pub struct HostBatch<'a> {
    /// Observations `s`, `[batch * obs_dim]`.
    pub obs: &'a [f32],
    /// Actions `a`, `[batch * act_dim]`.
    pub action: &'a [f32],
    /// Rewards `r`, `[batch]`.
    pub reward: &'a [f32],
    /// Next observations `s'`, `[batch * obs_dim]`.
    pub next_obs: &'a [f32],
    /// 1 for a terminal transition, else 0, `[batch]`.
    pub terminated: &'a [f32],
}

impl HostBatch<'_> {
    /// Rows in the batch.
    pub fn len(&self) -> usize {
        self.reward.len()
    }

    /// True for a batch of no rows.
    pub fn is_empty(&self) -> bool {
        self.reward.is_empty()
    }

    /// The batch and `extra` (the update's noise, row-major `[batch, cols]` each) on `dev` in
    /// one transfer: their values concatenated on the host, uploaded once, and cut on the device
    /// into contiguous views, so that on a GPU an update's inputs cost one copy and not one per
    /// field. `action` keeps `dim(A)` columns (the index, as a float, for discrete actions).
    pub fn upload(&self, extra: &[&[f32]], dev: &Device) -> Uploaded {
        let fields = [
            self.obs,
            self.action,
            self.reward,
            self.next_obs,
            self.terminated,
        ];
        let parts: Vec<&[f32]> = fields.iter().chain(extra).copied().collect();
        let mut tensors = upload_cut(&parts, self.len(), dev);
        let extra = tensors.split_off(fields.len());
        let mut it = tensors.into_iter();
        let mut next = || it.next().expect("five fields");
        let b = self.len();
        let (obs, action) = (next(), next());
        let reward = next().reshape([b as i32]);
        let (next_obs, terminated) = (next(), next().reshape([b as i32]));
        Uploaded {
            batch: Batch {
                obs,
                action,
                reward,
                next_obs,
                terminated,
            },
            extra,
        }
    }
}

/// The minibatch of one update, wherever the replay buffer keeps it.
#[derive(Debug, Clone, Copy)]
pub enum Minibatch<'a> {
    /// Rows sampled on the host: uploaded with the update's noise in one transfer
    /// ([`HostBatch::upload`]).
    Host(HostBatch<'a>),
    /// Rows already on the learner's autodiff device (a device-resident replay buffer's
    /// gather): only the noise is uploaded, in one transfer (none where there is no noise).
    Device(&'a Batch),
}

impl<'a> From<HostBatch<'a>> for Minibatch<'a> {
    fn from(batch: HostBatch<'a>) -> Self {
        Minibatch::Host(batch)
    }
}

impl<'a> From<&'a Batch> for Minibatch<'a> {
    fn from(batch: &'a Batch) -> Self {
        Minibatch::Device(batch)
    }
}

impl Minibatch<'_> {
    /// Rows in the batch.
    pub fn len(&self) -> usize {
        match self {
            Minibatch::Host(b) => b.len(),
            Minibatch::Device(b) => b.reward.dims()[0],
        }
    }

    /// True for a batch of no rows.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The batch and `extra` (row-major `[batch, cols]` each) on `dev`: a host batch with its
    /// extras in one transfer ([`HostBatch::upload`]); a device batch as it is, its extras in one
    /// transfer of their own (none for no extras).
    pub fn on_device(&self, extra: &[&[f32]], dev: &Device) -> Uploaded {
        match self {
            Minibatch::Host(b) => b.upload(extra, dev),
            Minibatch::Device(b) => Uploaded {
                batch: (*b).clone(),
                extra: upload_cut(extra, self.len(), dev),
            },
        }
    }
}

/// `parts` (row-major `[rows, cols]` each) uploaded to `dev` in one transfer and cut there into
/// one `[rows, cols]` view each; no transfer for no parts.
fn upload_cut(parts: &[&[f32]], rows: usize, dev: &Device) -> Vec<Tensor<2>> {
    if parts.is_empty() {
        return Vec::new();
    }
    let whole = crate::learner::update::upload(&parts.concat(), dev);
    let mut start = 0;
    parts
        .iter()
        .map(|values| {
            let cols = values.len() / rows.max(1);
            let t = whole.clone().narrow(0, start, values.len());
            start += values.len();
            t.reshape([rows as i32, cols as i32])
        })
        .collect()
}

/// A [`HostBatch`] on a device ([`HostBatch::upload`]): views of one uploaded tensor.
#[derive(Debug, Clone)]
pub struct Uploaded {
    /// The minibatch (`action` with `dim(A)` columns, indices as floats for discrete actions).
    pub batch: Batch,
    /// The `extra` values, `[batch, cols]` each, in the order given.
    pub extra: Vec<Tensor<2>>,
}

/// `n` standard-normal `f32` draws from `rng`, in order (so the same generator state gives
/// the same noise on every backend).
pub fn normal_values(rng: &mut dyn RngCore, n: usize) -> Vec<f32> {
    (0..n)
        .map(|_| rng.sample::<f32, _>(StandardNormal))
        .collect()
}

/// A `[rows, cols]` tensor of standard-normal `f32` noise drawn from `rng` on `dev` (row-major,
/// so the same generator state gives the same noise on every backend).
pub fn normal(rng: &mut dyn RngCore, rows: usize, cols: usize, dev: &Device) -> Tensor<2> {
    let v = normal_values(rng, rows * cols);
    crate::learner::update::upload(&v, dev).reshape([rows as i32, cols as i32])
}

/// One observation as a `[1, len]` tensor on `dev`.
pub fn obs_row(obs: &[f64], dev: &Device) -> Tensor<2> {
    obs_rows(&f32_row(obs), 1, dev)
}

/// `rows` observations (`[rows * obs_dim]`, row-major) as a `[rows, obs_dim]` tensor on `dev`.
pub fn obs_rows(obs: &[f32], rows: usize, dev: &Device) -> Tensor<2> {
    let cols = obs.len() / rows.max(1);
    crate::learner::update::upload(obs, dev).reshape([rows as i32, cols as i32])
}

/// An observation as the networks read it, `f32`.
pub fn f32_row(obs: &[f64]) -> Vec<f32> {
    obs.iter().map(|&x| x as f32).collect()
}

/// Acting: the policy `pi` as the loop samples it (training) and evaluates it (greedy).
pub trait Policy {
    /// The action for one observation, computed on the plain (non-autodiff) device `dev`, every
    /// random number (Gaussian noise, a categorical draw) from `rng`: a vector in
    /// `[-1, 1]^dim(A)` or an action index. Non-finite action probabilities are an error (a
    /// divergence, not action 0).
    fn act(
        &self,
        obs: &[f64],
        mode: Mode,
        dev: &Device,
        rng: &mut dyn RngCore,
    ) -> Result<Action, NonFinite>;

    /// The greedy action (`tanh(mean)`, or the most probable action) of each of the `rows`
    /// observations in `obs` (`[rows * obs_dim]`, row-major), in one forward pass on the plain
    /// device `dev`; nothing is drawn. `act(obs, Mode::Greedy, ..)` is this for one row. A batch
    /// of rows gives each row the action it gets alone up to the matmul's summation order: the
    /// same bits for layers up to 256 wide, last-bit differences measured on 1024-wide ones
    /// (docs/design.md). Non-finite action probabilities are an error.
    fn greedy(&self, obs: &[f32], rows: usize, dev: &Device) -> Result<Vec<Action>, NonFinite>;
}

/// Learning: the update and what the loop schedules around it.
pub trait Learner {
    /// One update (Algorithm 1's inner loop) from `batch` (host rows, or rows already on `dev`),
    /// built on the learner's autodiff device `dev`, its noise drawn from `rng`. On a non-finite
    /// loss nothing changes.
    fn update(
        &mut self,
        batch: Minibatch<'_>,
        dev: &Device,
        rng: &mut dyn RngCore,
    ) -> Result<UpdateMetrics, NonFinite>;

    /// Gradient steps done so far.
    fn updates(&self) -> u64;

    /// Restores the gradient-step count (resume).
    fn set_updates(&mut self, done: u64);

    /// Asks the next [`Learner::update`] to measure its diagnostics
    /// ([`crate::learner::diagnostics::Diagnostics`], in [`UpdateMetrics::diagnostics`]); the
    /// update itself is unchanged.
    fn request_diagnostics(&mut self);

    /// The divergence check of the device-resident update now (`crate::learner::guard`): an
    /// error if an update since the last check had a non-finite loss, the learner then back at
    /// its last good state ([`NonFinite::undone`] says how many updates that undid). Always `Ok`
    /// on the host path, which checks every update. The loop calls it before each checkpoint.
    fn sync(&mut self) -> Result<(), NonFinite>;

    /// `min_i Q_i(s, a)` for each row of `obs` (`[rows * obs_dim]`, row-major) and `actions`
    /// (`[rows * act_dim]`; the index as a float for discrete actions), through the critics on
    /// the plain device `dev`. The evaluation compares it with Monte Carlo returns.
    fn q_values(&self, obs: &[f32], actions: &[f32], dev: &Device) -> Vec<f64>;
}

/// Saving: the learner's training state in a checkpoint directory.
pub trait Checkpointed {
    /// Writes the learner's state (networks, targets, optimizers, lambda) into `dir`.
    fn save(&self, dir: &Path) -> Result<(), CheckpointError>;

    /// Loads what [`Checkpointed::save`] wrote into this learner (built with the same shapes).
    fn load(self: Box<Self>, dir: &Path) -> Result<Box<dyn Agent>, CheckpointError>;

    /// True if every network parameter is finite (a loaded checkpoint is checked with it).
    fn params_finite(&self) -> bool;
}

/// A RAC learner as the training loop sees it: a [`Policy`], a [`Learner`] and
/// [`Checkpointed`]. Every type with the three is one.
pub trait Agent: Policy + Learner + Checkpointed + Send {
    /// This learner as its own type, where the caller knows it: a stacked population
    /// (`crate::batched`) takes its members' continuous learners into one stack and writes
    /// each member's state back into its learner.
    fn as_any_mut(&mut self) -> &mut dyn std::any::Any;
}

impl<T: Policy + Learner + Checkpointed + Send + 'static> Agent for T {
    fn as_any_mut(&mut self) -> &mut dyn std::any::Any {
        self
    }
}
