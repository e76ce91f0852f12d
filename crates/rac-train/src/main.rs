//! `rac-train`: the rac command line.
//!
//! Today it holds the tabular tools (`rac-train tabular greedy|solve|figures`) and the env tools
//! (`rac-train envs [random|rollout]`), and training (`--env Pendulum --reg tsallis --lambda 0.1`;
//! continuous actions for now, see `train`).

mod chart;
mod cli;
mod envs;
mod report;
mod stats;
mod tabular;
mod train;

use std::process::ExitCode;

use clap::Parser;

fn main() -> ExitCode {
    let args = cli::Cli::parse();
    match cli::run(args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(err) => {
            eprintln!("error: {err}");
            for cause in err.chain().skip(1) {
                eprintln!("  caused by: {cause}");
            }
            ExitCode::from(2)
        }
    }
}
