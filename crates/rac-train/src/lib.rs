//! `rac-train`, the rac command line, also usable as a library: [`train::train_with`] trains
//! with any `Regularizer` (a user's own included; see `examples/train_custom_regularizer.rs`).
//!
//! The command line: the tabular tools (`rac-train tabular greedy|solve|figures`), the env tools
//! (`rac-train envs [random|rollout]`), training (`--env Hopper --reg tsallis --lambda 0.1`,
//! see [`train`]), `rac-train eval --checkpoint DIR`, `rac-train sweep --config FILE` and `rac-train plot
//! RUNS_DIR`.

#![warn(missing_docs)]

pub mod chart;
pub mod cli;
pub mod commands;
pub mod error;
pub mod out;
pub mod report;
#[cfg(test)]
mod scratch;
pub mod spec;
pub mod stats;
pub mod sweep;
pub mod train;

pub use error::Error;
