//! The four locomotion tasks, with the defaults of Gymnasium 1.x's `*_v5.py`.

use crate::env::RewardTerms;
use crate::numpy;

/// How `reset_model` perturbs `init_qpos` / `init_qvel` (scale `s = reset_noise_scale`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ResetNoise {
    /// `qpos += U(-s, s)`, `qvel += U(-s, s)` (Hopper, Walker2d).
    Uniform,
    /// `qpos += U(-s, s)`, `qvel += s * N(0, 1)` (HalfCheetah, Ant; Ant's free-joint quaternion
    /// is perturbed too and not re-normalized, as in Gymnasium).
    UniformQposNormalQvel,
}

/// When the robot is healthy; an unhealthy robot ends the episode (`terminated`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Health {
    /// Never terminates (HalfCheetah).
    Always,
    /// `z = qpos[1]` and `angle = qpos[2]` strictly inside their ranges and, if given, every
    /// entry of `state_vector()[2:]` strictly inside `state_range` (Hopper, Walker2d).
    Planar {
        /// Healthy range of the torso height `qpos[1]` (exclusive).
        z_range: (f64, f64),
        /// Healthy range of the torso angle `qpos[2]` (exclusive).
        angle_range: (f64, f64),
        /// Healthy range of every entry of `state_vector()[2:]`, if checked (exclusive).
        state_range: Option<(f64, f64)>,
    },
    /// `state_vector()` finite and `z_range.0 <= qpos[2] <= z_range.1`, inclusive (Ant).
    Upright {
        /// Healthy range of the torso height `qpos[2]` (inclusive).
        z_range: (f64, f64),
    },
}

/// One locomotion task: everything that differs between Hopper, Walker2d, HalfCheetah and Ant.
#[derive(Debug, Clone, PartialEq)]
pub struct Task {
    /// Registered id, e.g. `Hopper-v5`.
    pub id: &'static str,
    /// Model file name, e.g. `hopper.xml`.
    pub xml: &'static str,
    /// MuJoCo steps per env step.
    pub frame_skip: usize,
    /// Weight of the forward velocity in the reward.
    pub forward_reward_weight: f64,
    /// Weight of the control cost `sum(action^2)`.
    pub ctrl_cost_weight: f64,
    /// `healthy_reward`; `None` for a task without one (HalfCheetah).
    pub healthy_reward: Option<f64>,
    /// When the robot is healthy.
    pub health: Health,
    /// How a reset perturbs the initial state.
    pub reset_noise: ResetNoise,
    /// Scale of the reset noise.
    pub reset_noise_scale: f64,
    /// Leading qpos entries left out of the observation (the x, or x and y, position).
    pub skipped_qpos: usize,
    /// `np.clip(qvel, -c, c)` in the observation (Hopper, Walker2d use 10).
    pub qvel_clip: Option<f64>,
    /// Ant: `(contact_cost_weight, contact_force_range)`; the observation then ends with
    /// `clip(cfrc_ext[1:], range).flatten()`.
    pub contact: Option<(f64, (f64, f64))>,
    /// The forward velocity comes from the x of this body's `xpos` (Ant's `main_body = 1`, the
    /// torso) instead of `qpos[0]`.
    pub velocity_body: Option<usize>,
    /// Gymnasium's `reward_threshold`, where it defines one.
    pub reward_threshold: Option<f64>,
}

impl Task {
    /// `Hopper-v5`.
    pub const HOPPER: Task = Task {
        id: "Hopper-v5",
        xml: "hopper.xml",
        frame_skip: 4,
        forward_reward_weight: 1.0,
        ctrl_cost_weight: 1e-3,
        healthy_reward: Some(1.0),
        health: Health::Planar {
            z_range: (0.7, f64::INFINITY),
            angle_range: (-0.2, 0.2),
            state_range: Some((-100.0, 100.0)),
        },
        reset_noise: ResetNoise::Uniform,
        reset_noise_scale: 5e-3,
        skipped_qpos: 1,
        qvel_clip: Some(10.0),
        contact: None,
        velocity_body: None,
        reward_threshold: Some(3800.0),
    };

    /// `Walker2d-v5` (Hopper's weights, reset noise and observation settings).
    pub const WALKER2D: Task = Task {
        id: "Walker2d-v5",
        xml: "walker2d_v5.xml",
        health: Health::Planar {
            z_range: (0.8, 2.0),
            angle_range: (-1.0, 1.0),
            state_range: None,
        },
        reward_threshold: None,
        ..Task::HOPPER
    };

    /// `HalfCheetah-v5`.
    pub const HALF_CHEETAH: Task = Task {
        id: "HalfCheetah-v5",
        xml: "half_cheetah.xml",
        frame_skip: 5,
        forward_reward_weight: 1.0,
        ctrl_cost_weight: 0.1,
        healthy_reward: None,
        health: Health::Always,
        reset_noise: ResetNoise::UniformQposNormalQvel,
        reset_noise_scale: 0.1,
        skipped_qpos: 1,
        qvel_clip: None,
        contact: None,
        velocity_body: None,
        reward_threshold: Some(4800.0),
    };

    /// `Ant-v5`.
    pub const ANT: Task = Task {
        id: "Ant-v5",
        xml: "ant.xml",
        frame_skip: 5,
        forward_reward_weight: 1.0,
        ctrl_cost_weight: 0.5,
        healthy_reward: Some(1.0),
        health: Health::Upright {
            z_range: (0.2, 1.0),
        },
        reset_noise: ResetNoise::UniformQposNormalQvel,
        reset_noise_scale: 0.1,
        skipped_qpos: 2,
        qvel_clip: None,
        contact: Some((5e-4, (-1.0, 1.0))),
        velocity_body: Some(1),
        reward_threshold: Some(6000.0),
    };

    /// The four tasks.
    pub const ALL: [Task; 4] = [Task::HOPPER, Task::WALKER2D, Task::HALF_CHEETAH, Task::ANT];

    /// Gymnasium's `is_healthy` on the state after a step.
    pub fn is_healthy(&self, qpos: &[f64], qvel: &[f64]) -> bool {
        match self.health {
            Health::Always => true,
            Health::Planar {
                z_range,
                angle_range,
                state_range,
            } => {
                let (z, angle) = (qpos[1], qpos[2]);
                let state_ok = state_range
                    .is_none_or(|(lo, hi)| qpos[2..].iter().chain(qvel).all(|&v| lo < v && v < hi));
                state_ok
                    && z_range.0 < z
                    && z < z_range.1
                    && angle_range.0 < angle
                    && angle < angle_range.1
            }
            Health::Upright { z_range } => {
                qpos.iter().chain(qvel).all(|v| v.is_finite())
                    && z_range.0 <= qpos[2]
                    && qpos[2] <= z_range.1
            }
        }
    }

    /// The observation: `qpos[skipped:]`, `qvel` (clipped if the task clips it) and, for Ant,
    /// `clip(cfrc_ext[1:], range).flatten()`.
    pub fn observation(&self, qpos: &[f64], qvel: &[f64], cfrc_ext: &[[f64; 6]]) -> Vec<f64> {
        let mut obs = qpos[self.skipped_qpos..].to_vec();
        match self.qvel_clip {
            Some(c) => obs.extend(qvel.iter().map(|v| v.clamp(-c, c))),
            None => obs.extend_from_slice(qvel),
        }
        if let Some((_, (lo, hi))) = self.contact {
            obs.extend(cfrc_ext[1..].iter().flatten().map(|v| v.clamp(lo, hi)));
        }
        obs
    }

    /// The reward, summed in Gymnasium's order: `rewards = forward + healthy`,
    /// `costs = ctrl_cost (+ contact_cost)`, `reward = rewards - costs`, with
    /// `ctrl_cost = w_ctrl * sum(a^2)` on the unclipped action and
    /// `contact_cost = w_contact * sum(clip(cfrc_ext, range)^2)` over all bodies.
    pub fn reward(
        &self,
        x_velocity: f64,
        healthy: bool,
        action: &[f64],
        cfrc_ext: &[[f64; 6]],
    ) -> (f64, RewardTerms) {
        let forward = self.forward_reward_weight * x_velocity;
        let survive = self
            .healthy_reward
            .map_or(0.0, |h| if healthy { h } else { 0.0 });
        let rewards = if self.healthy_reward.is_some() {
            forward + survive
        } else {
            forward
        };
        let ctrl_cost = self.ctrl_cost_weight * numpy::sum_of_squares(action);
        let contact_cost = self.contact.map(|(w, (lo, hi))| {
            let clipped: Vec<f64> = cfrc_ext.iter().flatten().map(|v| v.clamp(lo, hi)).collect();
            w * numpy::sum_of_squares(&clipped)
        });
        let costs = contact_cost.map_or(ctrl_cost, |c| ctrl_cost + c);
        let terms = RewardTerms {
            reward_forward: forward,
            reward_ctrl: -ctrl_cost,
            reward_survive: survive,
            reward_contact: contact_cost.map_or(0.0, |c| -c),
        };
        (rewards - costs, terms)
    }
}
