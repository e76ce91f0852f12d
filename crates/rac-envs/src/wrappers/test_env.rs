//! A tiny deterministic env for the wrapper and `VecEnv` tests (test builds only).
//!
//! `CounterEnv` counts steps: after a reset with seed `s` and `t` steps its observation is
//! `[t, s, u]`, where `u` is a uniform draw from the env's generator taken at the reset (so
//! `reset(Some(s))` fixes it and `reset(None)` continues the stream). The reward of step `t`
//! (1-based) is `t`, so an episode of `k` steps returns `k (k + 1) / 2`. It terminates after
//! `terminate_after` steps and records the last action it received.

use crate::env::{
    classic_state, continuous_action, discrete_action, Action, Env, EnvError, EnvState, Info, Obs,
    Step,
};
use crate::seeding::Seeder;
use crate::spaces::{BoxSpace, DType, Space};
use rand::Rng;

pub const ID: &str = "Counter-v0";

#[derive(Debug, Clone)]
pub struct CounterEnv {
    obs_space: Space,
    act_space: Space,
    terminate_after: usize,
    seeder: Seeder,
    t: Option<usize>,
    seed: f64,
    draw: f64,
    /// The last action `step` received (after validation).
    pub last_action: Option<Action>,
    /// How many times `reset` was called.
    pub resets: usize,
}

impl CounterEnv {
    /// Box action space `[-2, 3]^2` (`float32`), terminating after `terminate_after` steps.
    pub fn new(terminate_after: usize) -> Self {
        Self::with_action_space(
            terminate_after,
            Space::Box(BoxSpace::uniform(-2.0, 3.0, &[2], DType::Float32)),
        )
    }

    /// The same counter with another action space (`Discrete`, unbounded boxes, ...).
    pub fn with_action_space(terminate_after: usize, act_space: Space) -> Self {
        CounterEnv {
            obs_space: Space::Box(BoxSpace::uniform(
                f64::NEG_INFINITY,
                f64::INFINITY,
                &[3],
                DType::Float64,
            )),
            act_space,
            terminate_after,
            seeder: Seeder::default(),
            t: None,
            seed: -1.0,
            draw: 0.0,
            last_action: None,
            resets: 0,
        }
    }

    fn obs(&self) -> Obs {
        vec![self.t.unwrap_or(0) as f64, self.seed, self.draw]
    }
}

impl Env for CounterEnv {
    fn id(&self) -> &str {
        ID
    }
    fn observation_space(&self) -> &Space {
        &self.obs_space
    }
    fn action_space(&self) -> &Space {
        &self.act_space
    }
    fn reset(&mut self, seed: Option<u64>) -> (Obs, Info) {
        if let Some(s) = seed {
            self.seed = s as f64;
        }
        self.draw = self.seeder.reset(seed).random::<f64>();
        self.t = Some(0);
        self.resets += 1;
        (self.obs(), Info::default())
    }
    fn step(&mut self, action: &Action) -> Result<Step, EnvError> {
        match &self.act_space {
            Space::Box(_) => {
                continuous_action(ID, &self.act_space, action)?;
            }
            Space::Discrete { n } => {
                discrete_action(ID, *n, action)?;
            }
        }
        let t = self.t.ok_or_else(|| EnvError::NotReset(ID.into()))? + 1;
        self.t = Some(t);
        self.last_action = Some(action.clone());
        Ok(Step {
            obs: self.obs(),
            reward: t as f64,
            terminated: t >= self.terminate_after,
            truncated: false,
            info: Info::default(),
        })
    }
    fn set_state(&mut self, state: &EnvState) -> Result<Obs, EnvError> {
        let s = classic_state(ID, state, 1)?;
        self.t = Some(s[0].max(0.0) as usize);
        Ok(self.obs())
    }
}

/// A game with lives for the Atari wrappers' tests: `Discrete(4)` actions (1 is FIRE); the
/// reward of game step `t` (1-based) is `rewards[(t - 1) % len]`; a life is lost on each game
/// step listed in `lose_at`; the game ends (terminated) when no lives are left. Observations
/// are `[game step, lives]`; every action and reset is recorded.
#[derive(Debug, Clone)]
pub struct LivesEnv {
    obs_space: Space,
    act_space: Space,
    rewards: Vec<f64>,
    lose_at: Vec<usize>,
    start_lives: u32,
    lives: u32,
    t: usize,
    /// The actions received since the env was made.
    pub actions: Vec<usize>,
    /// How many times `reset` was called.
    pub resets: usize,
}

impl LivesEnv {
    pub fn new(rewards: &[f64], lose_at: &[usize], lives: u32) -> Self {
        LivesEnv {
            obs_space: Space::Box(BoxSpace::uniform(0.0, 1e9, &[2], DType::Float64)),
            act_space: Space::Discrete { n: 4 },
            rewards: rewards.to_vec(),
            lose_at: lose_at.to_vec(),
            start_lives: lives,
            lives,
            t: 0,
            actions: Vec::new(),
            resets: 0,
        }
    }

    fn obs(&self) -> Obs {
        vec![self.t as f64, f64::from(self.lives)]
    }

    fn info(&self) -> Info {
        Info {
            lives: Some(self.lives),
            ..Info::default()
        }
    }
}

impl Env for LivesEnv {
    fn id(&self) -> &str {
        "Lives-v0"
    }
    fn observation_space(&self) -> &Space {
        &self.obs_space
    }
    fn action_space(&self) -> &Space {
        &self.act_space
    }
    fn reset(&mut self, _seed: Option<u64>) -> (Obs, Info) {
        self.t = 0;
        self.lives = self.start_lives;
        self.resets += 1;
        (self.obs(), self.info())
    }
    fn step(&mut self, action: &Action) -> Result<Step, EnvError> {
        let a = discrete_action("Lives-v0", 4, action)?;
        self.actions.push(a);
        self.t += 1;
        if self.lose_at.contains(&self.t) {
            self.lives = self.lives.saturating_sub(1);
        }
        let reward = self.rewards[(self.t - 1) % self.rewards.len()];
        Ok(Step {
            obs: self.obs(),
            reward,
            terminated: self.lives == 0,
            truncated: false,
            info: self.info(),
        })
    }
}
