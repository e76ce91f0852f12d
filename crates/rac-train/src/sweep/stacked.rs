//! A population trained as one stack (`--stacked`): the members not finished yet, fresh or
//! resumed, trained together by [`crate::train::train_stacked`] in this process. The sweep's
//! skip-or-resume logic is the separate population's: finished members are skipped, the others
//! start or resume, and a diverged member is a result.

use super::exec::{settle, start_of};
use super::Sweep;
use crate::train::{RunConfig, StackedMember};
use anyhow::Result;

/// Trains the members of `sweep` not done yet as one stack; each member's outcome by index.
pub fn train_stacked(sweep: &Sweep) -> Result<Vec<(usize, Result<(), crate::Error>)>> {
    let mut todo = Vec::new();
    for (i, point) in sweep.points.iter().enumerate() {
        if let Some(start) = start_of(point)? {
            todo.push((i, start));
        }
    }
    if todo.is_empty() {
        return Ok(Vec::new());
    }
    let configs: Vec<&RunConfig> = todo.iter().map(|&(i, _)| &sweep.points[i].config).collect();
    // One process holds every member's networks and buffer at once.
    crate::train::check_population_memory(&configs, configs.len())?;
    let members = todo
        .iter()
        .map(|&(i, start)| {
            let opts = &sweep.points[i].config;
            Ok(StackedMember {
                opts,
                reg: crate::spec::parse_regularizer(&opts.reg)?,
                start,
            })
        })
        .collect::<Result<Vec<_>>>()?;
    crate::note!(
        "population {}: {} members, {} to train, stacked in one update",
        sweep.file.display(),
        sweep.points.len(),
        members.len()
    );
    let outcomes = crate::train::train_stacked(&members)?;
    Ok(todo
        .iter()
        .zip(outcomes)
        .map(|(&(i, _), result)| {
            (
                i,
                settle(&sweep.points[i], result).map_err(crate::Error::from),
            )
        })
        .collect())
}
