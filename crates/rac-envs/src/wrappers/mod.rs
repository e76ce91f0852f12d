//! Gymnasium-style wrappers. Each one wraps an `E: Env`, is itself an `Env`, and gives the
//! wrapped env back through `inner()`, `inner_mut()` and `into_inner()`.
//!
//! A typical training stack, innermost first, as `gymnasium.make` plus the usual extras builds it:
//! `TimeLimit` -> `RecordEpisodeStatistics` -> `RescaleAction` / `ClipAction` ->
//! `NormalizeObservation` -> `AutoReset`.

mod autoreset;
mod clip_action;
mod episode_stats;
mod normalize_obs;
mod rescale_action;
#[cfg(test)]
pub(crate) mod test_env;
mod time_limit;

pub(crate) use autoreset::same_step_autoreset;
pub use autoreset::{AutoReset, AutoresetMode};
pub use clip_action::ClipAction;
pub use episode_stats::RecordEpisodeStatistics;
pub use normalize_obs::{NormalizeObservation, RunningMeanStd, NORMALIZE_EPSILON, RMS_INITIAL_COUNT};
pub use rescale_action::RescaleAction;
pub use time_limit::TimeLimit;
