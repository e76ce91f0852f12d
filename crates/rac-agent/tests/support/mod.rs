//! What rac-agent's integration tests share: an owned host minibatch.
#![allow(dead_code)]

use rac_agent::agent::HostBatch;

/// A batch of `b` CartPole-sized transitions (obs 4, actions 0-2 as floats), every fourth
/// terminal.
pub struct Data {
    pub obs: Vec<f32>,
    pub action: Vec<f32>,
    pub reward: Vec<f32>,
    pub next_obs: Vec<f32>,
    pub terminated: Vec<f32>,
}

impl Data {
    pub fn new(b: usize) -> Data {
        let wave = |k: usize, s: f32| (k as f32 * s).sin();
        Data {
            obs: (0..b * 4).map(|k| wave(k, 0.37)).collect(),
            action: (0..b).map(|i| (i % 3) as f32).collect(),
            reward: (0..b).map(|i| 0.1 * i as f32).collect(),
            next_obs: (0..b * 4).map(|k| wave(k, 0.53)).collect(),
            terminated: (0..b).map(|i| (i % 4 == 0) as u8 as f32).collect(),
        }
    }

    pub fn host(&self) -> HostBatch<'_> {
        HostBatch {
            obs: &self.obs,
            action: &self.action,
            reward: &self.reward,
            next_obs: &self.next_obs,
            terminated: &self.terminated,
        }
    }
}
