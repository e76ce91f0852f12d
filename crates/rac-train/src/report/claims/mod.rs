//! `rac-train plot --claims paper`: the paper's MuJoCo claims (Section 5.3, "Performance", and
//! Appendix H.3, "Parameter sensitivity") answered one by one from a grid of runs
//! ({Hopper, Walker2d, HalfCheetah, Ant} x {shannon, tsallis, exp, cos} x lambda
//! {0.01, 0.1, 1}), into `summary-claims.json` and `summary-claims.md`.
//!
//! The metric is the paper's: the return of the training rollouts in the paper's figure form
//! (each episode's return, a 30-episode trailing mean, read every `eval_every` steps:
//! [`super::Curve::Paper`]); a run's value is the last point of that curve. The greedy
//! evaluations' verdicts of `summary.json` stand beside the first claim, for reference.
//!
//! **One family.** Every test of every claim below (about 41 on the full grid) is one family:
//! their two-sided p-values are Holm-adjusted together, so the chance of one or more false
//! outcomes anywhere in the claims' tables is at most 5%. A test's outcome is `as claimed` or
//! `against the claim` where its adjusted p is below 0.05 (by the sign of its estimate), else
//! `not decided`; a claim is `confirmed` when all the tests it needs ran and came out as
//! claimed, `refuted` when one came out against it, and otherwise `not decided at n = ..`, with
//! the differences its tests could have detected with 80% power (at level 0.05 / m, the first
//! step of Holm's procedure).
//!
//! The claims, each in its own file: [`same_lambda`] (tsallis better than shannon at each
//! lambda; exp about as good as tsallis on Ant and Hopper, bad on the other two),
//! [`stability`] (tsallis's band thinner), [`sensitivity`] (tsallis less sensitive to lambda
//! than cos and shannon), [`convergence`] (shannon fails at lambda 1 on Walker2d and Ant),
//! [`best_lambda`] (each regularizer at its best lambda against shannon at its best).

mod best_lambda;
mod cells;
mod convergence;
mod resampled;
mod same_lambda;
mod sensitivity;
mod stability;
#[cfg(test)]
mod tests;

use super::group::Group;
use super::summary::{Summary, ALPHA, POWER};
use super::tables::{interval, num, p_value, return_digits};
use crate::stats::{family_size, holm, mean, sample_std, student_t};
use cells::Cells;
use serde::Serialize;
use std::fmt::Write as _;

/// The paper's four MuJoCo environments, in its order.
pub const ENVS: [&str; 4] = ["Hopper", "Walker2d", "HalfCheetah", "Ant"];
/// The paper's lambdas, as run labels.
pub const LAMBDAS: [&str; 3] = ["0.01", "0.1", "1"];
/// The baseline: SAC's entropy.
pub const SHANNON: &str = "shannon";

/// Which claims `--claims` answers.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum ClaimSet {
    /// The paper's MuJoCo claims (Section 5.3, Appendix H.3).
    Paper,
}

/// The sign a claim expects of a test's estimate.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Direction {
    Above,
    Below,
}

/// The reference distribution of a test's statistic, for its detectable difference.
#[derive(Debug, Clone, Copy)]
pub enum Reference {
    /// `estimate / se` is Student t on `dof` degrees of freedom.
    T { se: f64, dof: f64 },
    /// `estimate` is about normal with this standard error (a bootstrap's).
    Normal { se: f64 },
}

impl Reference {
    /// The smallest true value of the estimate a two-sided test at `level` finds with
    /// probability [`POWER`]: `(q_{1 - level/2} + q_{POWER}) se`.
    fn detectable(self, level: f64) -> f64 {
        let (se, dof) = match self {
            Reference::T { se, dof } => (se, dof),
            Reference::Normal { se } => (se, 1e12),
        };
        (student_t::quantile(1.0 - level / 2.0, dof) + student_t::quantile(POWER, dof)) * se
    }
}

/// A test's estimate, its 95% interval, its two-sided p and its reference distribution.
#[derive(Debug, Clone, Copy)]
pub struct Measured {
    pub estimate: f64,
    pub ci: [f64; 2],
    pub p: f64,
    pub reference: Reference,
}

impl Measured {
    /// Welch's test of a difference of means.
    pub fn welch(w: &crate::stats::Welch) -> Self {
        Measured {
            estimate: w.difference,
            ci: w.ci(0.95),
            p: w.p,
            reference: Reference::T {
                se: w.se,
                dof: w.dof,
            },
        }
    }

    /// Student's one-sample t-test of `mean(values) = 0`: `t = mean / (s / sqrt(n))` on
    /// `n - 1` degrees of freedom, with the t-interval of the mean.
    pub fn one_sample(values: &[f64]) -> Self {
        let n = values.len() as f64;
        let (m, se) = (mean(values), sample_std(values) / n.sqrt());
        Measured {
            estimate: m,
            ci: super::summary::t_interval(values),
            p: student_t::two_sided_p(m / se, n - 1.0),
            reference: Reference::T { se, dof: n - 1.0 },
        }
    }

    /// A bootstrap test ([`resampled::test`]).
    pub fn resampled(r: resampled::Resampled) -> Self {
        Measured {
            estimate: r.estimate,
            ci: r.ci,
            p: r.p,
            reference: Reference::Normal { se: r.se },
        }
    }
}

/// One test of a claim.
#[derive(Debug, Clone, Serialize)]
pub struct Test {
    /// What is tested, e.g. `Hopper lambda=0.1: tsallis - shannon`.
    pub label: String,
    /// The seeds behind it, e.g. `5 vs 5`.
    pub n: String,
    pub estimate: f64,
    /// Its 95% interval (not adjusted for the family).
    pub ci: [f64; 2],
    /// The two-sided p-value.
    pub p: f64,
    /// `p` Holm-adjusted over every test of the claims ([`Claims::family`]).
    pub adjusted_p: f64,
    /// The smallest true value of the estimate it would find with 80% power (at level
    /// 0.05 / m), in the estimate's units.
    pub detectable: f64,
    /// The sign the claim expects; none for a view without a claimed direction.
    pub claimed: Option<Direction>,
    /// `as claimed`, `against the claim` or `not decided` (for a view: `better`, `worse` or
    /// `no detectable difference`).
    pub outcome: String,
    #[serde(skip)]
    reference: Reference,
    /// How the estimate and its detectable value are written (`ratio`: as `exp(x)`).
    #[serde(skip)]
    scale: Scale,
}

/// How a test's numbers are shown.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Scale {
    /// In the units of the return.
    Return,
    /// The estimate is a log ratio, shown as the ratio `exp(x)`.
    LogRatio,
    /// A fraction (of an env's best mean return).
    Fraction,
}

impl Test {
    /// A test before the family is known.
    pub fn new(
        label: String,
        n: String,
        m: Measured,
        claimed: Option<Direction>,
        scale: Scale,
    ) -> Self {
        Test {
            label,
            n,
            estimate: m.estimate,
            ci: m.ci,
            p: m.p,
            adjusted_p: f64::NAN,
            detectable: f64::NAN,
            claimed,
            outcome: String::new(),
            reference: m.reference,
            scale,
        }
    }

    fn decide(&mut self, adjusted_p: f64, level: f64) {
        self.adjusted_p = adjusted_p;
        self.detectable = self.reference.detectable(level);
        let significant = adjusted_p < ALPHA;
        let above = self.estimate > 0.0;
        self.outcome = match (self.claimed, significant) {
            (_, false) if self.claimed.is_some() => "not decided",
            (None, false) => "no detectable difference",
            (None, true) if above => "better",
            (None, true) => "worse",
            (Some(d), true) if (d == Direction::Above) == above => "as claimed",
            (Some(_), _) => "against the claim",
        }
        .into();
    }

    fn show(&self, x: f64) -> String {
        match self.scale {
            Scale::Return => num(x, return_digits(x)),
            Scale::LogRatio => num(x.exp(), 3),
            Scale::Fraction => num(x, 3),
        }
    }

    fn estimate_cell(&self) -> String {
        let ci = match self.scale {
            Scale::Return => interval(self.ci, return_digits(self.estimate)),
            Scale::LogRatio => interval([self.ci[0].exp(), self.ci[1].exp()], 3),
            Scale::Fraction => interval(self.ci, 3),
        };
        let sign = if self.scale == Scale::LogRatio || self.estimate < 0.0 {
            ""
        } else {
            "+"
        };
        format!("{sign}{} {ci}", self.show(self.estimate))
    }

    /// `±d` (a ratio: `below 1/r or above r`).
    fn detectable_cell(&self) -> String {
        if !self.detectable.is_finite() {
            return "-".into();
        }
        match self.scale {
            Scale::LogRatio => format!(
                "< {} or > {}",
                num((-self.detectable).exp(), 3),
                num(self.detectable.exp(), 3)
            ),
            _ => format!("±{}", self.show(self.detectable)),
        }
    }
}

/// A table of numbers a claim's tests are built from (per cell, per env).
#[derive(Debug, Clone, Default, Serialize)]
pub struct Table {
    pub columns: Vec<String>,
    pub rows: Vec<Vec<String>>,
}

/// How a claim's tests make its verdict.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Rule {
    /// Confirmed when all `needed` tests ran and came out as claimed; refuted when any came
    /// out against it.
    All { needed: usize },
    /// A view without a claimed direction: no overall verdict, the tests' outcomes counted.
    View,
}

/// One of the paper's claims with its answer.
#[derive(Debug, Clone, Serialize)]
pub struct Claim {
    pub id: &'static str,
    /// The paper's sentence, quoted.
    pub paper: &'static str,
    /// How the data answer it: the statistic, its interval, the threshold or margin.
    pub answer: String,
    /// The numbers the tests are built from.
    pub details: Table,
    pub tests: Vec<Test>,
    /// `confirmed`, `refuted`, `not decided at n = ..` (with what was detectable), or for a
    /// view the count of its outcomes.
    pub verdict: String,
    /// The tests a verdict needs (the full grid's); none for a view.
    pub needed: Option<usize>,
    #[serde(skip)]
    rule: Rule,
}

/// The family every test belongs to.
#[derive(Debug, Clone, Serialize)]
pub struct Family {
    pub tests: String,
    /// `m`: the tests with a p-value.
    pub size: usize,
    pub alpha: f64,
    pub adjustment: &'static str,
    pub rule: &'static str,
}

/// `summary-claims.json`.
#[derive(Debug, Clone, Serialize)]
pub struct Claims {
    /// What the runs' values are.
    pub metric: &'static str,
    pub family: Family,
    pub claims: Vec<Claim>,
}

/// The claims' verdict rule, as `summary-claims.json` states it.
pub const RULE: &str = "a test comes out `as claimed` or `against the claim` (by the sign of its \
     estimate) where its two-sided p, Holm-adjusted over every test of every claim, is below \
     0.05, else `not decided`; a claim is confirmed when all the tests it needs ran and came out \
     as claimed, refuted when one came out against it, else not decided. The chance of one or \
     more false outcomes among all the claims' tests is at most 5%.";

impl Claims {
    /// The paper's claims from the groups of the paper's training curve (`train`) and the
    /// greedy evaluations' summary (`eval`, for reference beside the first claim).
    pub fn paper(train: &[Group], eval: &Summary) -> Self {
        let cells = Cells::of(train);
        let mut claims = vec![
            same_lambda::tsallis_better(&cells, eval),
            stability::tsallis_thinner(&cells),
            same_lambda::exp_near_tsallis(&cells),
            sensitivity::tsallis_less_sensitive(&cells),
            convergence::shannon_fails(&cells),
            best_lambda::at_best_lambda(&cells),
        ];
        let family = decide(&mut claims);
        Claims {
            metric: "the training rollouts' return in the paper's figure form (a 30-episode \
                     trailing mean of each episode's return, read every eval_every steps), a \
                     run's value the last point of that curve",
            family,
            claims,
        }
    }

    /// `summary-claims.md`: per claim the paper's sentence, the answer, its numbers, its tests
    /// and the verdict.
    pub fn markdown(&self) -> String {
        let mut t = format!(
            "# The paper's claims\n\nMetric: {}.\nFamily: {} (m = {}), {}; {}\n",
            self.metric, self.family.tests, self.family.size, self.family.adjustment, RULE
        );
        for c in &self.claims {
            let _ = write!(
                t,
                "\n### {}\n\n> {}\n\n{}\n\n**Verdict: {}**\n\n",
                c.id, c.paper, c.answer, c.verdict
            );
            if !c.details.rows.is_empty() {
                t += &markdown_table(&c.details);
                t += "\n";
            }
            if !c.tests.is_empty() {
                t += &markdown_table(&tests_table(c, self.family.size));
            }
        }
        t
    }
}

/// The tests of a claim as a table.
pub fn tests_table(c: &Claim, m: usize) -> Table {
    Table {
        columns: vec![
            "test".into(),
            "n".into(),
            "estimate [95% CI]".into(),
            "p".into(),
            format!("adjusted p (Holm, m = {m})"),
            "detectable (80% power)".into(),
            "outcome".into(),
        ],
        rows: c
            .tests
            .iter()
            .map(|x| {
                vec![
                    x.label.clone(),
                    x.n.clone(),
                    x.estimate_cell(),
                    p_value(x.p),
                    p_value(x.adjusted_p),
                    x.detectable_cell(),
                    x.outcome.clone(),
                ]
            })
            .collect(),
    }
}

/// A markdown table.
pub fn markdown_table(t: &Table) -> String {
    let mut s = format!(
        "| {} |\n|{}\n",
        t.columns.join(" | "),
        "---|".repeat(t.columns.len())
    );
    for r in &t.rows {
        let _ = writeln!(s, "| {} |", r.join(" | "));
    }
    s
}

/// Holm over every test of `claims`, each test's outcome, each claim's verdict.
fn decide(claims: &mut [Claim]) -> Family {
    let raw: Vec<f64> = claims
        .iter()
        .flat_map(|c| c.tests.iter().map(|t| t.p))
        .collect();
    let adjusted = holm(&raw);
    let m = family_size(&raw);
    let level = ALPHA / m.max(1) as f64;
    let mut k = 0;
    for c in claims.iter_mut() {
        for t in c.tests.iter_mut() {
            t.decide(adjusted[k], level);
            k += 1;
        }
        c.verdict = verdict(c);
        c.needed = match c.rule {
            Rule::All { needed } => Some(needed),
            Rule::View => None,
        };
    }
    Family {
        tests: "every test of every claim below".into(),
        size: m,
        alpha: ALPHA,
        adjustment: "Holm (1979) step-down",
        rule: RULE,
    }
}

/// The verdict of a claim by its [`Rule`].
fn verdict(c: &Claim) -> String {
    let count = |o: &str| c.tests.iter().filter(|t| t.outcome == o).count();
    match c.rule {
        Rule::View if c.tests.iter().all(|t| t.p.is_nan()) => {
            "not run yet (none of its tests ran: the grid lacks their cells)".into()
        }
        Rule::View => format!(
            "{} better, {} worse, {} no detectable difference (of {})",
            count("better"),
            count("worse"),
            count("no detectable difference"),
            c.tests.len()
        ),
        Rule::All { needed } => {
            let ran = c.tests.iter().filter(|t| !t.p.is_nan()).count();
            if count("against the claim") > 0 {
                format!(
                    "refuted ({} of the {} tests that ran against the claim; {} needed)",
                    count("against the claim"),
                    ran,
                    needed
                )
            } else if ran == 0 && needed == 1 {
                "not decided (its test did not run: the grid lacks its cells)".into()
            } else if ran == 0 {
                format!("not decided (none of its {needed} tests ran: the grid lacks their cells)")
            } else if ran == needed && count("as claimed") == needed {
                "confirmed".into()
            } else {
                let mut ns: Vec<&str> = c
                    .tests
                    .iter()
                    .filter(|t| !t.p.is_nan())
                    .map(|t| t.n.as_str())
                    .collect();
                ns.sort();
                ns.dedup();
                format!(
                    "not decided at n = {} ({} of {} tests ran, {} as claimed; detectable with \
                     80% power: {})",
                    ns.join(", "),
                    ran,
                    needed,
                    count("as claimed"),
                    detectable_range(&c.tests)
                )
            }
        }
    }
}

/// The detectable values of `tests` as `d` or `from d1 to d2`.
fn detectable_range(tests: &[Test]) -> String {
    let finite: Vec<&Test> = tests.iter().filter(|t| t.detectable.is_finite()).collect();
    let lo = finite
        .iter()
        .min_by(|a, b| a.detectable.total_cmp(&b.detectable));
    let hi = finite
        .iter()
        .max_by(|a, b| a.detectable.total_cmp(&b.detectable));
    match (lo, hi) {
        (Some(lo), Some(hi)) if lo.detectable == hi.detectable => lo.detectable_cell(),
        (Some(lo), Some(hi)) => {
            format!("from {} to {}", lo.detectable_cell(), hi.detectable_cell())
        }
        _ => "-".into(),
    }
}
