//! Lambda sensitivity: the final return against lambda, one line per (env, regularizer), and
//! the best lambda of each (the highest mean final return over seeds).

use super::band::Band;
use super::group::Group;
use super::tables::{pm, return_digits};
use crate::chart::{Panel, Series};
use crate::stats::{mean, sample_std};
use std::collections::BTreeMap;
use std::fmt::Write as _;

/// A lambda and the final returns of its seeds.
struct LambdaPoint {
    lambda: f64,
    finals: Vec<f64>,
    mean: f64,
}

/// The points of each (env, reg), lambdas in increasing order; `auto` and other non-numeric
/// lambdas are left out, and so are lambdas at which every run diverged (see [`diverged`]).
fn by_reg<'a>(groups: &'a [Group]) -> BTreeMap<(&'a str, &'a str), Vec<LambdaPoint>> {
    let mut map: BTreeMap<(&str, &str), Vec<LambdaPoint>> = BTreeMap::new();
    for g in groups {
        let (Ok(lambda), finals) = (g.lambda.parse::<f64>(), g.finals()) else {
            continue;
        };
        if finals.is_empty() || g.all_diverged() {
            continue;
        }
        map.entry((g.env.as_str(), g.reg.as_str()))
            .or_default()
            .push(LambdaPoint {
                lambda,
                mean: mean(&finals),
                finals,
            });
    }
    for points in map.values_mut() {
        points.sort_by(|a, b| a.lambda.total_cmp(&b.lambda));
    }
    map
}

/// One panel per env: final return (the mean over seeds, `band` shaded) against lambda on a
/// log axis; `label` names the returns. `None` if no (env, reg) has two lambdas or more.
pub fn panels(groups: &[Group], label: &str, band: Band) -> Option<Vec<Panel>> {
    let map = by_reg(groups);
    if !map.values().any(|p| p.len() >= 2) {
        return None;
    }
    let mut envs: Vec<&str> = map.keys().map(|(e, _)| *e).collect();
    envs.dedup();
    Some(
        envs.iter()
            .map(|env| Panel {
                title: format!("{env}: final return vs lambda ({})", band.short()),
                x_label: "lambda".into(),
                y_label: format!("final {label}"),
                x_log: true,
                y_log: false,
                series: map
                    .iter()
                    .filter(|((e, _), _)| e == env)
                    .map(|((_, reg), pts)| Series {
                        name: reg.to_string(),
                        points: pts.iter().map(|p| (p.lambda, p.mean)).collect(),
                        dashed: false,
                        band: pts
                            .iter()
                            .map(|p| {
                                let (lo, hi) = band.at(&p.finals);
                                (p.lambda, lo, hi)
                            })
                            .collect(),
                    })
                    .collect(),
            })
            .collect(),
    )
}

/// The numeric lambdas of each (env, reg) at which every run diverged (a non-finite loss).
fn diverged<'a>(groups: &'a [Group]) -> BTreeMap<(&'a str, &'a str), Vec<f64>> {
    let mut map: BTreeMap<(&str, &str), Vec<f64>> = BTreeMap::new();
    for g in groups.iter().filter(|g| g.all_diverged()) {
        if let Ok(lambda) = g.lambda.parse::<f64>() {
            map.entry((g.env.as_str(), g.reg.as_str()))
                .or_default()
                .push(lambda);
        }
    }
    map
}

/// The markdown table of the best lambda per (env, regularizer), its final return as mean ±
/// sample std over seeds (`-` for one seed), with the spread of the mean final return over the
/// lambdas tried (max - min: how sensitive the regularizer is to lambda).
/// Lambdas at which every run diverged are named in their own column and take no part in the
/// best lambda or the range; a regularizer that diverged at every lambda gets a row of `-`.
pub fn best_table(groups: &[Group]) -> String {
    let mut t = String::from(
        "| env | regularizer | best lambda | final return at best | lambdas tried | range of mean final return over lambdas | diverged at every seed |\n|---|---|---|---|---|---|---|\n",
    );
    let finite = by_reg(groups);
    let diverged = diverged(groups);
    let mut keys: Vec<(&str, &str)> = finite.keys().chain(diverged.keys()).copied().collect();
    keys.sort();
    keys.dedup();
    for key in keys {
        let (env, reg) = key;
        let pts = finite.get(&key).map_or(&[][..], |p| p.as_slice());
        let lost = diverged.get(&key).map_or(&[][..], |l| l.as_slice());
        let lost = if lost.is_empty() {
            "-".to_string()
        } else {
            let l: Vec<String> = lost.iter().map(|l| format!("{l}")).collect();
            l.join(", ")
        };
        let Some(best) = pts.iter().max_by(|a, b| a.mean.total_cmp(&b.mean)) else {
            let _ = writeln!(t, "| {env} | {reg} | - | - | - | - | {lost} |");
            continue;
        };
        let lo = pts.iter().map(|p| p.mean).fold(f64::INFINITY, f64::min);
        let tried: Vec<String> = pts.iter().map(|p| format!("{}", p.lambda)).collect();
        let range = if pts.len() < 2 {
            "-".to_string()
        } else {
            let range = best.mean - lo;
            format!("{range:.0$}", return_digits(range))
        };
        let _ = writeln!(
            t,
            "| {env} | {reg} | {} | {} | {} | {range} | {lost} |",
            best.lambda,
            pm(
                best.mean,
                sample_std(&best.finals),
                return_digits(best.mean)
            ),
            tried.join(", "),
        );
    }
    t
}

#[cfg(test)]
mod tests {
    use super::super::group::group;
    use super::super::runs::Run;
    use super::super::runs::RunInfo;
    use super::*;
    use crate::train::{Finished, Reason};

    fn run(reg: &str, lambda: f64, seed: u64, last: f64) -> Run {
        Run {
            config: RunInfo {
                env: "Hopper".into(),
                reg: reg.into(),
                lambda: lambda.into(),
                seed,
                eval_every: 5000,
            },
            eval: vec![(5000, 0.0), (10000, last)],
            sps: None,
            finished: None,
            numerics: None,
            settings: Default::default(),
            dir: std::path::PathBuf::new(),
        }
    }

    #[test]
    fn the_best_lambda_and_the_range_over_lambdas_are_read_off_the_final_returns() {
        let runs = vec![
            run("tsallis", 0.1, 0, 300.0),
            run("tsallis", 0.1, 1, 320.0),
            run("tsallis", 1.0, 0, 100.0),
            run("tsallis", 1.0, 1, 140.0),
            run("shannon", 0.01, 0, 50.0),
            run("shannon", 0.01, 1, 70.0),
            run("shannon", 0.1, 0, 200.0),
            run("shannon", 0.1, 1, 200.0),
        ];
        let groups = group(&runs);
        let table = best_table(&groups);
        // tsallis: means 310 (0.1) and 120 (1): best 0.1, sample std over seeds
        // 20 / sqrt(2) = 14.1, range 190. shannon: 60 and 200: best 0.1, std 0, range 140.
        assert!(
            table.contains("| Hopper | tsallis | 0.1 | 310.0 ± 14.1 | 0.1, 1 | 190.0 |"),
            "{table}"
        );
        assert!(
            table.contains("| Hopper | shannon | 0.1 | 200.0 ± 0.0 | 0.01, 0.1 | 140.0 | - |"),
            "{table}"
        );
        // exp diverged at both seeds of lambda 1 (its last evaluations would make it the best)
        // and at one seed of 0.1: 0.1 is its best, 1 is named as diverged.
        let diverged = |mut r: Run, step| {
            r.finished = Some(Finished {
                step,
                reason: Reason::NonFinite,
            });
            r
        };
        let mut runs = runs;
        runs.extend([
            run("exp", 0.1, 0, 30.0),
            diverged(run("exp", 0.1, 1, 10.0), 7000),
            diverged(run("exp", 1.0, 0, 900.0), 5000),
            diverged(run("exp", 1.0, 1, 900.0), 6000),
            diverged(run("cos", 1.0, 0, 5.0), 5000),
        ]);
        let groups = group(&runs);
        let table = best_table(&groups);
        assert!(
            table.contains("| Hopper | exp | 0.1 | 20.0 ± 14.1 | 0.1 | - | 1 |"),
            "{table}"
        );
        assert!(
            table.contains("| Hopper | cos | - | - | - | - | 1 |"),
            "{table}"
        );
        let exp01 = groups.iter().find(|g| g.reg == "exp" && g.lambda == "0.1");
        assert_eq!(exp01.unwrap().diverged_label(), "1/2 after step 7000");
        let tsallis = groups.iter().find(|g| g.reg == "tsallis").unwrap();
        assert_eq!(tsallis.diverged_label(), "-");
        let panels =
            panels(&groups, "greedy eval return", Band::Std).expect("two lambdas per regularizer");
        assert_eq!(panels.len(), 1);
        let tsallis = panels[0]
            .series
            .iter()
            .find(|s| s.name == "tsallis")
            .unwrap();
        assert_eq!(tsallis.points, vec![(0.1, 310.0), (1.0, 120.0)]);
        assert!(panels[0].x_log);
        // The band: +- the sample std of 300 and 320 at lambda 0.1.
        let s = 20.0 / 2f64.sqrt();
        let (l, lo, hi) = tsallis.band[0];
        assert!(l == 0.1 && (lo - (310.0 - s)).abs() < 1e-9 && (hi - (310.0 + s)).abs() < 1e-9);
        // One lambda per regularizer: nothing to plot, no range.
        assert!(panels_of_one_lambda().is_none());
        let one = vec![run("tsallis", 0.1, 0, 1.0)];
        assert!(best_table(&group(&one)).contains("| 0.1 | 1.00 ± - | 0.1 | - |"));
    }

    fn panels_of_one_lambda() -> Option<Vec<Panel>> {
        let runs = vec![run("tsallis", 0.1, 0, 1.0), run("shannon", 0.2, 0, 2.0)];
        panels(&group(&runs), "greedy eval return", Band::Ci)
    }
}
