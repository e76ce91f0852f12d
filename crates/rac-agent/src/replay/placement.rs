//! The replay as the loop uses it, one trait for both placements ([`Replay`]): store a
//! transition, draw a minibatch in the form the learner takes ([`Drawn::minibatch`]), and the
//! host buffer it keeps (checkpoints save it). [`ReplayBuffer`] draws on the host;
//! [`DeviceReplay`] keeps the host buffer and its copy on the learner's device, and gathers the
//! same draws there. The row formats are the learner's, in this crate
//! ([`crate::learner::agent::HostRows`] on the host, [`Batch::from_packed`]'s
//! `s | a | r | s' | d` on the device, `f32`, `terminated` as 1 or 0); the buffer fills them,
//! and the loop never builds a minibatch itself.

use super::{DeviceRows, ReplayBuffer, ReplayError, Transition};
use crate::learner::agent::{HostRows, Minibatch};
use crate::learner::update::Batch;
use burn::tensor::Device;
use rand_chacha::ChaCha8Rng;

/// Where the loop's minibatches come from.
pub trait Replay {
    /// Stores one transition (over the oldest once full).
    fn push(&mut self, t: &Transition);
    /// `batch` transitions drawn uniformly with replacement with `rng` (the same generator
    /// calls and rows on either placement); the buffer must not be empty.
    fn draw(&mut self, batch: usize, rng: &mut ChaCha8Rng) -> Drawn;
    /// The host buffer (its size, its checkpoint).
    fn host(&self) -> &ReplayBuffer;
    /// The host buffer, to fill it from a checkpoint (a device copy follows at the next draw).
    fn host_mut(&mut self) -> &mut ReplayBuffer;
}

/// A drawn minibatch: host rows, or rows gathered on the learner's device.
// One per update, moved once: boxing the device variant would cost an allocation per update.
#[allow(clippy::large_enum_variant)]
pub enum Drawn {
    /// Row-major `f32` rows on the host (uploaded by the learner with its noise).
    Host(HostRows),
    /// Rows on the learner's device.
    Device(Batch),
}

impl Drawn {
    /// The minibatch as the learner takes it.
    pub fn minibatch(&self) -> Minibatch<'_> {
        match self {
            Drawn::Host(rows) => rows.batch().into(),
            Drawn::Device(b) => b.into(),
        }
    }
}

impl Replay for ReplayBuffer {
    fn push(&mut self, t: &Transition) {
        ReplayBuffer::push(self, t);
    }

    fn draw(&mut self, batch: usize, rng: &mut ChaCha8Rng) -> Drawn {
        Drawn::Host(self.sample(batch, rng))
    }

    fn host(&self) -> &ReplayBuffer {
        self
    }

    fn host_mut(&mut self) -> &mut ReplayBuffer {
        self
    }
}

/// The host buffer and its copy on the learner's device ([`DeviceRows`]): pushes go to the host,
/// a draw first copies the rows stored since the last one, then gathers on the device.
pub struct DeviceReplay {
    host: ReplayBuffer,
    rows: DeviceRows,
}

impl DeviceReplay {
    /// `host` with an empty device copy on the plain device `dev`.
    pub fn new(host: ReplayBuffer, dev: &Device) -> Result<Self, ReplayError> {
        let rows = DeviceRows::new(&host, dev)?;
        Ok(DeviceReplay { host, rows })
    }
}

impl Replay for DeviceReplay {
    fn push(&mut self, t: &Transition) {
        self.host.push(t);
    }

    fn draw(&mut self, batch: usize, rng: &mut ChaCha8Rng) -> Drawn {
        Drawn::Device(self.rows.sample(&self.host, batch, rng))
    }

    fn host(&self) -> &ReplayBuffer {
        &self.host
    }

    fn host_mut(&mut self) -> &mut ReplayBuffer {
        &mut self.host
    }
}
