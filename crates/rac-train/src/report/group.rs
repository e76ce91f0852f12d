//! Runs grouped by (env, regularizer, lambda), their curves averaged over seeds.

use super::runs::Run;
use std::collections::BTreeMap;

/// The numerics of a run without `numerics.json`.
pub const UNRECORDED: &str = "unrecorded";

/// The runs of one (env, reg, lambda) setting, one per seed.
pub struct Group<'a> {
    pub env: String,
    pub reg: String,
    pub lambda: String,
    pub runs: Vec<&'a Run>,
}

impl Group<'_> {
    /// The seeds of the runs, in the order of every per-run list here (ascending).
    pub fn seeds(&self) -> Vec<u64> {
        self.runs.iter().map(|r| r.config.seed).collect()
    }

    /// `(step, values)`: one value per run at each step every run has evaluated, after a
    /// trailing moving average of `smooth` evaluations within each run (1 = none).
    pub fn curve(&self, smooth: usize) -> Vec<(f64, Vec<f64>)> {
        let smoothed: Vec<BTreeMap<usize, f64>> = self
            .runs
            .iter()
            .map(|r| moving_average(&r.eval, smooth).into_iter().collect())
            .collect();
        let Some(first) = smoothed.first() else {
            return Vec::new();
        };
        first
            .keys()
            .filter(|s| smoothed.iter().all(|m| m.contains_key(s)))
            .map(|&s| (s as f64, smoothed.iter().map(|m| m[&s]).collect()))
            .collect()
    }

    /// Final return of each run (unsmoothed): its last point of the curve.
    pub fn finals(&self) -> Vec<f64> {
        self.runs
            .iter()
            .filter_map(|r| r.eval.last().map(|e| e.1))
            .collect()
    }

    /// Area under the curve of each run, divided by its step span (so: the average return over
    /// training, trapezoids between evaluations; the report's "AUC").
    pub fn mean_over_training(&self) -> Vec<f64> {
        self.runs
            .iter()
            .filter_map(|r| {
                let (first, last) = (r.eval.first()?, r.eval.last()?);
                if r.eval.len() < 2 {
                    return Some(first.1);
                }
                let area: f64 = r
                    .eval
                    .windows(2)
                    .map(|w| (w[1].0 - w[0].0) as f64 * (w[0].1 + w[1].1) / 2.0)
                    .sum();
                Some(area / (last.0 - first.0) as f64)
            })
            .collect()
    }

    /// The steps after which runs stopped on a non-finite loss, one per diverged run.
    pub fn diverged(&self) -> Vec<usize> {
        self.runs
            .iter()
            .filter_map(|r| r.diverged_after())
            .collect()
    }

    /// Every run stopped on a non-finite loss.
    pub fn all_diverged(&self) -> bool {
        self.runs.iter().all(|r| r.diverged_after().is_some())
    }

    /// `-`, or `k/n after step s1, s2` for the `k` of `n` runs that diverged.
    pub fn diverged_label(&self) -> String {
        let steps = self.diverged();
        if steps.is_empty() {
            return "-".into();
        }
        let steps: Vec<String> = steps.iter().map(|s| s.to_string()).collect();
        format!(
            "{}/{} after step {}",
            steps.len(),
            self.runs.len(),
            steps.join(", ")
        )
    }

    /// The numerics of the group's runs: the one value they share (`unrecorded` for runs
    /// without `numerics.json`), or `mixed: A (k runs), B (l runs)`.
    pub fn numerics(&self) -> String {
        let mut counts: BTreeMap<&str, usize> = BTreeMap::new();
        for r in &self.runs {
            *counts
                .entry(r.numerics.as_deref().unwrap_or(UNRECORDED))
                .or_default() += 1;
        }
        match counts.len() {
            0 => UNRECORDED.into(),
            1 => counts
                .keys()
                .next()
                .map(|k| k.to_string())
                .unwrap_or_default(),
            _ => {
                let parts: Vec<String> = counts
                    .iter()
                    .map(|(k, n)| format!("{k} ({n} run{})", if *n == 1 { "" } else { "s" }))
                    .collect();
                format!("mixed: {}", parts.join(", "))
            }
        }
    }

    /// The loop's steps/s of each run that logged it.
    pub fn sps(&self) -> Vec<f64> {
        self.runs.iter().filter_map(|r| r.sps).collect()
    }
}

/// Every group whose reg is not `baseline`, with the `baseline` group of its env and lambda
/// (a group whose setting has no baseline runs left out), in the order of `groups`.
pub fn against_baseline<'g, 'a>(
    groups: &'g [Group<'a>],
    baseline: &'g str,
) -> impl Iterator<Item = (&'g Group<'a>, &'g Group<'a>)> {
    groups
        .iter()
        .filter(move |g| g.reg != baseline)
        .filter_map(move |g| {
            let base = groups
                .iter()
                .find(|b| b.reg == baseline && b.env == g.env && b.lambda == g.lambda)?;
            Some((g, base))
        })
}

/// Trailing moving average over `k` points (`k <= 1`: the points themselves).
pub fn moving_average(points: &[(usize, f64)], k: usize) -> Vec<(usize, f64)> {
    let k = k.max(1);
    points
        .iter()
        .enumerate()
        .map(|(i, &(step, _))| {
            let window = &points[i + 1 - k.min(i + 1)..=i];
            let mean = window.iter().map(|p| p.1).sum::<f64>() / window.len() as f64;
            (step, mean)
        })
        .collect()
}

/// Groups `runs` by (env, reg, lambda), in a stable order (env, then reg, then lambda), the
/// runs of a group by seed (runs of the same seed in the order given).
pub fn group(runs: &[Run]) -> Vec<Group<'_>> {
    let mut map: BTreeMap<(String, String, String), Vec<&Run>> = BTreeMap::new();
    for run in runs {
        let key = (
            run.config.env.clone(),
            run.config.reg.clone(),
            run.lambda_label(),
        );
        map.entry(key).or_default().push(run);
    }
    for runs in map.values_mut() {
        runs.sort_by_key(|r| r.config.seed);
    }
    map.into_iter()
        .map(|((env, reg, lambda), runs)| Group {
            env,
            reg,
            lambda,
            runs,
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn moving_average_is_trailing() {
        let pts = [(1, 1.0), (2, 3.0), (3, 5.0)];
        assert_eq!(moving_average(&pts, 2), vec![(1, 1.0), (2, 2.0), (3, 4.0)]);
        assert_eq!(moving_average(&pts, 1), pts.to_vec());
    }
}
