//! The panels of `curves*.png`: each group's mean curve over seeds with its band.
//!
//! Greedy and training curves get one panel per env (two columns), a curve per regularizer and
//! lambda. [`Curve::Paper`] gets the layout of the paper's Figures 2 and 5: a row per lambda
//! (ascending) and a column per env in the paper's order (Ant, Walker2d, Hopper, HalfCheetah,
//! then any other env by name), a curve per regularizer; a cell of the grid with no runs is an
//! empty panel that says so, so that every column stays one env. A regularizer has one colour
//! in every panel (the legend's seed count does not pick it: [`crate::chart::Series::name`]).

use super::group::Group;
use super::{Band, Curve};
use crate::chart::{Panel, Series};

/// The envs in the order of the panels of the paper's Figures 2 and 5.
const PAPER_ORDER: [&str; 4] = ["Ant", "Walker2d", "Hopper", "HalfCheetah"];

/// The panels of `groups`' curves and the number of columns to draw them in.
pub fn panels(groups: &[Group], smooth: usize, curve: Curve, band: Band) -> (Vec<Panel>, usize) {
    let panel = |title: String, members: Vec<&Group>, with_lambda: bool| Panel {
        title,
        x_label: "env steps".into(),
        y_label: curve.label().into(),
        x_log: false,
        y_log: false,
        series: members
            .into_iter()
            .map(|g| series(g, smooth, band, with_lambda))
            .collect(),
    };
    if curve != Curve::Paper {
        let envs = sorted(groups.iter().map(|g| g.env.clone()), |e| e.clone());
        let panels = envs
            .iter()
            .map(|env| {
                let members = groups.iter().filter(|g| &g.env == env).collect();
                panel(
                    format!("{env} (mean over seeds; {})", band.describe()),
                    members,
                    true,
                )
            })
            .collect();
        return (panels, 2);
    }
    let envs = sorted(groups.iter().map(|g| g.env.clone()), |e| paper_rank(e));
    let lambdas = sorted(groups.iter().map(|g| g.lambda.clone()), |l| lambda_rank(l));
    let mut panels = Vec::new();
    for lambda in &lambdas {
        for env in &envs {
            let members: Vec<&Group> = groups
                .iter()
                .filter(|g| &g.env == env && &g.lambda == lambda)
                .collect();
            let title = match members.is_empty() {
                true => format!("{env} lambda={lambda}: no runs"),
                false => format!(
                    "{env} lambda={lambda} (mean over seeds; {})",
                    band.describe()
                ),
            };
            panels.push(panel(title, members, false));
        }
    }
    (panels, envs.len())
}

/// One group's curve: the mean over seeds and the band, named by its regularizer (and its
/// lambda where the panel holds several) and its seed count.
fn series(g: &Group, smooth: usize, band: Band, with_lambda: bool) -> Series {
    let points = g.curve(smooth);
    Series {
        name: match with_lambda {
            true => format!("{} lambda={} ({})", g.reg, g.lambda, seeds(g.runs.len())),
            false => format!("{} ({})", g.reg, seeds(g.runs.len())),
        },
        points: points
            .iter()
            .map(|(s, v)| (*s, crate::stats::mean(v)))
            .collect(),
        dashed: false,
        band: points
            .iter()
            .map(|(s, v)| {
                let (lo, hi) = band.at(v);
                (*s, lo, hi)
            })
            .collect(),
    }
}

/// The distinct `items`, ordered by `rank`.
fn sorted<K: PartialOrd>(
    items: impl Iterator<Item = String>,
    rank: impl Fn(&String) -> K,
) -> Vec<String> {
    let mut v: Vec<String> = items.collect();
    v.sort();
    v.dedup();
    v.sort_by(|a, b| {
        rank(a)
            .partial_cmp(&rank(b))
            .unwrap_or(std::cmp::Ordering::Equal)
    });
    v
}

/// An env's place in the paper's figures: its index there, other envs after them by name.
fn paper_rank(env: &str) -> (usize, String) {
    let at = PAPER_ORDER.iter().position(|e| *e == env);
    (at.unwrap_or(PAPER_ORDER.len()), env.to_string())
}

/// A lambda label's place: numeric labels ascending, others (`auto`) after them by name.
fn lambda_rank(label: &str) -> (f64, String) {
    (
        label.parse::<f64>().unwrap_or(f64::INFINITY),
        label.to_string(),
    )
}

/// "1 seed", "2 seeds".
fn seeds(n: usize) -> String {
    match n {
        1 => "1 seed".into(),
        n => format!("{n} seeds"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn legend_counts_seeds_in_english() {
        assert_eq!([seeds(1), seeds(2)], ["1 seed", "2 seeds"]);
    }

    #[test]
    fn the_paper_layout_is_a_row_per_lambda_and_a_column_per_env_with_empty_cells_named() {
        let group = |env: &str, reg: &str, lambda: &str| Group {
            env: env.into(),
            reg: reg.into(),
            lambda: lambda.into(),
            runs: Vec::new(),
        };
        let groups = [
            group("Hopper", "shannon", "0.01"),
            group("Ant", "tsallis", "0.1"),
            group("Ant", "shannon", "0.1"),
        ];
        let (paper, cols) = panels(&groups, 1, Curve::Paper, Band::Std);
        assert_eq!(cols, 2);
        let titles: Vec<&str> = paper.iter().map(|p| p.title.as_str()).collect();
        assert_eq!(
            titles,
            [
                "Ant lambda=0.01: no runs",
                "Hopper lambda=0.01 (mean over seeds; shaded: +- 1 sample std)",
                "Ant lambda=0.1 (mean over seeds; shaded: +- 1 sample std)",
                "Hopper lambda=0.1: no runs",
            ]
        );
        let names: Vec<&str> = paper[2].series.iter().map(|s| s.name.as_str()).collect();
        assert_eq!(names, ["tsallis (0 seeds)", "shannon (0 seeds)"]);
        // The other curves keep a panel per env, two columns, lambda in the legend.
        let (train, cols) = panels(&groups, 1, Curve::Train, Band::Ci);
        assert_eq!((train.len(), cols), (2, 2));
        assert_eq!(train[0].series[0].name, "tsallis lambda=0.1 (0 seeds)");
    }

    #[test]
    fn the_paper_layout_orders_envs_as_its_figures_and_lambdas_ascending() {
        let envs = ["HalfCheetah", "Pendulum", "Ant", "Hopper", "Walker2d"];
        let envs = sorted(envs.iter().map(|e| e.to_string()), |e| paper_rank(e));
        assert_eq!(
            envs,
            ["Ant", "Walker2d", "Hopper", "HalfCheetah", "Pendulum"]
        );
        let lambdas = ["1", "auto", "0.1", "0.01", "0.1"];
        let lambdas = sorted(lambdas.iter().map(|l| l.to_string()), |l| lambda_rank(l));
        assert_eq!(lambdas, ["0.01", "0.1", "1", "auto"]);
    }
}
