//! The replay buffer, with the row formats it fills (one crate: the learner reads what it
//! draws). Preallocated flat storage (one allocation per field), ring overwrite, uniform
//! sampling. It stores `terminated`, not "done", so a time-limit truncation still bootstraps
//! from the next state. Memory is the raw bytes of the transitions:
//! `capacity * 4 * (2 obs_dim + act_dim + 2)` (a 1e6 Hopper buffer: 1e6 * 4 * 27 = 108 MB);
//! observations of bytes (Atari, MinAtar) take 1 byte per value instead of 4 (`rows.rs`).
//! The storage is written once when it is allocated, so all of it is resident from the start:
//! the memory of a run is known at step 0 (benches/memory.sh measures it), and a machine without
//! enough memory fails at once rather than when the buffer fills, hours into the run.
//!
//! - [`placement`]: the [`Replay`] trait the loop draws through, on the host ([`ReplayBuffer`])
//!   or with a copy of the rows on the learner's device ([`DeviceReplay`], [`device`]);
//! - [`io`]: the buffer in a checkpoint ([`ReplayError`] for what cannot be read).

use crate::learner::agent::HostRows;
use rand::Rng;

pub mod device;
pub mod error;
pub mod io;
pub mod placement;
mod rows;

pub use device::DeviceRows;
pub use error::ReplayError;
pub use placement::{DeviceReplay, Drawn, Replay};
use rows::{resident, Rows};

/// One transition, as the loop stores it.
pub struct Transition<'a> {
    /// `s`.
    pub obs: &'a [f64],
    /// `a` (the index, as a float, for a discrete action).
    pub action: &'a [f64],
    /// `r`.
    pub reward: f64,
    /// `s'`.
    pub next_obs: &'a [f64],
    /// Whether `s'` is terminal (a truncation is not: it still bootstraps).
    pub terminated: bool,
}

/// The host replay buffer: a ring of `capacity` transitions in flat storage (see the module
/// doc).
pub struct ReplayBuffer {
    obs_dim: usize,
    act_dim: usize,
    capacity: usize,
    len: usize,
    next: usize,
    /// Transitions stored since the buffer was made (a loaded buffer counts its rows).
    pushed: u64,
    obs: Rows,
    next_obs: Rows,
    action: Vec<f32>,
    reward: Vec<f32>,
    terminated: Vec<f32>,
}

impl ReplayBuffer {
    /// `f32` observations.
    pub fn new(capacity: usize, obs_dim: usize, act_dim: usize) -> Self {
        Self::with_obs_storage(capacity, obs_dim, act_dim, false)
    }

    /// `byte_obs`: observations stored one byte per value (for spaces of integers in 0..=255:
    /// `uint8` and `bool` boxes).
    pub fn with_obs_storage(
        capacity: usize,
        obs_dim: usize,
        act_dim: usize,
        byte_obs: bool,
    ) -> Self {
        ReplayBuffer {
            obs_dim,
            act_dim,
            capacity,
            len: 0,
            next: 0,
            pushed: 0,
            obs: Rows::new(capacity * obs_dim, byte_obs),
            next_obs: Rows::new(capacity * obs_dim, byte_obs),
            action: resident(capacity * act_dim),
            reward: resident(capacity),
            terminated: resident(capacity),
        }
    }

    /// Transitions stored.
    pub fn len(&self) -> usize {
        self.len
    }

    /// Whether none is stored.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Transitions it holds when full.
    pub fn capacity(&self) -> usize {
        self.capacity
    }

    /// `(obs_dim, act_dim)`: the values of an observation and of a stored action.
    pub fn dims(&self) -> (usize, usize) {
        (self.obs_dim, self.act_dim)
    }

    /// The bytes the storage holds.
    pub fn bytes(&self) -> usize {
        self.obs.bytes()
            + self.next_obs.bytes()
            + 4 * (self.action.len() + self.reward.len() + self.terminated.len())
    }

    /// The bytes a buffer of this shape would hold, without allocating it.
    pub fn bytes_for(capacity: usize, obs_dim: usize, act_dim: usize, byte_obs: bool) -> usize {
        let obs = if byte_obs { 1 } else { 4 };
        capacity * (2 * obs * obs_dim + 4 * (act_dim + 2))
    }

    /// Stores a transition, overwriting the oldest once full.
    pub fn push(&mut self, t: &Transition) {
        let (i, o, a) = (self.next, self.obs_dim, self.act_dim);
        let put = |dst: &mut [f32], src: &[f64]| {
            dst.iter_mut().zip(src).for_each(|(d, s)| *d = *s as f32)
        };
        self.obs.put(i * o, t.obs);
        self.next_obs.put(i * o, t.next_obs);
        put(&mut self.action[i * a..(i + 1) * a], t.action);
        self.reward[i] = t.reward as f32;
        self.terminated[i] = f32::from(u8::from(t.terminated));
        self.advance();
    }

    /// [`Self::push`] of a saved row (loading a saved buffer).
    pub(crate) fn push_raw(
        &mut self,
        obs: &[f64],
        next_obs: &[f64],
        action: &[f32],
        reward: f32,
        term: f32,
    ) {
        let (i, o, a) = (self.next, self.obs_dim, self.act_dim);
        self.obs.put(i * o, obs);
        self.next_obs.put(i * o, next_obs);
        self.action[i * a..(i + 1) * a].copy_from_slice(action);
        self.reward[i] = reward;
        self.terminated[i] = term;
        self.advance();
    }

    fn advance(&mut self) {
        self.next = (self.next + 1) % self.capacity;
        self.len = (self.len + 1).min(self.capacity);
        self.pushed += 1;
    }

    /// `batch` row indices drawn uniformly with replacement from the stored ones, in the order
    /// [`Self::sample`] draws them (the host and the device sample share this draw).
    pub fn indices(&self, batch: usize, rng: &mut impl Rng) -> Vec<usize> {
        debug_assert!(!self.is_empty(), "sampling from an empty replay buffer");
        (0..batch).map(|_| rng.random_range(0..self.len)).collect()
    }

    /// Rows `range` of the storage packed as `s | a | r | s' | d`
    /// (`crate::learner::update::Batch::from_packed`), row-major `f32`.
    pub fn packed_rows(&self, range: std::ops::Range<usize>) -> Vec<f32> {
        let (o, a) = (self.obs_dim, self.act_dim);
        let mut out = Vec::with_capacity(range.len() * crate::learner::update::packed_width(o, a));
        for i in range {
            self.obs.extend(i * o, o, &mut out);
            out.extend_from_slice(&self.action[i * a..(i + 1) * a]);
            out.push(self.reward[i]);
            self.next_obs.extend(i * o, o, &mut out);
            out.push(self.terminated[i]);
        }
        out
    }

    /// `batch` transitions drawn uniformly with replacement from the stored ones (the buffer
    /// must not be empty).
    pub fn sample(&self, batch: usize, rng: &mut impl Rng) -> HostRows {
        let (o, a) = (self.obs_dim, self.act_dim);
        let mut s = HostRows::with_capacity(batch, o, a);
        for i in self.indices(batch, rng) {
            self.obs.extend(i * o, o, &mut s.obs);
            self.next_obs.extend(i * o, o, &mut s.next_obs);
            s.action.extend_from_slice(&self.action[i * a..(i + 1) * a]);
            s.reward.push(self.reward[i]);
            s.terminated.push(self.terminated[i]);
        }
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    #[test]
    fn wraps_around_and_samples_only_stored_transitions() {
        let mut buf = ReplayBuffer::new(3, 1, 1);
        for k in 0..5 {
            let x = [k as f64];
            buf.push(&Transition {
                obs: &x,
                action: &x,
                reward: k as f64,
                next_obs: &x,
                terminated: k % 2 == 0,
            });
        }
        assert_eq!(buf.len(), 3);
        assert_eq!(buf.bytes(), 4 * 3 * 5);
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(0);
        let s = buf.sample(200, &mut rng);
        // Only transitions 2, 3, 4 survive the wrap; fields stay aligned.
        assert!(s.reward.iter().all(|r| [2.0, 3.0, 4.0].contains(r)));
        for i in 0..200 {
            assert_eq!(s.obs[i], s.reward[i]);
            assert_eq!(
                s.terminated[i],
                if s.reward[i] as i32 % 2 == 0 {
                    1.0
                } else {
                    0.0
                }
            );
        }
        for r in [2.0, 3.0, 4.0] {
            assert!(s.reward.contains(&r), "{r} never sampled in 200 draws");
        }
    }
}
