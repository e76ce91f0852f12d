//! One budget per comparison: `rac-train plot` names the runs that end before the others of
//! their env (a plot made while a sweep runs, or a run given fewer steps), so that a final
//! return read at a smaller budget does not pass as one of the others'.

use super::runs::Run;
use crate::train::Reason;

/// Per env, the runs that end before the last step another run of the env reached, as one
/// note per env: unfinished ones (no `finished.json`: still training, or cut; a plot made while
/// a sweep runs) and ones finished at a smaller `total_steps`. Their final return and AUC are
/// read at a smaller budget than the others', so the note names them and the `--min-steps`
/// that leaves them out. A run that diverged or reached `stop_return` ended early as an
/// outcome of its setting and is not named.
pub fn behind(runs: &[Run]) -> Vec<String> {
    let mut envs: std::collections::BTreeMap<&str, Vec<&Run>> = Default::default();
    for r in runs {
        envs.entry(r.config.env.as_str()).or_default().push(r);
    }
    envs.into_iter()
        .filter_map(|(env, runs)| {
            let last = runs.iter().map(|r| r.reached()).max()?;
            let short: Vec<String> = runs
                .iter()
                .filter(|r| r.reached() < last)
                .filter_map(|r| {
                    let how = match r.finished.map(|f| f.reason) {
                        None => "unfinished",
                        Some(Reason::TotalSteps) => "finished",
                        Some(Reason::StopReturn | Reason::NonFinite) => return None,
                    };
                    Some(format!(
                        "{} lambda={} seed {} at step {} ({how})",
                        r.config.reg,
                        r.lambda_label(),
                        r.config.seed,
                        r.reached()
                    ))
                })
                .collect();
            (!short.is_empty()).then(|| {
                format!(
                    "{} {env} runs end before step {last}, which other {env} runs reached: {}; their final return and AUC are read at their own last step, a smaller budget: pass --min-steps {last} to leave them out, or let them train to {last}",
                    short.len(),
                    short.join(", ")
                )
            })
        })
        .collect()
}
