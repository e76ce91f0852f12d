//! One numerics per comparison: `rac-train plot` refuses to average or compare runs whose
//! numbers were computed by different code or kernels (`numerics.json`,
//! `crate::train::checkpoint::numerics`), naming the runs, unless `--allow-mixed-numerics` is given, in
//! which case the summary marks every affected row.
//!
//! Mixed, and refused: a group (one env, regularizer and lambda) whose runs carry two values
//! (a run without `numerics.json` counts as `unrecorded`, so recorded and unrecorded runs in one
//! group are mixed too); a regularizer and its baseline whose values differ but name the same
//! program (`rac-1/...` against `rac-2/...`, or against the same version on other kernels).
//! Not mixed: two programs (`rac-1/...` against another program's `sb3-...` runs, or against
//! `unrecorded` runs): a comparison between programs, which the row's numerics name.

use super::group::{against_baseline, Group, UNRECORDED};
use anyhow::{bail, Result};

/// The program of a numerics value: its text before the first `-` (`rac` of `rac-1/flex-...`).
fn program(numerics: &str) -> &str {
    numerics.split('-').next().unwrap_or(numerics)
}

/// The groups and comparisons of `groups` (against `baseline`) that mix numerics, one line
/// each naming the runs; empty when none does.
pub fn mixed(groups: &[Group], baseline: &str) -> Vec<String> {
    let mut found = Vec::new();
    for g in groups {
        if g.numerics().starts_with("mixed: ") {
            let runs: Vec<String> = g
                .runs
                .iter()
                .map(|r| {
                    format!(
                        "{} ({})",
                        r.dir.display(),
                        r.numerics.as_deref().unwrap_or(UNRECORDED)
                    )
                })
                .collect();
            found.push(format!(
                "{} {} lambda={}: {}",
                g.env,
                g.reg,
                g.lambda,
                runs.join(", ")
            ));
        }
    }
    for (g, base) in against_baseline(groups, baseline) {
        let (a, b) = (g.numerics(), base.numerics());
        if a != b
            && !a.starts_with("mixed: ")
            && !b.starts_with("mixed: ")
            && program(&a) == program(&b)
            && a != UNRECORDED
        {
            let dir = |g: &Group| {
                g.runs
                    .first()
                    .map(|r| r.dir.display().to_string())
                    .unwrap_or_default()
            };
            found.push(format!(
                "{} lambda={}: {} runs ({a}, e.g. {}) against {baseline} runs ({b}, e.g. {})",
                g.env,
                g.lambda,
                g.reg,
                dir(g),
                dir(base)
            ));
        }
    }
    found
}

/// Refuses mixed numerics unless `allow`; with `allow`, a note on stderr.
pub fn check(groups: &[Group], baseline: &str, allow: bool) -> Result<()> {
    let found = mixed(groups, baseline);
    if found.is_empty() {
        return Ok(());
    }
    if allow {
        crate::note!(
            "note: --allow-mixed-numerics: {} group(s) or comparison(s) mix numerics; their rows say so",
            found.len()
        );
        return Ok(());
    }
    bail!(
        "runs of different numerics would be averaged or compared ({}): re-run them with one \
         binary on one kind of CPU, or pass --allow-mixed-numerics to compare them anyway \
         (every affected row is marked)",
        found.join("; ")
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_program_is_the_text_before_the_first_dash() {
        assert_eq!(program("rac-1/flex-x86-64-v4"), "rac");
        assert_eq!(program("sb3-2.9.2/torch"), "sb3");
        assert_eq!(program(UNRECORDED), UNRECORDED);
    }
}
