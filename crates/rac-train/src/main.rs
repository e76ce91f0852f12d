//! `rac-train`: the rac command line (see the library's doc).

use std::process::ExitCode;

use clap::Parser;
use rac_train::cli;

fn main() -> ExitCode {
    let args = cli::Cli::parse();
    match cli::run(args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(err)
            if err
                .downcast_ref::<rac_train::train::Interrupted>()
                .is_some() =>
        {
            eprintln!("{err}");
            ExitCode::from(rac_train::train::EXIT_INTERRUPTED)
        }
        Err(err) => {
            eprintln!("error: {err}");
            for cause in err.chain().skip(1) {
                eprintln!("  caused by: {cause}");
            }
            ExitCode::from(2)
        }
    }
}
