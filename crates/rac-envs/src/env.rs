//! The `Env` trait: Gymnasium's `reset(seed) -> (obs, info)` and
//! `step(action) -> (obs, reward, terminated, truncated, info)`, with typed info.

use crate::spaces::Space;
use serde::{Deserialize, Serialize};

/// An observation: the flat, row-major values of an element of `observation_space()`.
pub type Obs = Vec<f64>;

/// An action: a vector in a `Box` action space or an index into a `Discrete` one.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum Action {
    /// A vector in a `Box` action space.
    Continuous(Vec<f64>),
    /// An index into a `Discrete` action space.
    Discrete(usize),
}

/// The reward terms the MuJoCo locomotion envs report, with Gymnasium's signs
/// (`reward_ctrl` and `reward_contact` are minus the costs).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct RewardTerms {
    /// `forward_reward_weight * x_velocity`.
    pub reward_forward: f64,
    /// `-ctrl_cost_weight * sum(action^2)`.
    pub reward_ctrl: f64,
    /// `healthy_reward` while healthy, else 0 (0 for tasks without one).
    pub reward_survive: f64,
    /// `-contact_cost_weight * sum(clip(cfrc_ext)^2)` (0 for tasks without a contact cost).
    pub reward_contact: f64,
}

/// Statistics of a finished episode, filled in by [`crate::wrappers::RecordEpisodeStatistics`]
/// (Gymnasium's `info["episode"]` with `r`, `l`, `t`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct EpisodeStatistics {
    /// The undiscounted return.
    pub ret: f64,
    /// The number of steps.
    pub length: usize,
    /// Wall-clock seconds since the episode's reset.
    pub time_s: f64,
}

/// Typed step / reset information (Gymnasium's info dict, with the keys rac's envs use).
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct Info {
    /// MuJoCo: the x position of the root after the step.
    pub x_position: Option<f64>,
    /// MuJoCo: the forward velocity that the reward uses.
    pub x_velocity: Option<f64>,
    /// MuJoCo: the reward decomposition.
    pub reward_terms: Option<RewardTerms>,
    /// Lives left (Atari-like games).
    pub lives: Option<u32>,
    /// Set on the last step of an episode by `RecordEpisodeStatistics`.
    pub episode: Option<EpisodeStatistics>,
    /// Set by same-step autoreset: the last observation of the episode that just ended
    /// (the step's `obs` is then the first observation of the next episode).
    pub final_obs: Option<Obs>,
}

/// The result of one step. `terminated` means the MDP reached a terminal state (no bootstrap);
/// `truncated` means the episode was cut off from outside, e.g. by a time limit (bootstrap).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Step {
    /// Observation after the step.
    pub obs: Obs,
    /// Reward of the step.
    pub reward: f64,
    /// The MDP reached a terminal state.
    pub terminated: bool,
    /// The episode was cut off from outside (time limit).
    pub truncated: bool,
    /// Step information.
    pub info: Info,
}

impl Step {
    /// `terminated || truncated`: the episode is over and the env must be reset.
    pub fn done(&self) -> bool {
        self.terminated || self.truncated
    }
}

/// A full simulator state to start from, as the `--init-state` file of `rac-train envs rollout`
/// gives it: `{"qpos": [...], "qvel": [...]}` for MuJoCo, `{"state": [...]}` for classic control.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(untagged, deny_unknown_fields)]
pub enum EnvState {
    /// A MuJoCo state.
    Mujoco {
        /// Generalized positions `qpos`.
        qpos: Vec<f64>,
        /// Generalized velocities `qvel`.
        qvel: Vec<f64>,
    },
    /// A classic-control state vector (the env's `state`).
    Classic {
        /// The state vector.
        state: Vec<f64>,
    },
}

/// What can go wrong when making or driving an env.
#[derive(Debug, thiserror::Error)]
pub enum EnvError {
    /// No registered env has this name.
    #[error("unknown environment '{name}'{suggestion}. Known environments: {known}")]
    UnknownEnv {
        /// The name asked for.
        name: String,
        /// ` (did you mean '...'?)`, or empty.
        suggestion: String,
        /// The known names, comma separated.
        known: String,
    },
    /// An action of the wrong kind or size.
    #[error("invalid action for {env}: {reason}")]
    InvalidAction {
        /// Which env (usually its id).
        env: String,
        /// What is wrong.
        reason: String,
    },
    /// A simulator state of the wrong kind or size.
    #[error("invalid state for {env}: {reason}")]
    InvalidState {
        /// Which env (usually its id).
        env: String,
        /// What is wrong.
        reason: String,
    },
    /// Something this env, or this build, does not support.
    #[error("{env} does not support {what}")]
    Unsupported {
        /// Which env (usually its id).
        env: String,
        /// What is not supported.
        what: String,
    },
    /// MuJoCo failed (model file missing or not loadable); the message.
    #[error("{0}")]
    Mujoco(String),
    /// `step()` before the first `reset()`; the env id.
    #[error("step() called before reset() on {0}: call reset() first")]
    NotReset(String),
}

/// A Gymnasium-style environment.
///
/// Seeding follows Gymnasium: `reset(Some(seed))` re-seeds the env's random generator (the same
/// seed gives the same trajectory for the same actions), `reset(None)` continues the current
/// stream; an env that was never seeded draws its seed from the OS.
pub trait Env: Send {
    /// The registered id, e.g. `Hopper-v5`.
    fn id(&self) -> &str;
    /// The space of observations.
    fn observation_space(&self) -> &Space;
    /// The space of actions.
    fn action_space(&self) -> &Space;
    /// Starts a new episode.
    fn reset(&mut self, seed: Option<u64>) -> (Obs, Info);
    /// Advances one step. An action of the wrong kind or size is an error, not a panic; values
    /// outside a `Box` are passed on as Gymnasium does (wrap the env in `ClipAction` to clip).
    fn step(&mut self, action: &Action) -> Result<Step, EnvError>;
    /// Overwrites the simulator state (Gymnasium's `set_state` for MuJoCo, `env.unwrapped.state =`
    /// for classic control) and returns the observation of that state.
    fn set_state(&mut self, state: &EnvState) -> Result<Obs, EnvError> {
        let _ = state;
        Err(EnvError::Unsupported {
            env: self.id().to_string(),
            what: "set_state".into(),
        })
    }
    /// The time limit the registry applies (`max_episode_steps`), if any.
    fn max_episode_steps(&self) -> Option<usize> {
        None
    }
    /// Whether the env puts its own `info.episode` statistics on the steps that end a *real*
    /// episode (an Atari stack does, with the raw game return, under its reward clipping and
    /// its one-life episodes). `RecordEpisodeStatistics` then passes them on instead of
    /// recording the per-life clipped ones, and evaluation goes on until they come.
    fn reports_episodes(&self) -> bool {
        false
    }
}

impl Env for Box<dyn Env> {
    fn id(&self) -> &str {
        (**self).id()
    }
    fn observation_space(&self) -> &Space {
        (**self).observation_space()
    }
    fn action_space(&self) -> &Space {
        (**self).action_space()
    }
    fn reset(&mut self, seed: Option<u64>) -> (Obs, Info) {
        (**self).reset(seed)
    }
    fn step(&mut self, action: &Action) -> Result<Step, EnvError> {
        (**self).step(action)
    }
    fn set_state(&mut self, state: &EnvState) -> Result<Obs, EnvError> {
        (**self).set_state(state)
    }
    fn max_episode_steps(&self) -> Option<usize> {
        (**self).max_episode_steps()
    }
    fn reports_episodes(&self) -> bool {
        (**self).reports_episodes()
    }
}

/// Checks that `action` is a `Box` action of the right length with finite values, and returns
/// its values.
pub fn continuous_action<'a>(
    env: &str,
    space: &Space,
    action: &'a Action,
) -> Result<&'a [f64], EnvError> {
    let dim = space.flat_dim();
    match action {
        Action::Continuous(a) if a.len() == dim && a.iter().all(|v| v.is_finite()) => Ok(a),
        Action::Continuous(a) if a.len() == dim => Err(EnvError::InvalidAction {
            env: env.into(),
            reason: format!("action {a:?} has a non-finite value"),
        }),
        Action::Continuous(a) => Err(EnvError::InvalidAction {
            env: env.into(),
            reason: format!("expected {dim} values, got {}", a.len()),
        }),
        Action::Discrete(i) => Err(EnvError::InvalidAction {
            env: env.into(),
            reason: format!("expected a vector of {dim} values, got the discrete action {i}"),
        }),
    }
}

/// Checks that `action` is a discrete action below `n`, and returns it.
pub fn discrete_action(env: &str, n: usize, action: &Action) -> Result<usize, EnvError> {
    match action {
        Action::Discrete(i) if *i < n => Ok(*i),
        Action::Discrete(i) => Err(EnvError::InvalidAction {
            env: env.into(),
            reason: format!("{i} is not in Discrete({n})"),
        }),
        Action::Continuous(a) => Err(EnvError::InvalidAction {
            env: env.into(),
            reason: format!("expected an integer in 0..{n}, got the vector {a:?}"),
        }),
    }
}

/// Checks a classic-control state vector's length and finiteness.
pub fn classic_state<'a>(
    env: &str,
    state: &'a EnvState,
    len: usize,
) -> Result<&'a [f64], EnvError> {
    match state {
        EnvState::Classic { state }
            if state.len() == len && state.iter().all(|v| v.is_finite()) =>
        {
            Ok(state)
        }
        EnvState::Classic { state } => Err(EnvError::InvalidState {
            env: env.into(),
            reason: format!("expected {len} finite values in \"state\", got {state:?}"),
        }),
        EnvState::Mujoco { .. } => Err(EnvError::InvalidState {
            env: env.into(),
            reason: format!(
                "{env} is a classic-control env: give {{\"state\": [{len} values]}}, not qpos/qvel"
            ),
        }),
    }
}
