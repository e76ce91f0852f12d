//! The claims' answers on grids whose truth is known: made true, made false, and null (no
//! difference anywhere), where the rate of false outcomes of each test is measured.

use super::cells::{Cell, Cells};
use super::*;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};

/// A cell of `values` (seeds 0..n), spread `spread`.
fn cell(values: Vec<f64>, spread: f64) -> Cell {
    Cell {
        seeds: (0..values.len() as u64).collect(),
        finals: values,
        spread,
        diverged: 0,
    }
}

/// A full grid where every (env, reg, lambda) cell's seeds are `mean(env, reg, lambda) + sd *
/// z`, with spread `sd`.
fn grid(
    rng: &mut ChaCha8Rng,
    n: usize,
    mean: impl Fn(&str, &str, &str) -> f64,
    sd: impl Fn(&str, &str, &str) -> f64,
) -> Cells {
    let z = Normal::new(0.0, 1.0).unwrap();
    let mut cells = Vec::new();
    for env in ENVS {
        for reg in ["shannon", "tsallis", "exp", "cos"] {
            for l in LAMBDAS {
                let (m, s) = (mean(env, reg, l), sd(env, reg, l));
                let v: Vec<f64> = (0..n).map(|_| m + s * z.sample(rng)).collect();
                cells.push(((env, reg, l), cell(v, s)));
            }
        }
    }
    Cells::from_cells(cells)
}

fn empty_eval() -> Summary {
    Summary::of_summaries(Vec::new(), "shannon", crate::stats::Bootstrap::SUMMARY)
}

fn answered(cells: &Cells, boot: crate::stats::Bootstrap) -> Vec<Claim> {
    let mut claims = vec![
        same_lambda::tsallis_better(cells, &empty_eval()),
        stability::tsallis_thinner(cells),
        same_lambda::exp_near_tsallis(cells),
        Claim {
            tests: ["shannon", "cos"]
                .iter()
                .filter_map(|o| sensitivity::difference(cells, "tsallis", o, boot))
                .collect(),
            ..sensitivity::tsallis_less_sensitive(&Cells::from_cells(Vec::new()))
        },
        convergence::shannon_fails(cells),
        best_lambda::at_best_lambda_with(cells, boot),
    ];
    decide(&mut claims);
    claims
}

const FAST: crate::stats::Bootstrap = crate::stats::Bootstrap {
    resamples: 1000,
    seed: 0,
    confidence: 0.95,
};

#[test]
fn a_grid_made_to_agree_with_the_paper_confirms_every_claim() {
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    // tsallis 3000 at every lambda, shannon 1000 (and 50 at lambda 1 on Walker2d and Ant),
    // exp 2900 on Ant and Hopper, 500 elsewhere; cos 2000 falling to 200 at lambda 1.
    let mean = |env: &str, reg: &str, l: &str| match reg {
        "tsallis" => 3000.0,
        "shannon" if l == "1" && matches!(env, "Walker2d" | "Ant") => 50.0,
        "shannon" if l == "1" => 300.0,
        "shannon" => 1000.0,
        "exp" if matches!(env, "Ant" | "Hopper") => 2900.0,
        "exp" => 500.0,
        _ if l == "1" => 200.0,
        _ => 2000.0,
    };
    let sd = |_: &str, reg: &str, _: &str| if reg == "tsallis" { 10.0 } else { 40.0 };
    let claims = answered(&grid(&mut rng, 5, mean, sd), FAST);
    for c in &claims[..5] {
        assert_eq!(c.verdict, "confirmed", "{}: {:#?}", c.id, c.tests);
    }
    assert!(
        claims[5].verdict.starts_with("10 better, 2 worse"),
        "{}",
        claims[5].verdict
    );
    // The band ratio is 10 / 40 in every cell: exactly log(1/4), with no spread over cells.
    let t = &claims[1].tests[0];
    assert!((t.estimate - 0.25f64.ln()).abs() < 1e-12, "{t:?}");
}

#[test]
fn a_grid_against_the_paper_refutes_every_claim() {
    let mut rng = ChaCha8Rng::seed_from_u64(2);
    // The other way round: shannon 3000 everywhere and flat in lambda; tsallis 1000 with a
    // collapse at lambda 1 and the wider band; exp bad on Ant and Hopper, good elsewhere.
    let mean = |env: &str, reg: &str, l: &str| match reg {
        "shannon" => 3000.0,
        "tsallis" if l == "1" => 100.0,
        "tsallis" => 1000.0,
        "exp" if matches!(env, "Ant" | "Hopper") => 100.0,
        "exp" => 2000.0,
        _ => 3000.0,
    };
    let sd = |_: &str, reg: &str, _: &str| if reg == "tsallis" { 40.0 } else { 10.0 };
    let claims = answered(&grid(&mut rng, 5, mean, sd), FAST);
    for c in &claims[..5] {
        assert!(c.verdict.starts_with("refuted"), "{}: {}", c.id, c.verdict);
    }
}

#[test]
fn too_few_seeds_leave_a_claim_not_decided_with_what_was_detectable() {
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let cells = grid(&mut rng, 3, |_, _, _| 1000.0, |_, _, _| 300.0);
    let claims = answered(&cells, FAST);
    let c = &claims[0];
    assert!(
        c.verdict.starts_with("not decided at n = 3 vs 3 (12 of 12 tests ran, 0 as claimed; detectable with 80% power: from ±"),
        "{}",
        c.verdict
    );
    // Held-out choices need three seeds: at n = 3 each choice averages two.
    assert_eq!(claims[5].tests.len(), 12);
    // A missing cell: the claim cannot be confirmed, and says how many ran.
    let part = Cells::from_cells(vec![
        (("Hopper", "tsallis", "0.1"), cell(vec![5.0, 6.0, 7.0], 1.0)),
        (("Hopper", "shannon", "0.1"), cell(vec![1.0, 2.0, 3.0], 1.0)),
    ]);
    let mut one = vec![
        same_lambda::tsallis_better(&part, &empty_eval()),
        best_lambda::at_best_lambda_with(&part, FAST),
        stability::tsallis_thinner(&Cells::from_cells(Vec::new())),
    ];
    decide(&mut one);
    // No cell with both bands: the band test is left out, not run on 0 cells.
    assert!(one[2].tests.is_empty(), "{:?}", one[2].tests);
    assert_eq!(
        one[2].verdict,
        "not decided (its test did not run: the grid lacks its cells)"
    );
    assert!(
        one[0].verdict.contains("1 of 12 tests ran"),
        "{}",
        one[0].verdict
    );
    // The best-lambda view needs all three lambdas of an env: with one, it says it did not run.
    assert_eq!(
        one[1].verdict,
        "not run yet (none of its tests ran: the grid lacks their cells)"
    );
}

#[test]
fn the_tests_match_scipy() {
    // The threshold test: Walker2d's best cell mean 100, so the line is 25; shannon at lambda 1
    // [10, 20, 30, 40, 60] - 25: scipy.stats.ttest_1samp([-15, -5, 5, 15, 35], 0) ->
    // statistic 0.813733471206735, pvalue 0.4614620452166001.
    let cells = Cells::from_cells(vec![
        (
            ("Walker2d", "tsallis", "0.1"),
            cell(vec![90.0, 100.0, 110.0], 1.0),
        ),
        (
            ("Walker2d", "shannon", "1"),
            cell(vec![10.0, 20.0, 30.0, 40.0, 60.0], 1.0),
        ),
        (("Hopper", "exp", "0.1"), cell(vec![9.0, 10.0, 11.0], 1.0)),
        (
            ("Hopper", "tsallis", "0.1"),
            cell(vec![10.0, 12.0, 14.0], 1.0),
        ),
    ]);
    let c = convergence::shannon_fails(&cells);
    let x = &c.tests[0];
    assert!((x.estimate - 7.0).abs() < 1e-12, "{x:?}");
    assert!((x.p - 0.461_462_045_216_600_1).abs() < 1e-10, "{x:?}");
    assert_eq!(
        c.details.rows[0][4],
        "2 of 5 (0 stopped on a non-finite loss)"
    );
    // exp - 0.8 tsallis: scipy.stats.ttest_ind([9, 10, 11], [8, 9.6, 11.2], equal_var=False)
    // -> statistic 0.3671940368172631, pvalue 0.7354292547283441.
    let c = same_lambda::exp_near_tsallis(&cells);
    let x = &c.tests[0];
    assert!((x.estimate - 0.4).abs() < 1e-12, "{x:?}");
    assert!((x.p - 0.735_429_254_728_344_1).abs() < 1e-10, "{x:?}");
}

/// The false outcomes of each test on null grids (every regularizer alike at each (env,
/// lambda), the lambdas different, returns normal): at most 5% + 3 Monte Carlo sd before
/// Holm (each test at level 0.05 on its own; the family's adjustment only lowers it).
#[test]
fn on_null_grids_each_test_errs_at_most_at_its_level() {
    let draws = 300;
    let mut rng = ChaCha8Rng::seed_from_u64(2019);
    let (mut same, mut same_n, mut thin, mut sens, mut sens_n, mut best, mut best_n) =
        (0, 0, 0, 0, 0, 0, 0);
    for d in 0..draws {
        let profile = |env: &str, _: &str, l: &str| {
            let e = ENVS.iter().position(|x| *x == env).unwrap() as f64;
            1000.0 * (1.0 + e) * if l == "1" { 0.5 } else { 1.0 }
        };
        let cells = grid(&mut rng, 5, profile, |_, _, _| 300.0);
        // Widths: the cells' own sample std, so that the ratios vary as they do in real runs.
        let spread_cells = Cells::from_cells(
            ENVS.iter()
                .flat_map(|e| {
                    ["tsallis", "shannon"]
                        .into_iter()
                        .flat_map(move |r| LAMBDAS.iter().map(move |l| (*e, r, *l)))
                })
                .map(|(e, r, l)| {
                    let c = cells.get(e, r, l).unwrap();
                    let s = crate::stats::sample_std(&c.finals);
                    ((e, r, l), cell(c.finals.clone(), s))
                })
                .collect(),
        );
        let raw = |tests: &[Test]| tests.iter().filter(|t| t.p < ALPHA).count();
        let c = same_lambda::tsallis_better(&cells, &empty_eval());
        same += raw(&c.tests);
        same_n += c.tests.len();
        thin += raw(&stability::tsallis_thinner(&spread_cells).tests);
        let boot = crate::stats::Bootstrap { seed: d, ..FAST };
        let s: Vec<Test> = ["shannon", "cos"]
            .iter()
            .filter_map(|o| sensitivity::difference(&cells, "tsallis", o, boot))
            .collect();
        sens += raw(&s);
        sens_n += s.len();
        let b = best_lambda::at_best_lambda_with(&cells, boot);
        best += raw(&b.tests);
        best_n += b.tests.len();
    }
    let bound = |k: usize| 0.05 + 3.0 * (0.05f64 * 0.95 / k as f64).sqrt();
    let rates = [
        ("same lambda (Welch)", same as f64 / same_n as f64, same_n),
        (
            "band ratio (t over cells)",
            thin as f64 / draws as f64,
            draws as usize,
        ),
        (
            "sensitivity (bootstrap)",
            sens as f64 / sens_n as f64,
            sens_n,
        ),
        (
            "best lambda (cross-fitted, bootstrap)",
            best as f64 / best_n as f64,
            best_n,
        ),
    ];
    for (what, rate, k) in rates {
        eprintln!("{what}: {:.1}% of {k} null tests at p < 0.05", 100.0 * rate);
        assert!(rate <= bound(k), "{what}: {rate} > {}", bound(k));
    }
}
