//! "Tsallis is also more stable since its shaded area is thinner than shannon" (Section 5.3).
//!
//! The statistic is the band's width itself: per cell, the mean over the training curve's
//! steps of the sample std across seeds ([`super::cells::Cell::spread`]), and per (env,
//! lambda) the log of tsallis's width over shannon's. With the same seed count on both sides,
//! the log ratio is 0 in expectation when the two spread alike, whatever the env's scale; the
//! cells are independent experiments, so their mean log ratio has a Student-t interval over
//! the cells (`k` cells, `k - 1` degrees of freedom). Its exponential is the geometric mean
//! ratio of the widths, below 1 when tsallis's band is thinner.

use super::cells::Cells;
use super::{Claim, Direction, Measured, Rule, Scale, Table, Test, SHANNON};

pub fn tsallis_thinner(cells: &Cells) -> Claim {
    let mut logs = Vec::new();
    let mut details = Table {
        columns: vec![
            "env".into(),
            "lambda".into(),
            "tsallis band width".into(),
            "shannon band width".into(),
            "ratio".into(),
        ],
        rows: Vec::new(),
    };
    let mut ns = Vec::new();
    for (env, lambda, t, s) in cells.pairs("tsallis", SHANNON) {
        let r = t.spread / s.spread;
        if !(r.is_finite() && r > 0.0) {
            continue;
        }
        logs.push(r.ln());
        ns.push(format!("{} vs {}", t.n(), s.n()));
        details.rows.push(vec![
            env.into(),
            lambda.into(),
            format!("{:.1}", t.spread),
            format!("{:.1}", s.spread),
            format!("{r:.3}"),
        ]);
    }
    ns.sort();
    ns.dedup();
    // No cell with both bands: no test (the verdict says it did not run), not a test of 0 cells.
    let tests = (!logs.is_empty()).then(|| {
        Test::new(
            format!(
                "mean over {} cells of log(tsallis width / shannon width)",
                logs.len()
            ),
            format!("{} cells of {}", logs.len(), ns.join(", ")),
            Measured::one_sample(&logs),
            Some(Direction::Below),
            Scale::LogRatio,
        )
    });
    Claim {
        id: "tsallis-thinner",
        paper: "Tsallis is also more stable since its shaded area is thinner than shannon. \
                (Section 5.3)",
        answer: "The band's width: per cell the mean over the training curve's steps of the \
                 sample std across seeds (the paper's shaded area is mean +- 1 std). Per (env, \
                 lambda) the ratio tsallis / shannon; the test is the geometric mean ratio over \
                 the cells (a one-sample t-test of the log ratios, cells as units), shown as a \
                 ratio with its 95% interval: below 1 = thinner."
            .into(),
        details,
        tests: tests.into_iter().collect(),
        verdict: String::new(),
        needed: None,
        rule: Rule::All { needed: 1 },
    }
}
