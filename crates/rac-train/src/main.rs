//! `rac-train`: the rac command line (see the library's doc).

use std::process::ExitCode;

use clap::Parser;
use rac_train::{cli, note, Error};

/// Each way a command ends, and its exit code (the one place that maps them).
fn main() -> ExitCode {
    let args = cli::Cli::parse();
    match cli::run(args) {
        Ok(()) => ExitCode::SUCCESS,
        // The reader of stdout went away (`rac-train envs | head -1`): nothing is wrong.
        Err(Error::OutputClosed(_)) => ExitCode::SUCCESS,
        Err(Error::Interrupted(stopped)) => {
            note!("{stopped}");
            ExitCode::from(rac_train::train::EXIT_INTERRUPTED)
        }
        Err(Error::Failed(err)) => {
            note!("error: {err}");
            for cause in err.chain().skip(1) {
                note!("  caused by: {cause}");
            }
            ExitCode::from(2)
        }
    }
}
