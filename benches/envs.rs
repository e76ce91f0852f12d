//! Env-speed bench: single-env steps per second of every env in `rac_envs::registry::available()`,
//! as `rac_envs::make` builds it (with its `TimeLimit`), under uniformly random actions
//! (`checker::sample_action` with a seeded rng), calling `reset(None)` whenever an episode ends.
//! Sampling the action is part of the timed loop, as `env.action_space.sample()` is in
//! `tests/reference/bench_gym.py`, its Gymnasium counterpart (same loop, steps, repeats, JSON).
//!
//! Each env is warmed up, then a fixed number of steps (20k for MuJoCo and MinAtar, 200k for
//! classic control, 5k for Atari) is timed `--repeats` times; the table gives the median and the
//! best rate. Atari (with `--features atari`): the paper's four games (Alien, Boxing, Breakout,
//! Seaquest) as `NoFrameskip-v4`, `ALE/<Game>-v5` and the DQN stack `<Game>-dqn`.
//!
//! Run: `cargo bench -p rac-envs --bench envs -- [--json PATH] [--repeats N] [--quick] [--only ID_PART]`
//! (`--quick`: 10x fewer steps; unknown flags such as cargo's `--bench` are ignored). Relative
//! paths are relative to the bench's cwd, which cargo sets to `crates/rac-envs`.
//! `scripts/bench_envs.sh` runs both benches and prints the comparison.

use rac_envs::checker::sample_action;
use rac_envs::registry::{available, AtariVariant, EnvKind, EnvSpec};
use rac_envs::seeding::EnvRng;
use rand::SeedableRng;
use std::hint::black_box;
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

const SEED: u64 = 0;

struct Args {
    json: Option<PathBuf>,
    repeats: usize,
    quick: bool,
    /// Only envs whose id contains this.
    only: Option<String>,
}

fn parse_args(mut args: impl Iterator<Item = String>) -> Result<Args, String> {
    let mut parsed = Args {
        json: None,
        repeats: 5,
        quick: false,
        only: None,
    };
    while let Some(arg) = args.next() {
        match arg.as_str() {
            "--json" => parsed.json = Some(args.next().ok_or("--json needs a path")?.into()),
            "--repeats" => {
                let value = args.next().ok_or("--repeats needs a number")?;
                parsed.repeats = match value.parse() {
                    Ok(n) if n > 0 => n,
                    _ => {
                        return Err(format!(
                            "--repeats expects a positive integer, got '{value}'"
                        ))
                    }
                };
            }
            "--quick" => parsed.quick = true,
            "--only" => parsed.only = Some(args.next().ok_or("--only needs a part of an env id")?),
            _ => {} // cargo's `--bench`, filters, ...
        }
    }
    Ok(parsed)
}

/// Timed steps per repeat: ~1-2 s per env in a release build (MinAtar: as many as the Python
/// side can time in a few seconds).
fn steps_for(spec: &EnvSpec, quick: bool) -> usize {
    let steps = if spec.needs_atari {
        5_000
    } else if spec.needs_mujoco || spec.id.starts_with("MinAtar/") {
        20_000
    } else {
        200_000
    };
    if quick {
        steps / 10
    } else {
        steps
    }
}

struct Measurement {
    env: &'static str,
    median: f64,
    best: f64,
    repeats: usize,
    steps: usize,
}

/// The envs benched: all but the Atari ones outside the paper's four games and the sticky DQN
/// stacks (the same emulator work as the plain ones).
fn benched(spec: &EnvSpec) -> bool {
    match spec.kind {
        EnvKind::Atari { rom, variant } => {
            ["alien", "boxing", "breakout", "seaquest"].contains(&rom)
                && variant != AtariVariant::Dqn { sticky: true }
        }
        _ => true,
    }
}

fn bench_env(spec: &EnvSpec, steps: usize, repeats: usize) -> Result<Measurement, String> {
    let err = |e: rac_envs::EnvError| format!("{}: {e}", spec.id);
    let mut env = rac_envs::make(spec.id).map_err(err)?;
    let space = env.action_space().clone();
    let mut rng = EnvRng::seed_from_u64(SEED);
    env.reset(Some(SEED));
    let mut time = |n: usize| -> Result<f64, String> {
        let start = Instant::now();
        for _ in 0..n {
            let step = env.step(&sample_action(&space, &mut rng)).map_err(err)?;
            if step.done() {
                env.reset(None);
            }
            black_box(step);
        }
        Ok(n as f64 / start.elapsed().as_secs_f64())
    };
    time(steps / 10)?; // warm-up
    let mut rates = (0..repeats)
        .map(|_| time(steps))
        .collect::<Result<Vec<_>, _>>()?;
    rates.sort_by(f64::total_cmp);
    let mid = rates.len() / 2;
    let median = if rates.len() % 2 == 1 {
        rates[mid]
    } else {
        (rates[mid - 1] + rates[mid]) / 2.0
    };
    Ok(Measurement {
        env: spec.id,
        median,
        best: rates[rates.len() - 1],
        repeats,
        steps,
    })
}

fn write_json(path: &PathBuf, results: &[Measurement]) -> Result<(), String> {
    let rows: Vec<_> = results
        .iter()
        .map(|r| {
            serde_json::json!({
                "env": r.env,
                "steps_per_s_median": r.median,
                "steps_per_s_best": r.best,
                "repeats": r.repeats,
                "steps": r.steps,
            })
        })
        .collect();
    let text = serde_json::to_string_pretty(&rows).map_err(|e| e.to_string())?;
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir)
            .map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
    }
    std::fs::write(path, text + "\n").map_err(|e| format!("cannot write {}: {e}", path.display()))
}

fn run() -> Result<(), String> {
    let args = parse_args(std::env::args().skip(1))?;
    println!(
        "rac env bench: {} repeat(s){}",
        args.repeats,
        if args.quick { ", quick" } else { "" }
    );
    println!(
        "{:<26} {:>8} {:>14} {:>14}",
        "env", "steps", "median step/s", "best step/s"
    );
    let mut results = Vec::new();
    for spec in available()
        .filter(|s| benched(s))
        .filter(|s| args.only.as_ref().is_none_or(|o| s.id.contains(o.as_str())))
    {
        let r = bench_env(spec, steps_for(spec, args.quick), args.repeats)?;
        println!(
            "{:<26} {:>8} {:>14.0} {:>14.0}",
            r.env, r.steps, r.median, r.best
        );
        results.push(r);
    }
    if let Some(path) = &args.json {
        write_json(path, &results)?;
        println!("wrote {}", path.display());
    }
    Ok(())
}

fn main() -> ExitCode {
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("envs bench: {e}");
            ExitCode::FAILURE
        }
    }
}
