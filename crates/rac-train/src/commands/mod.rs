//! The tool subcommands of `rac-train`: `tabular` (the paper's tabular results) and `envs` (the
//! environment tools). Training, `eval`, `sweep` and `plot` are library modules of their own
//! ([`crate::train`], [`crate::sweep`], [`crate::report`]).

pub mod envs;
pub mod tabular;
