//! The training loop (see the module doc of `train`): checks, then a [`Session`] stepped to its
//! end.

use crate::spec::{check_lambda, parse_regularizer};
use crate::train::checkpoint::numerics::Provenance;
use crate::train::checkpoint::run_dir::Start;
use crate::train::session::env::make_env;
use crate::train::session::stop::{install_stop_handler, stop_requested};
use crate::train::session::{End, Session, Step};
use crate::train::settings::config::RunConfig;
use anyhow::{bail, Result};
use rac_core::{RegularizerExt, SharedRegularizer};

/// The settings checked before anything is built: every row of the settings table against its
/// rule ([`RunConfig::check_rows`]), then what ties rows together: a fixed lambda, and a buffer
/// that can hold what updates wait for. Returns the fixed lambda (`None`: learned).
pub(super) fn validate(opts: &RunConfig) -> Result<Option<f64>> {
    opts.check_rows()?;
    let fixed_lambda = opts.lambda.fixed()?;
    if let Some(lambda) = fixed_lambda {
        check_lambda(lambda)?;
    }
    // The networks, their losses and the learned log-lambda are f32: a lambda beyond f32's
    // range would enter them as infinity and the first update would be NaN.
    let (flag, start) = match fixed_lambda {
        Some(lambda) => ("--lambda", lambda),
        None => ("--lambda-init", opts.lambda_init),
    };
    if start > f64::from(f32::MAX) {
        bail!(
            "{flag} {start:e} does not fit the networks' f32 numbers (at most {:e}): choose a \
             lambda on the scale of the rewards, e.g. {flag} 0.1",
            f32::MAX
        );
    }
    // A buffer smaller than what updates wait for never holds it: the run would only ever act
    // at random.
    let min_fill = opts.min_fill();
    if opts.buffer_size < min_fill {
        bail!(
            "buffer_size {} is smaller than the {min_fill} transitions updates wait for (the smaller of batch_size and learning_starts): no update would ever run; raise --buffer-size",
            opts.buffer_size
        );
    }
    Ok(fixed_lambda)
}

/// Everything [`train`] checks before it builds anything: the regularizer (parsed, Assumption
/// 1), lambda and the other settings, the env name.
pub fn check_config(opts: &RunConfig) -> Result<()> {
    parse_regularizer(&opts.reg)?.validate()?;
    validate(opts)?;
    make_env(&opts.env)?;
    Ok(())
}

/// Runs one training job as `opts` says (see the module doc of `train`); with `resume`, continues
/// from `RUN_DIR/checkpoint/`. The regularizer is parsed from `opts.reg`.
pub fn train(opts: &RunConfig, resume: bool) -> Result<()> {
    train_with(opts, parse_regularizer(&opts.reg)?, resume)
}

/// [`train_with`] with the way the run starts in its directory: fresh (refused where the
/// directory holds a run), resumed, or overwriting.
pub fn train_in(opts: &RunConfig, reg: SharedRegularizer, start: Start) -> Result<()> {
    // First, so that a signal while the run opens stops it at its first step with a
    // checkpoint (and its lock released), instead of killing it with the lock left behind.
    install_stop_handler();
    reg.validate()?;
    let fixed_lambda = validate(opts)?;
    let provenance = Provenance::current(opts.device);
    let mut session = Session::open(opts, reg, fixed_lambda, start, provenance)?;
    let outcome = run_steps(&mut session, opts.total_steps);
    session.finish(outcome)
}

/// [`train`] with a given regularizer (a user's own `Regularizer`, say); `opts.reg` is only
/// recorded in `config.json` (set it to the regularizer's name). The regularizer is checked
/// against Assumption 1 first. The loop, step by step:
///
/// 0. open the run: take the directory's lock, build the envs, the learner, the buffer and the
///    logs, or restore them from `RUN_DIR/checkpoint/` with `resume`, checked before anything is
///    written (`Session::open`);
/// 1. collect one transition (`Session::collect`);
/// 2. update the learner (`Session::update`);
/// 3. evaluate the greedy policy when due (`Session::evaluate`);
/// 4. save a checkpoint when due (`Session::checkpoint`);
/// 5. stop at `total_steps`, at `stop_return` or on Ctrl-C, or when a step halts (a divergence),
///    always through `Session::finish`.
///
/// A fresh run refuses a directory that already holds one (see [`train_in`] for `--overwrite`);
/// a stop by signal is the error [`crate::train::Interrupted`] in the chain, which
/// [`crate::Error::from`] sorts out as [`crate::Error::Interrupted`].
pub fn train_with(opts: &RunConfig, reg: SharedRegularizer, resume: bool) -> Result<()> {
    let start = if resume { Start::Resume } else { Start::Fresh };
    train_in(opts, reg, start)
}

/// Steps 1-4 for every step from the first to `total_steps`, and why they stopped (after the
/// evaluation a stop cut short, when the run resumes from that stop).
fn run_steps(s: &mut Session, total_steps: usize) -> Step<End> {
    if s.eval_due {
        let (last, reached) = (s.first_step - 1, s.evaluate_due()?);
        if stop_requested() {
            return Ok(End::Interrupted(last));
        }
        if reached {
            return Ok(End::StopReturn(last));
        }
    }
    for t in s.first_step..=total_steps {
        s.collect(t)?;
        s.update(t)?;
        let reached = s.evaluate(t)?;
        s.checkpoint(t, reached)?;
        if reached {
            return Ok(End::StopReturn(t));
        }
        if stop_requested() {
            return Ok(End::Interrupted(t));
        }
    }
    Ok(End::TotalSteps)
}
