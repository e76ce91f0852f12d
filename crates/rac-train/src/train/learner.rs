//! The agent the loop drives: continuous (tanh-Gaussian) or discrete (Appendix H.2) RAC,
//! chosen by the env's action space; acting (explore / greedy) and updating from the buffer.

use super::buffer::Sample;
use anyhow::Result;
use burn::module::Module;
use burn::tensor::{Device, Int, Tensor};
use rac_agent::continuous::{Batch, ContinuousRac, RacConfig, UpdateMetrics};
use rac_agent::discrete::{DiscreteBatch, DiscreteRac};
use rac_agent::temperature::LambdaSetting;
use rac_core::SharedRegularizer;
use rac_envs::{Action, Space};
use rand::Rng;
use rand_distr::StandardNormal;

/// How to act: sample the policy (training) or take its mode (evaluation).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mode {
    Explore,
    Greedy,
}

pub enum Learner {
    Continuous(Box<ContinuousRac>),
    Discrete(Box<DiscreteRac>),
}

fn obs_tensor(obs: &[f64], dev: &Device) -> Tensor<2> {
    let v: Vec<f32> = obs.iter().map(|&x| x as f32).collect();
    Tensor::<1>::from_floats(v.as_slice(), dev).reshape([1, obs.len() as i32])
}

fn values(t: Tensor<2>) -> Vec<f64> {
    t.into_data()
        .convert::<f64>()
        .try_to_vec::<f64>()
        .unwrap_or_default()
}

/// A `[rows, cols]` tensor of standard-normal `f32` noise drawn from `rng` on `dev` (row-major,
/// so the same generator state gives the same noise on every backend).
fn normal(rng: &mut impl Rng, rows: usize, cols: usize, dev: &Device) -> Tensor<2> {
    let v: Vec<f32> = (0..rows * cols)
        .map(|_| rng.sample::<f32, _>(StandardNormal))
        .collect();
    Tensor::<1>::from_floats(v.as_slice(), dev).reshape([rows as i32, cols as i32])
}

/// An index drawn from `probs` (which sum to 1 up to rounding).
fn categorical(probs: &[f64], rng: &mut impl Rng) -> usize {
    let u: f64 = rng.random::<f64>() * probs.iter().sum::<f64>();
    let mut acc = 0.0;
    for (i, p) in probs.iter().enumerate() {
        acc += p;
        if u < acc {
            return i;
        }
    }
    probs.iter().rposition(|&p| p > 0.0).unwrap_or(0)
}

impl Learner {
    /// The learner for `action_space` (a `Box` in [-1, 1] after `RescaleAction`, or `Discrete`);
    /// a discrete agent on `[H, W, C]` grid observations gets MinAtar's CNN.
    pub fn new(
        obs_space: &Space,
        action_space: &Space,
        reg: SharedRegularizer,
        lambda: LambdaSetting,
        config: RacConfig,
        dev: &Device,
    ) -> Self {
        let obs_shape = match obs_space {
            Space::Box(b) => b.shape.clone(),
            Space::Discrete { .. } => vec![1],
        };
        match action_space {
            Space::Discrete { n } => Learner::Discrete(Box::new(DiscreteRac::new(
                &obs_shape, *n, reg, lambda, config, dev,
            ))),
            Space::Box(b) => Learner::Continuous(Box::new(ContinuousRac::new(
                obs_space.flat_dim(),
                b.flat_dim(),
                reg,
                lambda,
                config,
                dev,
            ))),
        }
    }

    /// Values stored per action in the replay buffer (the index for discrete actions).
    pub fn stored_action_dim(action_space: &Space) -> usize {
        action_space.flat_dim()
    }

    /// Writes the learner's state into `dir` (see `rac_agent::checkpoint`).
    pub fn save(&self, dir: &std::path::Path) -> Result<()> {
        match self {
            Learner::Continuous(rac) => rac.save(dir)?,
            Learner::Discrete(rac) => rac.save(dir)?,
        }
        Ok(())
    }

    /// Loads what [`Self::save`] wrote.
    pub fn load(self, dir: &std::path::Path) -> Result<Self> {
        Ok(match self {
            Learner::Continuous(rac) => Learner::Continuous(Box::new(rac.load(dir)?)),
            Learner::Discrete(rac) => Learner::Discrete(Box::new(rac.load(dir)?)),
        })
    }

    /// Gradient steps done so far.
    pub fn updates(&self) -> u64 {
        match self {
            Learner::Continuous(rac) => rac.updates.done,
            Learner::Discrete(rac) => rac.updates.done,
        }
    }

    /// Restores the gradient-step count (resume).
    pub fn set_updates(&mut self, done: u64) {
        match self {
            Learner::Continuous(rac) => rac.updates.done = done,
            Learner::Discrete(rac) => rac.updates.done = done,
        }
    }

    /// True if every network parameter is finite (asked after a divergence, before saving).
    pub fn params_finite(&self) -> bool {
        match self {
            Learner::Continuous(rac) => rac.params_finite(),
            Learner::Discrete(rac) => rac.params_finite(),
        }
    }

    /// A uniformly random action (the warm-up before learning starts).
    pub fn random_action(action_space: &Space, rng: &mut impl Rng) -> Action {
        match action_space {
            Space::Discrete { n } => Action::Discrete(rng.random_range(0..*n)),
            Space::Box(b) => Action::Continuous(
                (0..b.flat_dim())
                    .map(|_| rng.random_range(-1.0..1.0))
                    .collect(),
            ),
        }
    }

    /// The action for one observation, computed on the plain (non-autodiff) device `dev`, with
    /// every random number (the Gaussian noise, the categorical draw) from `rng`; an error where
    /// the discrete policy's probabilities are not finite (a divergence, not action 0).
    pub fn act(&self, obs: &[f64], mode: Mode, dev: &Device, rng: &mut impl Rng) -> Result<Action> {
        let x = obs_tensor(obs, dev);
        Ok(match (self, mode) {
            (Learner::Continuous(rac), Mode::Explore) => {
                let eps = normal(rng, 1, rac.actor.act_dim(), dev);
                Action::Continuous(values(rac.actor.valid().sample_with(x, eps).action))
            }
            (Learner::Continuous(rac), Mode::Greedy) => {
                Action::Continuous(values(rac.actor.valid_deterministic(x)))
            }
            (Learner::Discrete(rac), mode) => {
                let probs = values(rac.actor.valid_probs(x));
                if probs.iter().any(|p| !p.is_finite()) {
                    anyhow::bail!("the policy's probabilities {probs:?} are not finite");
                }
                let index = match mode {
                    Mode::Explore => categorical(&probs, rng),
                    Mode::Greedy => {
                        probs
                            .iter()
                            .enumerate()
                            .fold(0, |best, (i, &p)| if p > probs[best] { i } else { best })
                    }
                };
                Action::Discrete(index)
            }
        })
    }

    /// One update from a sampled batch, its noise drawn from `rng` (so that the loop's one
    /// generator, saved in every checkpoint, decides the whole run); returns the metrics and,
    /// for discrete actions, the fraction of zero-probability actions on the batch.
    pub fn update(
        &mut self,
        s: Sample,
        obs_dim: usize,
        dev: &Device,
        rng: &mut impl Rng,
    ) -> Result<(UpdateMetrics, Option<f64>)> {
        let b = s.reward.len() as i32;
        let m = |v: &[f32], d: usize| Tensor::<1>::from_floats(v, dev).reshape([b, d as i32]);
        let (obs, next_obs) = (m(&s.obs, obs_dim), m(&s.next_obs, obs_dim));
        let reward = Tensor::from_floats(s.reward.as_slice(), dev);
        let terminated = Tensor::from_floats(s.terminated.as_slice(), dev);
        match self {
            Learner::Continuous(rac) => {
                let act_dim = s.action.len() / b as usize;
                let batch = Batch {
                    obs,
                    action: m(&s.action, act_dim),
                    reward,
                    next_obs,
                    terminated,
                };
                let plain = dev.clone().inner();
                let eps_next = normal(rng, b as usize, act_dim, &plain);
                let eps_pi = normal(rng, b as usize, act_dim, &plain);
                Ok((rac.update_with_noise(&batch, eps_next, eps_pi)?, None))
            }
            Learner::Discrete(rac) => {
                let idx: Vec<i64> = s.action.iter().map(|&a| a as i64).collect();
                let action = Tensor::<1, Int>::from_ints(idx.as_slice(), dev);
                let batch = DiscreteBatch {
                    obs,
                    action,
                    reward,
                    next_obs,
                    terminated,
                };
                let (metrics, sparsity) = rac.update(&batch)?;
                Ok((metrics, Some(sparsity)))
            }
        }
    }
}
