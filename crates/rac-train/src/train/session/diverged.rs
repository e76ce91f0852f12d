//! Stopping a run whose training went non-finite (a NaN or infinite loss, a non-finite action
//! or weight) without losing its last good checkpoint.

use crate::train::checkpoint;
use crate::train::logs::finished::{write_finished, Reason};
use crate::train::session::progress::Progress;
use anyhow::{anyhow, Result};
use rac_envs::Action;
use std::path::Path;

/// `Err` naming the action if the policy's action has a NaN or infinite component.
pub fn check_action(action: &Action) -> Result<()> {
    match action {
        Action::Continuous(a) if a.iter().any(|x| !x.is_finite()) => {
            Err(anyhow!("the policy's action {a:?} is not finite"))
        }
        _ => Ok(()),
    }
}

/// Ends a run that diverged at step `t` (`cause` says how) and returns the error to report.
/// `saved` is given for a refused update (a non-finite loss changes nothing) whose learner
/// still holds finite weights: the outcome of writing that state as the checkpoint of step
/// `t - 1`, the state the failure came from (the caller flushed the logs first). Otherwise
/// (broken weights: a non-finite action, or a weight itself) the last checkpoint (`last_saved`)
/// is kept as it was. `finished.json` records `non_finite`, so a sweep counts the run as a
/// result. The progress bar is closed first.
pub fn stop_diverged(
    progress: &Progress,
    run_dir: &Path,
    saved: Option<Result<()>>,
    t: usize,
    last_saved: Option<usize>,
    cause: anyhow::Error,
) -> anyhow::Error {
    progress.finish();
    let dir = checkpoint::checkpoint_dir(run_dir);
    let resume = format!("resume with --resume {}", run_dir.display());
    let kept = match (saved, last_saved) {
        (Some(Err(e)), _) => return e.context(format!("step {t}: training diverged ({cause:#})")),
        (Some(Ok(())), _) => format!(
            "the state before this step (step {}) is saved in {} ({resume})",
            t - 1,
            dir.display()
        ),
        (None, Some(step)) => format!(
            "the networks of this step cannot be saved, so the checkpoint of step {step} in {} is kept as it was ({resume})",
            dir.display()
        ),
        (None, None) => "the networks of this step cannot be saved and no checkpoint was saved before (a smaller --checkpoint-every keeps one)".to_string(),
    };
    if let Err(e) = write_finished(run_dir, t - 1, Reason::NonFinite) {
        return e.context(format!("step {t}: training diverged ({cause:#})"));
    }
    cause.context(format!(
        "step {t}: training stopped; {kept}. A lower --lr, another --lambda or another regularizer may avoid it"
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn non_finite_actions_are_named() {
        assert!(check_action(&Action::Continuous(vec![0.5, -1.0])).is_ok());
        assert!(check_action(&Action::Discrete(3)).is_ok());
        for bad in [f64::NAN, f64::INFINITY] {
            let msg = check_action(&Action::Continuous(vec![0.0, bad]))
                .unwrap_err()
                .to_string();
            assert!(msg.contains("is not finite"), "{msg}");
        }
    }
}
