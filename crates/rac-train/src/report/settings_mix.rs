//! One setting per comparison, besides the regularizer and lambda: `rac-train plot` names (on
//! stderr and in `summary.md`) every group whose runs differ in a setting that defines a run
//! (`lr`, `hidden`, `batch_size`, ...: the `fixed_on_resume` rows of the settings table,
//! [`super::runs::Run::settings`]) and every regularizer whose runs differ from its baseline's
//! in one, with the `--split KEY` that compares them apart. Averaging runs of two learning
//! rates as one setting, or crediting the regularizer with what a larger network did, is what
//! these notes keep from passing unseen. A key a run's `config.json` lacks is not compared for
//! it; the `--split` key is the difference the plot asks for and is not named.

use super::group::{against_baseline, Group};
use std::collections::BTreeMap;

/// Each key's values over `runs` with their run counts, for the keys with two or more values.
fn differing(runs: &[&super::runs::Run], skip: Option<&str>) -> Vec<String> {
    let mut values: BTreeMap<&str, BTreeMap<&str, usize>> = BTreeMap::new();
    for r in runs {
        for (k, v) in &r.settings {
            *values.entry(k).or_default().entry(v).or_default() += 1;
        }
    }
    values
        .into_iter()
        .filter(|(k, vs)| vs.len() > 1 && Some(*k) != skip)
        .map(|(k, vs)| {
            let vs: Vec<String> = vs.iter().map(|(v, n)| format!("{v}: {n} runs")).collect();
            format!("{k} ({})", vs.join(", "))
        })
        .collect()
}

/// The value every run of `g` that records `key` has, if they agree.
fn shared<'a>(g: &'a Group, key: &str) -> Option<&'a str> {
    let mut values = g.runs.iter().filter_map(|r| r.settings.get(key));
    let first = values.next()?;
    values.all(|v| v == first).then_some(first.as_str())
}

/// The notes: one per group that mixes settings, one per comparison with `baseline` whose two
/// sides differ in a setting they each share; empty when none does.
pub fn notes(groups: &[Group], baseline: &str, split: Option<&str>) -> Vec<String> {
    let mut found = Vec::new();
    for g in groups {
        let keys = differing(&g.runs, split);
        if !keys.is_empty() {
            let names: Vec<&str> = keys
                .iter()
                .map(|k| k.split(' ').next().unwrap_or(k))
                .collect();
            found.push(format!(
                "{} {} lambda={} averages runs of different settings: {}; pass --split {} to see them apart",
                g.env,
                g.reg,
                g.lambda,
                keys.join(", "),
                names[0]
            ));
        }
    }
    for (g, base) in against_baseline(groups, baseline) {
        let keys: Vec<String> = g
            .runs
            .iter()
            .flat_map(|r| r.settings.keys())
            .filter(|k| Some(k.as_str()) != split)
            .collect::<std::collections::BTreeSet<_>>()
            .into_iter()
            .filter_map(|k| match (shared(g, k), shared(base, k)) {
                (Some(a), Some(b)) if a != b => Some(format!("{k} ({a} against {b})")),
                _ => None,
            })
            .collect();
        if !keys.is_empty() {
            found.push(format!(
                "{} lambda={}: {} differs from {baseline} in more than the regularizer: {}; the comparison is of both",
                g.env,
                g.lambda,
                g.reg,
                keys.join(", ")
            ));
        }
    }
    found
}
