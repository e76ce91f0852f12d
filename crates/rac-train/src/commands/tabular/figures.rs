//! `rac-train tabular figures`: Section 5.1 and Appendix H of the paper, recomputed.
//!
//! For the random MDP and the gridworld, the seven regularizers of Section 5.1 and a log-spaced
//! lambda grid on [1e-3, 1e2], every point is an exact RPI solve. Written to `--out`:
//! - `phi.csv`/`phi.png`, `f_prime.csv`/`f_prime.png`: the curves of the appendix's first figure;
//! - `sparsity_<env>.csv/.png`: Definition 1's delta against lambda (Figure 1 (a)(b));
//! - `probs_<env>_<state>.csv/.png`: per-action probabilities against lambda at the monitored
//!   states (Figure 1 (c), Appendix H figures);
//! - `error_<env>.csv/.png`: `||V*_lambda - V*||_inf` against Theorem 5's bound
//!   `lambda phi(1/|A|) / (1 - gamma)`;
//! - `convergence_<env>.csv/.png`: the unregularized error `||V* - V^{pi_k}||_inf` of the RPI
//!   iterates (Figure 1 (d));
//! - `summary.json`.

use std::fmt::Write as _;
use std::path::Path;
use std::time::Instant;

use anyhow::{bail, Context, Result};
use rac_core::regularizer::presets::{preset, PRESET_NAMES};
use rac_core::regularizer::{Shannon, SharedRegularizer};
use rac_core::tabular::{
    evaluate_policy, gridworld, gridworld_state, optimal_values, random_mdp,
    regularized_policy_iteration, RandomMdpConfig, RpiOptions, TabularMdp, TabularSolution,
};
use rayon::prelude::*;
use serde_json::json;

use super::FiguresArgs;
use crate::chart::{draw, Panel, Series};

/// One environment of the figures, with the states whose policy is plotted.
struct FigureEnv {
    name: &'static str,
    mdp: TabularMdp,
    monitored: Vec<(String, usize)>,
}

/// The solves of one (environment, regularizer) pair over the lambda grid.
struct Sweep {
    reg_name: &'static str,
    phi_uniform: f64,
    solutions: Vec<TabularSolution>,
}

/// `rac-train tabular figures`: computes and writes every figure (see the module doc).
pub fn run(args: &FiguresArgs) -> Result<()> {
    if args.lambdas < 40 {
        bail!("--lambdas must be at least 40 (got {})", args.lambdas);
    }
    crate::spec::check_lambda(args.convergence_lambda)?;
    let started = Instant::now();
    let out = &args.out;
    std::fs::create_dir_all(out).with_context(|| format!("cannot create {}", out.display()))?;
    let regs: Vec<(&'static str, SharedRegularizer)> = PRESET_NAMES
        .iter()
        .map(|n| (*n, preset(n).expect("presets exist")))
        .collect();
    let lambdas = log_grid(1e-3, 1e2, args.lambdas);
    curves(out, &regs)?;

    let half = (args.size / 2) as i64;
    let envs = [
        FigureEnv {
            name: "random_mdp",
            mdp: random_mdp(RandomMdpConfig::default(), args.seed),
            monitored: vec![("state0".into(), 0)],
        },
        FigureEnv {
            name: "gridworld",
            mdp: gridworld(args.size, 0.99),
            monitored: vec![
                ("cell_0_0".into(), gridworld_state(args.size, 0, 0)),
                (
                    format!("cell_0_{half}"),
                    gridworld_state(args.size, 0, half),
                ),
                (
                    format!("cell_{half}_{half}"),
                    gridworld_state(args.size, half, half),
                ),
            ],
        },
    ];
    let mut summary = serde_json::Map::new();
    for env in &envs {
        let v_star = optimal_values(&env.mdp);
        let sweeps: Vec<Sweep> = regs
            .par_iter()
            .map(|(name, reg)| -> Result<Sweep> {
                let solutions = lambdas
                    .iter()
                    .map(|&l| {
                        regularized_policy_iteration(
                            &env.mdp,
                            reg.as_ref(),
                            l,
                            RpiOptions::default(),
                        )
                    })
                    .collect::<Result<Vec<_>, _>>()?;
                Ok(Sweep {
                    reg_name: name,
                    phi_uniform: reg.phi_uniform(env.mdp.n_actions()),
                    solutions,
                })
            })
            .collect::<Result<_>>()?;
        let env_summary = write_env(out, env, &lambdas, &v_star, &sweeps)?;
        let convergence = convergence(out, env, &regs, &v_star, args.convergence_lambda)?;
        let mut env_summary = env_summary;
        env_summary.insert("convergence".into(), convergence);
        summary.insert(env.name.into(), env_summary.into());
    }
    summary.insert("lambdas".into(), json!(lambdas));
    summary.insert("seconds".into(), json!(started.elapsed().as_secs_f64()));
    let path = out.join("summary.json");
    std::fs::write(&path, serde_json::to_string_pretty(&summary)? + "\n")
        .with_context(|| format!("cannot write {}", path.display()))?;
    crate::say!(
        "wrote figures to {} in {:.1} s",
        out.display(),
        started.elapsed().as_secs_f64()
    )?;
    Ok(())
}

/// `n` points log-spaced from `lo` to `hi` inclusive.
pub fn log_grid(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    let (a, b) = (lo.log10(), hi.log10());
    (0..n)
        .map(|i| 10f64.powf(a + (b - a) * i as f64 / (n - 1) as f64))
        .collect()
}

fn write_text(path: &Path, text: &str) -> Result<()> {
    std::fs::write(path, text).with_context(|| format!("cannot write {}", path.display()))
}

/// The appendix's first figure: the seven phi and their f'.
fn curves(out: &Path, regs: &[(&'static str, SharedRegularizer)]) -> Result<()> {
    let xs: Vec<f64> = (1..=200).map(|i| i as f64 / 200.0).collect();
    for (file, label, eval) in [
        (
            "phi",
            "phi(x)",
            (|r: &SharedRegularizer, x| r.phi(x)) as fn(&SharedRegularizer, f64) -> f64,
        ),
        ("f_prime", "f'(x) = phi(x) + x phi'(x)", |r, x| r.f_prime(x)),
    ] {
        let mut csv = String::from("x");
        regs.iter()
            .for_each(|(n, _)| write!(csv, ",{n}").expect("string write"));
        csv.push('\n');
        for &x in &xs {
            write!(csv, "{x}").expect("string write");
            for (_, r) in regs {
                write!(csv, ",{}", eval(r, x)).expect("string write");
            }
            csv.push('\n');
        }
        write_text(&out.join(format!("{file}.csv")), &csv)?;
        let series = regs
            .iter()
            .map(|(n, r)| Series {
                name: n.to_string(),
                // Clip the shannon-like curves' blow-up at 0 so the others stay readable.
                points: xs.iter().map(|&x| (x, eval(r, x).min(5.0))).collect(),
                dashed: false,
                band: Vec::new(),
            })
            .collect();
        let panel = Panel {
            title: format!("{label} of the seven regularizers (clipped at 5)"),
            x_label: "x".into(),
            y_label: label.into(),
            x_log: false,
            y_log: false,
            series,
        };
        draw(&out.join(format!("{file}.png")), label, &[panel], 1)?;
    }
    Ok(())
}

/// The figures and CSVs of one env: sparsity and the performance error against lambda
/// ([`sparsity_and_error`]) and the policy's probabilities at the monitored states
/// ([`monitored_probabilities`]); returns the env's summary.
fn write_env(
    out: &Path,
    env: &FigureEnv,
    lambdas: &[f64],
    v_star: &[f64],
    sweeps: &[Sweep],
) -> Result<serde_json::Map<String, serde_json::Value>> {
    let summary = sparsity_and_error(out, env, lambdas, v_star, sweeps)?;
    monitored_probabilities(out, env, lambdas, sweeps)?;
    Ok(summary)
}

/// One regularizer's rows of the sparsity and error CSVs, its curves (sparsity; error and
/// Theorem 5's bound) and its summary.
fn sweep_rows(
    sweep: &Sweep,
    lambdas: &[f64],
    v_star: &[f64],
    gamma: f64,
    csv: &mut String,
    error_csv: &mut String,
) -> Result<(Series, [Series; 2], serde_json::Value)> {
    let mut errors = Vec::new();
    let mut worst_ratio: f64 = 0.0;
    let mut min_gap = f64::INFINITY;
    for (l, s) in lambdas.iter().zip(&sweep.solutions) {
        writeln!(
            csv,
            "{},{l},{},{}",
            sweep.reg_name, s.sparsity, s.iterations
        )?;
        let diffs: Vec<f64> = s.v.iter().zip(v_star).map(|(a, b)| a - b).collect();
        let error = diffs.iter().fold(0.0_f64, |m, d| m.max(d.abs()));
        let bound = l * sweep.phi_uniform / (1.0 - gamma);
        min_gap = min_gap.min(diffs.iter().copied().fold(f64::INFINITY, f64::min));
        worst_ratio = worst_ratio.max(error / bound);
        writeln!(error_csv, "{},{l},{error},{bound}", sweep.reg_name)?;
        errors.push((*l, error));
    }
    let curve = |name: String, points: Vec<(f64, f64)>, dashed: bool| Series {
        name,
        points,
        dashed,
        band: Vec::new(),
    };
    let sparsities: Vec<f64> = sweep.solutions.iter().map(|s| s.sparsity).collect();
    let sparsity = curve(
        sweep.reg_name.into(),
        lambdas
            .iter()
            .copied()
            .zip(sparsities.iter().copied())
            .collect(),
        false,
    );
    let bound = lambdas
        .iter()
        .map(|l| (*l, l * sweep.phi_uniform / (1.0 - gamma)))
        .collect();
    let error = [
        curve(sweep.reg_name.into(), errors, false),
        curve(format!("{} bound (Thm 5)", sweep.reg_name), bound, true),
    ];
    let summary = json!({
        "min_sparsity": sparsities.iter().copied().fold(1.0, f64::min),
        "sparsity_at_smallest_lambda": sparsities[0],
        "sparsity_at_largest_lambda": sparsities[sparsities.len() - 1],
        "smallest_lambda_with_full_support": lambdas.iter().zip(&sparsities)
            .find(|(_, d)| **d == 1.0).map(|(l, _)| *l),
        "max_error_over_theorem5_bound": worst_ratio,
        "min_of_v_lambda_minus_v_star": min_gap,
        "max_rpi_iterations": sweep.solutions.iter().map(|s| s.iterations).max(),
        "max_bellman_residual": sweep.solutions.iter().map(|s| s.bellman_residual).fold(0.0, f64::max),
    });
    Ok((sparsity, error, summary))
}

/// Sparsity (Definition 1) and `||V*_lambda - V*||_inf` with Theorem 5's bound, against lambda:
/// two CSVs and two figures; returns each regularizer's summary.
fn sparsity_and_error(
    out: &Path,
    env: &FigureEnv,
    lambdas: &[f64],
    v_star: &[f64],
    sweeps: &[Sweep],
) -> Result<serde_json::Map<String, serde_json::Value>> {
    let name = env.name;
    let mut env_summary = serde_json::Map::new();
    let mut csv = String::from("regularizer,lambda,sparsity,iterations\n");
    let mut error_csv = String::from("regularizer,lambda,error,bound\n");
    let mut sparsity_series = Vec::new();
    let mut error_series = Vec::new();
    for sweep in sweeps {
        let gamma = env.mdp.gamma();
        let (sparsity, error, summary) =
            sweep_rows(sweep, lambdas, v_star, gamma, &mut csv, &mut error_csv)?;
        sparsity_series.push(sparsity);
        error_series.extend(error);
        env_summary.insert(sweep.reg_name.into(), summary);
    }
    write_text(&out.join(format!("sparsity_{name}.csv")), &csv)?;
    write_text(&out.join(format!("error_{name}.csv")), &error_csv)?;
    let sparsity_panel = Panel {
        title: format!("{name}: sparsity delta (Definition 1) vs lambda"),
        x_label: "lambda".into(),
        y_label: "delta = nonzero fraction of pi".into(),
        x_log: true,
        y_log: false,
        series: sparsity_series,
    };
    draw(
        &out.join(format!("sparsity_{name}.png")),
        &format!("Sparsity on {name}"),
        &[sparsity_panel],
        1,
    )?;
    let error_panel = Panel {
        title: format!("{name}: ||V*_lambda - V*||_inf and Theorem 5's bound"),
        x_label: "lambda".into(),
        y_label: "error".into(),
        x_log: true,
        y_log: true,
        series: error_series,
    };
    draw(
        &out.join(format!("error_{name}.png")),
        &format!("Performance error on {name}"),
        &[error_panel],
        1,
    )?;
    Ok(env_summary)
}

/// The optimal policy's per-action probabilities at the env's monitored states against lambda:
/// a CSV and a figure (one panel per regularizer) per state.
fn monitored_probabilities(
    out: &Path,
    env: &FigureEnv,
    lambdas: &[f64],
    sweeps: &[Sweep],
) -> Result<()> {
    let (name, na) = (env.name, env.mdp.n_actions());
    for (label, state) in &env.monitored {
        let mut csv = String::from("regularizer,lambda");
        (0..na).for_each(|a| write!(csv, ",a{a}").expect("string write"));
        csv.push('\n');
        let mut panels = Vec::new();
        for sweep in sweeps {
            let mut series: Vec<Series> = (0..na)
                .map(|a| Series {
                    name: format!("action {a}"),
                    points: Vec::new(),
                    dashed: false,
                    band: Vec::new(),
                })
                .collect();
            for (l, s) in lambdas.iter().zip(&sweep.solutions) {
                write!(csv, "{},{l}", sweep.reg_name)?;
                for (a, curve) in series.iter_mut().enumerate() {
                    let p = s.policy[state * na + a];
                    write!(csv, ",{p}")?;
                    curve.points.push((*l, p));
                }
                csv.push('\n');
            }
            panels.push(Panel {
                title: sweep.reg_name.into(),
                x_label: "lambda".into(),
                y_label: "pi(a|s)".into(),
                x_log: true,
                y_log: false,
                series,
            });
        }
        write_text(&out.join(format!("probs_{name}_{label}.csv")), &csv)?;
        draw(
            &out.join(format!("probs_{name}_{label}.png")),
            &format!("{name}, {label}: optimal pi(a|s) vs lambda"),
            &panels,
            4,
        )?;
    }
    Ok(())
}

/// Figure 1 (d): `||V* - V^{pi_k}||_inf` (unregularized values) of the RPI iterates.
fn convergence(
    out: &Path,
    env: &FigureEnv,
    regs: &[(&'static str, SharedRegularizer)],
    v_star: &[f64],
    lambda: f64,
) -> Result<serde_json::Value> {
    let mut csv = String::from("regularizer,iteration,error\n");
    let mut series = Vec::new();
    let mut summary = serde_json::Map::new();
    summary.insert("lambda".into(), json!(lambda));
    for (name, reg) in regs {
        let solution =
            regularized_policy_iteration(&env.mdp, reg.as_ref(), lambda, RpiOptions::default())?;
        let mut points = Vec::new();
        for (k, pi) in solution.iterates.iter().enumerate() {
            let v = evaluate_policy(&env.mdp, &Shannon, 0.0, pi);
            let err = v
                .iter()
                .zip(v_star)
                .fold(0.0_f64, |m, (a, b)| m.max((a - b).abs()));
            writeln!(csv, "{name},{k},{err}")?;
            points.push((k as f64, err));
        }
        summary.insert(
            (*name).into(),
            json!({"iterations": solution.iterations, "final_error": points.last().map(|p| p.1)}),
        );
        series.push(Series {
            name: (*name).into(),
            points,
            dashed: false,
            band: Vec::new(),
        });
    }
    let name = env.name;
    write_text(&out.join(format!("convergence_{name}.csv")), &csv)?;
    let panel = Panel {
        title: format!("{name}: RPI iterates, lambda = {lambda}"),
        x_label: "RPI iteration k".into(),
        y_label: "||V* - V^pi_k||_inf".into(),
        x_log: false,
        y_log: true,
        series,
    };
    draw(
        &out.join(format!("convergence_{name}.png")),
        &format!("RPI convergence on {name}"),
        &[panel],
        1,
    )?;
    Ok(summary.into())
}
