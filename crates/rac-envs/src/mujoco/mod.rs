//! MuJoCo locomotion envs with Gymnasium 1.x `-v5` semantics, on the real MuJoCo 3.17.0 C
//! library (through mujoco-rs), with Gymnasium's own model files.
//!
//! One engine ([`MujocoEnv`]) drives every task; a [`Task`] holds the per-env facts read from
//! Gymnasium's `hopper_v5.py`, `walker2d_v5.py`, `half_cheetah_v5.py` and `ant_v5.py`:
//! model file, frame skip, observation layout, reward weights, health check, reset noise.
//! `crates/rac-envs/tests/differential.rs` checks every step against Gymnasium (bitwise in practice).

mod assets;
mod engine;
mod task;

pub use assets::{assets_dir, ASSETS_ENV_VAR};
pub use engine::MujocoEnv;
pub use task::{Health, ResetNoise, Task};

/// The MuJoCo version string of the linked library (`3.17.0`).
pub fn mujoco_version() -> &'static str {
    mujoco_rs::mujoco_version()
}
