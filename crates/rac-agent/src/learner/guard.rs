//! The divergence guard of the device-resident update (`crate::learner::config::Placement::Device`).
//!
//! The host update reads its losses every update and refuses a non-finite one before it
//! changes anything. On a GPU that read is a synchronization per update, so the device update
//! instead adds a flag per update on the device, `bad <- bad + [L_Q not finite] + [J_pi not
//! finite]`, and reads `bad` once every `sync_every` updates (and before every checkpoint).
//! When the read finds it 0 the learner's state is kept as the last good one (a clone: Burn's
//! tensors are shared, so this copies no weights); when it finds a failure the learner goes
//! back to that state and the update reports how many updates it undid. So the weights a run
//! saves or keeps are always ones that passed a check, as on the host path.

use crate::learner::update::values;
use burn::tensor::Tensor;

/// `1` where `x` is NaN or infinite, else `0`, on `x`'s device.
pub(crate) fn non_finite(x: Tensor<1>) -> Tensor<1> {
    x.is_finite().bool_not().float()
}

/// The flags since the last check and the state that passed it.
#[derive(Clone)]
pub(crate) struct Guard<S> {
    every: u64,
    since: u64,
    bad: Option<Tensor<1>>,
    last_good: S,
}

/// What a check found.
pub(crate) enum Check<S> {
    /// Every update since the last check was finite.
    Good,
    /// Some update was not: the state at the last good check, how many updates it undoes,
    /// and the flags' sums (how many of those updates failed each test).
    Failed {
        /// The state to go back to.
        last_good: S,
        /// Updates since that state.
        undone: u64,
        /// Per entry of the flag, the number of updates that set it.
        counts: Vec<f64>,
    },
}

impl<S: Clone> Guard<S> {
    /// A guard that checks every `every` updates (0 is read as 1), starting from `state`.
    pub fn new(every: u64, state: S) -> Self {
        Guard {
            every: every.max(1),
            since: 0,
            bad: None,
            last_good: state,
        }
    }

    /// Adds one update's flags (0 where finite, 1 where not; the same length every update) and
    /// counts the update.
    pub fn record(&mut self, flag: Tensor<1>) {
        self.bad = Some(match self.bad.take() {
            Some(bad) => bad + flag,
            None => flag,
        });
        self.since += 1;
    }

    /// True if the periodic check is due.
    pub fn due(&self) -> bool {
        self.since >= self.every
    }

    /// Reads the flags (one host read, none if no update ran since the last check). All
    /// finite: `state` becomes the last good state. Otherwise the last good state is handed
    /// back, to be restored.
    pub fn check(&mut self, state: impl FnOnce() -> S) -> Check<S> {
        let counts = self.bad.take().map(values).unwrap_or_default();
        let undone = std::mem::take(&mut self.since);
        if counts.iter().any(|&c| c != 0.0) {
            Check::Failed {
                last_good: self.last_good.clone(),
                undone,
                counts,
            }
        } else {
            if undone > 0 {
                self.last_good = state();
            }
            Check::Good
        }
    }
}
