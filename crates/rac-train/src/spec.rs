//! The regularizer and lambda a user gives (`--reg SPEC`, `--lambda X`) and the counts of the
//! command line, parsed and checked with errors that say how to fix the input; shared by
//! training, the tabular tools, sweeps and plot.

use anyhow::{bail, Result};
use rac_core::regularizer::{parse_spec, RegularizerExt, SharedRegularizer};

/// Parses a spec and checks Assumptions 1 and 2, with errors that say how to fix the input.
pub fn parse_regularizer(spec: &str) -> Result<SharedRegularizer> {
    let reg = parse_spec(spec).map_err(|e| {
        anyhow::anyhow!(
            "--reg {spec:?}: {e}\n  examples: shannon, tsallis(k=0.5, q=2), cos(theta=1.2), \
             0.5*tsallis + shannon, min(shannon, tsallis(k=2))"
        )
    })?;
    reg.validate()?;
    Ok(reg)
}

/// Rejects lambda <= 0 (or non-finite) with a clear message.
pub fn check_lambda(lambda: f64) -> Result<()> {
    if !(lambda > 0.0 && lambda.is_finite()) {
        bail!(
            "--lambda must be a finite number > 0, got {lambda} (lambda -> 0 is the unregularized \
             MDP; try --lambda 0.1)"
        );
    }
    Ok(())
}

/// A count (`--jobs`, `--population`, `--smooth`, ...): a whole number of at least 1.
pub fn positive_count(text: &str) -> Result<usize, String> {
    match text.trim().parse::<usize>() {
        Ok(n) if n >= 1 => Ok(n),
        _ => Err(format!("{text}: want a whole number of at least 1, e.g. 4")),
    }
}
