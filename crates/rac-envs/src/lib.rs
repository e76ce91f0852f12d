//! rac-envs: Gymnasium-style environments for rac.
//!
//! - [`Env`]: `reset(seed) -> (obs, info)`, `step(action) -> Step { obs, reward, terminated,
//!   truncated, info }`, with terminated (inside the MDP) kept apart from truncated (time limit).
//! - [`registry`]: [`make`] by name (`Hopper`, `Hopper-v5`, `Pendulum`, ...), with the time limit
//!   applied as `gym.make` does, and [`make_unwrapped`] without it.
//! - [`mujoco`] (cargo feature `mujoco`, on by default): Hopper, Walker2d, HalfCheetah and Ant v5
//!   on the real MuJoCo 3.17.0 library, matching Gymnasium step for step.
//! - [`classic`]: Pendulum-v1, CartPole-v1, MountainCarContinuous-v0 in pure Rust.
//! - [`minatar`]: the five MinAtar games with the `minatar` package's rules.
//! - [`atari`] (cargo feature `atari`): real Atari 2600 games on ALE 0.6, raw
//!   (`BreakoutNoFrameskip-v4`, `ALE/Breakout-v5`) and as the DQN stack (`Breakout`).
//! - [`wrappers`], [`vec_env`], and [`checker`] (Gymnasium's env checker).

#![warn(missing_docs)]

pub mod atari;
pub mod checker;
pub mod classic;
pub mod env;
pub mod minatar;
#[cfg(feature = "mujoco")]
pub mod mujoco;
pub mod numpy;
pub mod registry;
pub mod seeding;
pub mod spaces;
pub mod suggest;
pub mod vec_env;
pub mod wrappers;

pub use env::{Action, Env, EnvError, EnvState, EpisodeStatistics, Info, Obs, RewardTerms, Step};
pub use registry::{make, make_unwrapped, EnvSpec, ENV_SPECS};
pub use spaces::{BoxSpace, DType, Space};
