//! `rac-train`: the rac command line (see the library's doc).

use std::process::ExitCode;

use clap::Parser;
use rac_train::{cli, note};

fn main() -> ExitCode {
    let args = cli::Cli::parse();
    match cli::run(args) {
        Ok(()) => ExitCode::SUCCESS,
        // The reader of stdout went away (`rac-train envs | head -1`): nothing is wrong.
        Err(err) if err.downcast_ref::<rac_train::out::OutputClosed>().is_some() => {
            ExitCode::SUCCESS
        }
        Err(err)
            if err
                .downcast_ref::<rac_train::train::Interrupted>()
                .is_some() =>
        {
            note!("{err}");
            ExitCode::from(rac_train::train::EXIT_INTERRUPTED)
        }
        Err(err) => {
            note!("error: {err}");
            for cause in err.chain().skip(1) {
                note!("  caused by: {cause}");
            }
            ExitCode::from(2)
        }
    }
}
