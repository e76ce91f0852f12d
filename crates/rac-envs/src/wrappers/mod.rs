//! Gymnasium-style wrappers. Each one wraps an `E: Env`, is itself an `Env`, and gives the
//! wrapped env back through `inner()`, `inner_mut()` and `into_inner()`.
//!
//! A typical training stack, innermost first, as `gymnasium.make` plus the usual extras builds it:
//! `TimeLimit` -> `RecordEpisodeStatistics` -> `RescaleAction` / `ClipAction` ->
//! `NormalizeObservation` -> `AutoReset`. The Atari stack (see `atari::make_atari`):
//! `AtariPreprocessing` -> `RecordEpisodeStatistics` -> `EpisodicLife` -> `FireReset` ->
//! `ClipReward` -> `FrameStack`.
//!
//! Every wrapper keeps the wrapped env in a field named `env`; the two macros below write the
//! code that is the same in all of them. They are defined before the `mod` lines so that the
//! wrapper modules can use them.

/// Generates the accessors of a wrapper whose wrapped env is the field `env`, for use inside
/// `impl<E: Env> Wrapper<E> { ... }`:
///
/// - `pub fn inner(&self) -> &E`
/// - `pub fn inner_mut(&mut self) -> &mut E`
/// - `pub fn into_inner(self) -> E`
macro_rules! inner_accessors {
    () => {
        /// The wrapped env.
        pub fn inner(&self) -> &E {
            &self.env
        }
        /// The wrapped env, mutably.
        pub fn inner_mut(&mut self) -> &mut E {
            &mut self.env
        }
        /// Unwraps one layer, giving the wrapped env back.
        pub fn into_inner(self) -> E {
            self.env
        }
    };
}

/// Generates, inside `impl<E: Env> Env for Wrapper<E> { ... }`, the named `Env` methods as plain
/// pass-throughs to the wrapped env `self.env`. List only the methods the wrapper does not
/// change; write the others out by hand next to the invocation. Accepted names:
///
/// - `id` -> `self.env.id()`
/// - `observation_space` -> `self.env.observation_space()`
/// - `action_space` -> `self.env.action_space()`
/// - `reset` -> `self.env.reset(seed)`
/// - `set_state` -> `self.env.set_state(state)`
/// - `max_episode_steps` -> `self.env.max_episode_steps()`
/// - `reports_episodes` -> `self.env.reports_episodes()`
///
/// For example `forward_env!(id, observation_space, set_state, max_episode_steps);`, or
/// `forward_env!(all but reset and step);` for the six that a wrapper of `reset` and `step` keeps.
macro_rules! forward_env {
    (all but reset and step) => {
        forward_env!(
            id,
            observation_space,
            action_space,
            set_state,
            max_episode_steps,
            reports_episodes
        );
    };
    ($($method:ident),+ $(,)?) => {
        $(forward_env!(@one $method);)+
    };
    (@one id) => {
        fn id(&self) -> &str {
            self.env.id()
        }
    };
    (@one observation_space) => {
        fn observation_space(&self) -> &$crate::spaces::Space {
            self.env.observation_space()
        }
    };
    (@one action_space) => {
        fn action_space(&self) -> &$crate::spaces::Space {
            self.env.action_space()
        }
    };
    (@one reset) => {
        fn reset(&mut self, seed: Option<u64>) -> ($crate::env::Obs, $crate::env::Info) {
            self.env.reset(seed)
        }
    };
    (@one set_state) => {
        fn set_state(&mut self, state: &$crate::env::EnvState) -> Result<$crate::env::Obs, $crate::env::EnvError> {
            self.env.set_state(state)
        }
    };
    (@one max_episode_steps) => {
        fn max_episode_steps(&self) -> Option<usize> {
            self.env.max_episode_steps()
        }
    };
    (@one reports_episodes) => {
        fn reports_episodes(&self) -> bool {
            self.env.reports_episodes()
        }
    };
}

/// Takes discrete action `action` as a step of a reset (no-op after a lost life, FIRE after a
/// reset); if that step ends the episode (or fails), resets with `seed` instead.
pub(crate) fn step_or_reset<E: crate::env::Env>(
    env: &mut E,
    action: usize,
    seed: Option<u64>,
) -> (crate::env::Obs, crate::env::Info) {
    match env.step(&crate::env::Action::Discrete(action)) {
        Ok(step) if !step.done() => (step.obs, step.info),
        _ => env.reset(seed),
    }
}

mod autoreset;
mod clip_action;
mod clip_reward;
mod episode_stats;
mod episodic_life;
mod fire_reset;
mod frame_stack;
mod normalize_obs;
mod rescale_action;
#[cfg(test)]
pub(crate) mod test_env;
mod time_limit;

pub(crate) use autoreset::same_step_autoreset;
pub use autoreset::{AutoReset, AutoresetMode};
pub use clip_action::ClipAction;
pub use clip_reward::ClipReward;
pub use episode_stats::RecordEpisodeStatistics;
pub use episodic_life::EpisodicLife;
pub use fire_reset::FireReset;
pub use frame_stack::FrameStack;
pub use normalize_obs::{
    NormalizeObservation, RunningMeanStd, NORMALIZE_EPSILON, RMS_INITIAL_COUNT,
};
pub use rescale_action::RescaleAction;
pub use time_limit::TimeLimit;
