//! Training: `rac-train --env NAME --reg SPEC --lambda X`.
//!
//! The loop (CleanRL's `sac_continuous_action.py`, with RAC's losses): act (uniform random for
//! the first `learning_starts` steps, then a sample of the policy), step the env, store the
//! transition with `terminated` (a truncation still bootstraps), reset at the end of an episode,
//! one gradient step per env step; evaluate every `eval_every` steps with the deterministic
//! action `tanh(mean)` (the argmax for discrete actions). Settings: defaults < `--config` TOML <
//! flags ([`RunConfig`]). Everything of a run goes to `--run-dir`: `config.json` (the resolved
//! options), `eval.csv` (`step,mean_return,std_return`), `metrics.csv` (`step,tag,value`) and the same scalars in a TensorBoard event file
//! (`events.out.tfevents.*`, tensorboard-rs).
//!
//! Status (issue 4, in progress): continuous and discrete actions with a fixed lambda on the CPU
//! (`flex`), lambda fixed or `auto`, checkpoints (`--resume`, Ctrl-C, NaN).

mod buffer;
mod checkpoint;
mod config;
mod learner;
mod logger;
use logger::Logger;
mod run;

pub use config::{LambdaArg, RunConfig};
pub use run::{eval_checkpoint, train};
