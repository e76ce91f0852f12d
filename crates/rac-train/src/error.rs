//! What ends a rac-train command other than success, typed: [`Error`]. The command line's entry
//! point ([`crate::cli::run`]) and a sweep's run of one point ([`crate::sweep::run_one`]) return
//! it, and `main.rs` maps each kind to its exit code in one `match`. Inside the library the
//! errors are `anyhow` chains, each step adding what it was doing, and the library's training
//! entry points (`train::train`, `train_in`, `train_with`) keep returning `anyhow::Result`, so
//! that a crate of one's own calls them with `?` whatever its error type; an entry point (or
//! such a caller) sorts a chain into its kind once, with `Error::from`.

use crate::out::OutputClosed;
use crate::train::Interrupted;

/// How a command ended, if not in success.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A signal stopped the run (or the population) after its checkpoint: resumable (exit 3,
    /// [`crate::train::EXIT_INTERRUPTED`]); the message says how to continue.
    #[error(transparent)]
    Interrupted(Interrupted),
    /// The reader of standard output went away (`rac-train envs | head -1`): nothing is wrong
    /// (exit 0, no message).
    #[error(transparent)]
    OutputClosed(OutputClosed),
    /// Anything else: bad input (a setting, a file, a run directory in the wrong state) or a
    /// failed run, with a message that names the problem and the fix, its causes chained
    /// (exit 2).
    #[error(transparent)]
    Failed(anyhow::Error),
}

impl From<anyhow::Error> for Error {
    fn from(err: anyhow::Error) -> Self {
        // An entry point's own typed error, carried through a chain by a caller.
        let err = match err.downcast::<Error>() {
            Ok(e) => return e,
            Err(err) => err,
        };
        let err = match err.downcast::<Interrupted>() {
            Ok(i) => return Error::Interrupted(i),
            Err(err) => err,
        };
        match err.downcast::<OutputClosed>() {
            Ok(o) => Error::OutputClosed(o),
            Err(err) => Error::Failed(err),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use anyhow::Context;

    #[test]
    fn a_chain_is_sorted_by_what_ended_it_even_under_context() {
        let stopped = Interrupted {
            step: 7,
            run_dir: "runs/x".into(),
            population: false,
        };
        let wrapped = Err::<(), _>(anyhow::Error::new(stopped.clone()))
            .context("while training")
            .unwrap_err();
        assert!(matches!(Error::from(wrapped), Error::Interrupted(i) if i == stopped));
        let closed = anyhow::Error::new(OutputClosed).context("listing the envs");
        assert!(matches!(Error::from(closed), Error::OutputClosed(_)));
        let failed = Error::from(anyhow::anyhow!("tau must be in (0, 1]").context("the run"));
        match failed {
            Error::Failed(e) => {
                assert_eq!(e.to_string(), "the run");
                assert_eq!(
                    e.chain().nth(1).unwrap().to_string(),
                    "tau must be in (0, 1]"
                );
            }
            other => panic!("{other:?}"),
        }
    }
}
