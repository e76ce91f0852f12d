//! Training: `rac-train --env NAME --reg SPEC --lambda X`.
//!
//! The loop (CleanRL's `sac_continuous_action.py`, with RAC's losses): act (uniform random for
//! the first `learning_starts` steps, then a sample of the policy), step the env, store the
//! transition with `terminated` (a truncation still bootstraps), reset at the end of an episode,
//! one gradient step per env step; evaluate every `eval_every` steps with the deterministic
//! action `tanh(mean)` (the argmax for discrete actions). Settings: defaults < `--config` TOML <
//! flags ([`RunConfig`]). Everything of a run goes to `--run-dir`: `config.json` (the resolved
//! options), `eval.csv` (`step,mean_return,std_return`), `metrics.csv` (`step,tag,value`; the wall-clock `perf/` rows in `perf.csv`) and the same scalars in a TensorBoard event file
//! (`events.out.tfevents.*`, written by [`events`]).
//!
//! Also: `train_freq` env steps between rounds of `gradient_steps` updates, target updates every
//! `target_update_interval` gradient steps, `stop_return` (stop once an evaluation reaches it),
//! `--device`, checkpoints (`--resume`, Ctrl-C, NaN), a progress bar on a terminal, and
//! `finished.json` (`{"step": N, "reason": "total_steps" | "stop_return" | "non_finite"}`) once a
//! run is over.
//!
//! The wings, by role: [`session`] (the loop: a run opened, stepped and finished, with its
//! learner, env, episode log, stop signals and progress), [`settings`] (the one settings table,
//! `config.json`, the setting types), [`logs`] (CSV, TensorBoard, `finished.json`, the Q-bias
//! measurement), `eval` (greedy evaluation), [`checkpoint`] (checkpoints, the run directory and
//! its lock, the numerics identity) and `buffer` (the replay buffer).

mod budget;
pub use budget::check_population_memory;
pub mod checkpoint;
mod eval;
pub mod logs;
pub mod session;
pub mod settings;

pub use checkpoint::lock::{held_elsewhere, Busy};
pub use checkpoint::run_dir::{self, Start};
pub use checkpoint::{numerics, CHECKPOINT_FORMAT};
pub use eval::eval_checkpoint;
pub use logs::finished::{read_finished, Finished, Reason};
use logs::logger::Logger;
pub use logs::{event_files, events};
pub use session::run::{check_config, train, train_in, train_with};
pub use session::stacked::{train_stacked, StackedMember};
pub use session::stop::{self, Interrupted, EXIT_INTERRUPTED};
pub use settings::config::{
    absent_value as absent_config_value, saved_format as saved_config_format, CONFIG_FORMAT,
};
pub use settings::device::DeviceArg;
pub use settings::lambda_arg::LambdaArg;
pub use settings::placement_arg::PlacementArg;
pub use settings::save_buffer::SaveBuffer;
pub use settings::{RunConfig, SettingFlags, SETTINGS};
