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

mod buffer;
pub use buffer::check_population_memory;
mod checkpoint;
mod config;
mod csv;
mod device;
mod diverged;
mod env;
mod episode_log;
mod eval;
pub mod event_files;
pub mod events;
mod finished;
mod lambda_arg;
mod learner;
mod lock;
mod logger;
pub mod numerics;
mod placement_arg;
use logger::Logger;
pub use placement_arg::PlacementArg;
mod progress;
mod q_bias;
mod run;
pub mod run_dir;
mod save_buffer;
mod session;
pub mod settings;
pub mod stop;

pub use checkpoint::CHECKPOINT_FORMAT;
pub use config::{
    absent_value as absent_config_value, saved_format as saved_config_format, CONFIG_FORMAT,
};
pub use device::DeviceArg;
pub use eval::eval_checkpoint;
pub use finished::{read_finished, Finished, Reason};
pub use lambda_arg::LambdaArg;
pub use run::{check_config, train, train_in, train_with};
pub use run_dir::Start;
pub use save_buffer::SaveBuffer;
pub use settings::{RunConfig, SettingFlags, SETTINGS};
pub use stop::{Interrupted, EXIT_INTERRUPTED};
