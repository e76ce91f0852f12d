//! The training loop (see the module doc of `train`): checks, then a [`Session`] stepped to its
//! end.

use super::config::RunConfig;
use super::env::make_env;
use super::run_dir::Start;
use super::session::{End, Session, Step};
use super::stop::{install_stop_handler, stop_requested};
use crate::spec::{check_lambda, parse_regularizer};
use anyhow::{bail, Result};
use rac_core::{RegularizerExt, SharedRegularizer};

/// Settings that must be positive, at least 1 or in range, checked before anything is built.
fn validate(opts: &RunConfig) -> Result<Option<f64>> {
    let fixed_lambda = opts.lambda.fixed()?;
    if let Some(lambda) = fixed_lambda {
        check_lambda(lambda)?;
    }
    if fixed_lambda.is_none() && !(opts.lambda_init > 0.0 && opts.lambda_init.is_finite()) {
        bail!("lambda_init must be > 0 (got {})", opts.lambda_init);
    }
    let counts = [
        ("total_steps", opts.total_steps),
        ("eval_every", opts.eval_every),
        ("eval_episodes", opts.eval_episodes),
        ("eval_batch", opts.eval_batch),
        ("batch_size", opts.batch_size),
        ("buffer_size", opts.buffer_size),
        ("checkpoint_every", opts.checkpoint_every),
        ("train_freq", opts.train_freq),
        ("gradient_steps", opts.gradient_steps),
        (
            "target_update_interval",
            opts.target_update_interval as usize,
        ),
        ("sync_every", opts.sync_every as usize),
    ];
    if let Some((name, _)) = counts.iter().find(|(_, v)| *v == 0) {
        bail!("{name} must be at least 1 (--{})", name.replace('_', "-"));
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
    if !(opts.adam_eps > 0.0 && opts.adam_eps.is_finite()) {
        bail!("adam_eps must be > 0 (got {})", opts.adam_eps);
    }
    if !(opts.tau > 0.0 && opts.tau <= 1.0) {
        bail!("tau must be in (0, 1] (got {})", opts.tau);
    }
    if !(0.0..=1.0).contains(&opts.gamma) {
        bail!(
            "gamma must be in [0, 1] (got {}; SAC's is 0.99)",
            opts.gamma
        );
    }
    if !(opts.lr > 0.0 && opts.lr.is_finite()) {
        bail!(
            "lr must be a finite number > 0 (got {}; SAC's is 3e-4)",
            opts.lr
        );
    }
    if opts.hidden.is_empty() || opts.hidden.contains(&0) {
        bail!(
            "hidden must be one or more layer sizes >= 1 (got {:?}), e.g. --hidden 256,256",
            opts.hidden
        );
    }
    if opts.lambda_target.is_some_and(|t| !t.is_finite()) {
        bail!(
            "lambda_target must be a finite number (got {:?})",
            opts.lambda_target
        );
    }
    if !(opts.logit_decay >= 0.0 && opts.logit_decay.is_finite()) {
        bail!(
            "logit_decay must be a finite number >= 0 (got {}; the default is 0.01, 0 turns it off)",
            opts.logit_decay
        );
    }
    if opts.stop_return.is_some_and(|r| r.is_nan()) {
        bail!("stop_return must be a number (got NaN), e.g. --stop-return 475");
    }
    if !(opts.target_kappa > 0.0 && opts.target_kappa.is_finite()) {
        bail!(
            "target_kappa must be a finite number > 0 (got {})",
            opts.target_kappa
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
    let mut session = Session::open(opts, reg, fixed_lambda, start)?;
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
/// a stop by signal is the error [`super::Interrupted`].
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
