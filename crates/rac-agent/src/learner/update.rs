//! What both learners' updates share: the minibatch, the update counter that schedules the target
//! critics, the metrics an update reports and the error of a non-finite one.

use burn::tensor::Tensor;
use serde::Serialize;

/// Counts updates and says when the target critics are due (every `interval` updates).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct UpdateCounter {
    /// Updates done so far.
    pub done: u64,
}

impl UpdateCounter {
    /// Counts one update; true if the target update is due after it.
    pub fn tick(&mut self, interval: u64) -> bool {
        self.done += 1;
        self.done.is_multiple_of(interval.max(1))
    }
}

/// A minibatch on the learner's (autodiff) device. `terminated` is 1 for a terminal transition
/// (no bootstrap) and 0 otherwise, including time-limit truncations.
#[derive(Debug, Clone)]
pub struct Batch {
    /// Observations `s`, `[batch, obs_dim]`.
    pub obs: Tensor<2>,
    /// Actions `a`, `[batch, act_dim]`.
    pub action: Tensor<2>,
    /// Rewards `r`, `[batch]`.
    pub reward: Tensor<1>,
    /// Next observations `s'`, `[batch, obs_dim]`.
    pub next_obs: Tensor<2>,
    /// 1 for a terminal transition, else 0, `[batch]`.
    pub terminated: Tensor<1>,
}

impl Batch {
    /// The batch of packed rows `[batch, 2 obs_dim + act_dim + 2]`, each row laid out as
    /// `s | a | r | s' | d` (a device-resident replay buffer's gather), cut into its fields.
    pub fn from_packed(rows: Tensor<2>, obs_dim: usize, act_dim: usize) -> Self {
        let [b, width] = rows.dims();
        assert_eq!(width, packed_width(obs_dim, act_dim), "packed row width");
        let (o, a) = (obs_dim, act_dim);
        let column = |start: usize| rows.clone().narrow(1, start, 1).reshape([b as i32]);
        Batch {
            obs: rows.clone().narrow(1, 0, o),
            action: rows.clone().narrow(1, o, a),
            reward: column(o + a),
            next_obs: rows.clone().narrow(1, o + a + 1, o),
            terminated: column(2 * o + a + 1),
        }
    }
}

/// The values of one packed transition ([`Batch::from_packed`]): `2 obs_dim + act_dim + 2`.
pub fn packed_width(obs_dim: usize, act_dim: usize) -> usize {
    2 * obs_dim + act_dim + 2
}

/// What one update measured.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct UpdateMetrics {
    /// The twin-critic loss `L_Q`.
    pub critic_loss: f64,
    /// The policy loss `J_pi`.
    pub actor_loss: f64,
    /// Mean of `(Q_1 + Q_2) / 2` on the batch.
    pub q_mean: f64,
    /// Lambda used in this update.
    pub lambda: f64,
    /// Discrete actions: the fraction of zero-probability actions on the batch (the sparsity
    /// of the policy); `None` for continuous actions.
    pub sparsity: Option<f64>,
    /// The diagnostics of this update: measured only when they were asked for
    /// ([`crate::learner::agent::Learner::request_diagnostics`]), otherwise all `None`.
    pub diagnostics: crate::learner::diagnostics::Diagnostics,
    /// Whether the numbers above were measured. The host path measures every update; the
    /// device path (`crate::learner::config::Placement::Device`) only those asked to
    /// ([`crate::learner::agent::Learner::request_diagnostics`]), and leaves the others NaN, so that an
    /// update reads nothing back.
    pub measured: bool,
}

impl UpdateMetrics {
    /// The metrics of an update that read nothing back: every number NaN, `measured` false.
    pub fn unmeasured() -> Self {
        UpdateMetrics {
            critic_loss: f64::NAN,
            actor_loss: f64::NAN,
            q_mean: f64::NAN,
            lambda: f64::NAN,
            sparsity: None,
            diagnostics: crate::learner::diagnostics::Diagnostics::default(),
            measured: false,
        }
    }
}

/// Reads from a device to the host made in this process (see [`host_reads`]).
static HOST_READS: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);

/// How many times this process has read tensor values back to the host through this crate
/// (`values`, `scalar` and the host Adam's parameter copies), on any thread (an update's
/// halves run on two): each read waits for the device to finish its queued work, which on a GPU
/// is a synchronization. A test counts them around an update (alone in its process) to show
/// that the device-resident update ([`crate::learner::config::Placement::Device`]) makes none.
pub fn host_reads() -> u64 {
    HOST_READS.load(std::sync::atomic::Ordering::Relaxed)
}

/// Counts one read to the host ([`host_reads`]).
pub(crate) fn count_host_read() {
    HOST_READS.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
}

/// Copies from the host to a device made in this process (see [`host_writes`]).
static HOST_WRITES: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);

/// How many times this process has copied host values to a device through this crate's
/// updates and acting ([`upload`]: a minibatch with its noise, an observation, the host Adam's
/// parameters, a learned lambda's statistic), on any thread. On a GPU each is a transfer; a
/// test counts them around an update (one for the batch and its noise on the device path).
pub fn host_writes() -> u64 {
    HOST_WRITES.load(std::sync::atomic::Ordering::Relaxed)
}

/// `values` as a tensor on `dev`: one counted host-to-device copy ([`host_writes`]).
pub fn upload(values: &[f32], dev: &burn::tensor::Device) -> Tensor<1> {
    HOST_WRITES.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    Tensor::from_floats(values, dev)
}

/// A tensor's values as `f64` (empty if they cannot be read).
pub(crate) fn values<const D: usize>(t: Tensor<D>) -> Vec<f64> {
    count_host_read();
    t.into_data()
        .convert::<f64>()
        .try_to_vec::<f64>()
        .unwrap_or_default()
}

/// The first value of a tensor as `f64` (NaN if it cannot be read).
pub(crate) fn scalar(t: Tensor<1>) -> f64 {
    count_host_read();
    t.into_data()
        .convert::<f64>()
        .try_to_vec::<f64>()
        .ok()
        .and_then(|v| v.first().copied())
        .unwrap_or(f64::NAN)
}

/// A loss or value that is not finite: training must stop.
#[derive(Debug, thiserror::Error)]
#[error("{what} is not finite ({value}); {}", kept(*undone))]
pub struct NonFinite {
    /// Which loss or value.
    pub what: &'static str,
    /// Its value.
    pub value: f64,
    /// Updates undone to get back to finite parameters: 0 where the failing update was refused
    /// and changed nothing (the host check of every update); the updates since the last check
    /// where the device-resident update found the failure at its periodic check
    /// ([`crate::learner::guard`]) and went back to the state it had then.
    pub undone: u64,
}

impl NonFinite {
    /// The error of a refused update (nothing changed).
    pub fn refused(what: &'static str, value: f64) -> Self {
        NonFinite {
            what,
            value,
            undone: 0,
        }
    }
}

fn kept(undone: u64) -> String {
    match undone {
        0 => "the last finite parameters are kept".to_string(),
        n => format!("the learner went back {n} updates, to its state at the last finite check"),
    }
}

/// `value`, or the error naming `what` if it is not finite.
pub(crate) fn finite(what: &'static str, value: f64) -> Result<f64, NonFinite> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(NonFinite::refused(what, value))
    }
}
