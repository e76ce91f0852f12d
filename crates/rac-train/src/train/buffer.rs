//! The replay buffer: preallocated flat storage (one allocation per field), ring overwrite,
//! uniform sampling. It stores `terminated`, not "done", so a time-limit truncation still
//! bootstraps from the next state. Memory is the raw bytes of the transitions:
//! `capacity * 4 * (2 obs_dim + act_dim + 2)` (a 1e6 Hopper buffer: 1e6 * 4 * 27 = 108 MB).
//! The storage is written once when it is allocated, so all of it is resident from the start:
//! the memory of a run is known at step 0 (benches/memory.sh measures it), and a machine without
//! enough memory fails at once rather than when the buffer fills, hours into the run.

use rand::Rng;

mod io;

/// One transition, as the loop stores it.
pub struct Transition<'a> {
    pub obs: &'a [f64],
    pub action: &'a [f64],
    pub reward: f64,
    pub next_obs: &'a [f64],
    pub terminated: bool,
}

/// A sampled minibatch, row-major `f32`.
pub struct Sample {
    pub obs: Vec<f32>,
    pub action: Vec<f32>,
    pub reward: Vec<f32>,
    pub next_obs: Vec<f32>,
    pub terminated: Vec<f32>,
}

/// `n` zeros, written (not `calloc`'s lazily mapped zero pages), so they are resident.
fn resident(n: usize) -> Vec<f32> {
    let mut v = Vec::with_capacity(n);
    v.resize(n, 0.0);
    v
}

pub struct ReplayBuffer {
    obs_dim: usize,
    act_dim: usize,
    capacity: usize,
    len: usize,
    next: usize,
    obs: Vec<f32>,
    next_obs: Vec<f32>,
    action: Vec<f32>,
    reward: Vec<f32>,
    terminated: Vec<f32>,
}

impl ReplayBuffer {
    pub fn new(capacity: usize, obs_dim: usize, act_dim: usize) -> Self {
        ReplayBuffer {
            obs_dim,
            act_dim,
            capacity,
            len: 0,
            next: 0,
            obs: resident(capacity * obs_dim),
            next_obs: resident(capacity * obs_dim),
            action: resident(capacity * act_dim),
            reward: resident(capacity),
            terminated: resident(capacity),
        }
    }

    pub fn len(&self) -> usize {
        self.len
    }

    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// The bytes the storage holds.
    pub fn bytes(&self) -> usize {
        4 * (self.obs.len()
            + self.next_obs.len()
            + self.action.len()
            + self.reward.len()
            + self.terminated.len())
    }

    /// Stores a transition, overwriting the oldest once full.
    pub fn push(&mut self, t: &Transition) {
        let (i, o, a) = (self.next, self.obs_dim, self.act_dim);
        let put = |dst: &mut [f32], src: &[f64]| {
            dst.iter_mut().zip(src).for_each(|(d, s)| *d = *s as f32)
        };
        put(&mut self.obs[i * o..(i + 1) * o], t.obs);
        put(&mut self.next_obs[i * o..(i + 1) * o], t.next_obs);
        put(&mut self.action[i * a..(i + 1) * a], t.action);
        self.reward[i] = t.reward as f32;
        self.terminated[i] = f32::from(u8::from(t.terminated));
        self.advance();
    }

    /// [`Self::push`] of an already converted row (loading a saved buffer).
    fn push_raw(&mut self, obs: &[f32], next_obs: &[f32], action: &[f32], reward: f32, term: f32) {
        let (i, o, a) = (self.next, self.obs_dim, self.act_dim);
        self.obs[i * o..(i + 1) * o].copy_from_slice(obs);
        self.next_obs[i * o..(i + 1) * o].copy_from_slice(next_obs);
        self.action[i * a..(i + 1) * a].copy_from_slice(action);
        self.reward[i] = reward;
        self.terminated[i] = term;
        self.advance();
    }

    fn advance(&mut self) {
        self.next = (self.next + 1) % self.capacity;
        self.len = (self.len + 1).min(self.capacity);
    }

    /// `batch` transitions drawn uniformly with replacement from the stored ones (the buffer
    /// must not be empty).
    pub fn sample(&self, batch: usize, rng: &mut impl Rng) -> Sample {
        debug_assert!(!self.is_empty(), "sampling from an empty replay buffer");
        let (o, a) = (self.obs_dim, self.act_dim);
        let mut s = Sample {
            obs: Vec::with_capacity(batch * o),
            action: Vec::with_capacity(batch * a),
            reward: Vec::with_capacity(batch),
            next_obs: Vec::with_capacity(batch * o),
            terminated: Vec::with_capacity(batch),
        };
        for _ in 0..batch {
            let i = rng.random_range(0..self.len);
            s.obs.extend_from_slice(&self.obs[i * o..(i + 1) * o]);
            s.next_obs
                .extend_from_slice(&self.next_obs[i * o..(i + 1) * o]);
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
