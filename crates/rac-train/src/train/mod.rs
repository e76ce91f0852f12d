//! Training: `rac-train --env NAME --reg SPEC --lambda X`.
//!
//! The loop (CleanRL's `sac_continuous_action.py`, with RAC's losses): act (uniform random for
//! the first `learning_starts` steps, then a sample of the policy), step the env, store the
//! transition with `terminated` (a truncation still bootstraps), reset at the end of an episode,
//! one gradient step per env step; evaluate every `eval_every` steps with the deterministic
//! action `tanh(mean)`. Everything of a run goes to `--run-dir`: `config.json` (the resolved
//! options), `eval.csv` (`step,mean_return,std_return`), `metrics.csv` (`step,tag,value`).
//!
//! Status (issue 4, in progress): continuous actions with a fixed lambda on the CPU (`flex`).
//! Not yet: the discrete head, `--lambda auto`, TensorBoard files, checkpoints and `--resume`,
//! TOML configs.

mod buffer;
mod run;

pub use run::{train, TrainOptions};
