//! rac's Atari (ALE 0.6 through ale-sys) against ale-py 0.12 through Gymnasium, step for step
//! (built with `--features atari`).
//!
//! `tests/reference/ale_trace.py` plays `BreakoutNoFrameskip-v4` (raw; and under Gymnasium's
//! `AtariPreprocessing` with `noop_max=0`) from `reset(seed)` with seeded random actions and
//! writes rewards, flags, lives, the RAM and observation checksums (whole observations every
//! 50th step). Here the same actions are replayed. Required (exact, tolerance 0): every reward,
//! `terminated`, `truncated`, lives count, RAM byte and observation byte. ALE 0.6 matches
//! ale-py's newer ALE on Breakout RAM for RAM; on other games it need not (Seaquest does not),
//! which the README says.
#![cfg(feature = "atari")]

#[path = "../../../tests/support/reference_python.rs"]
mod reference_python;

use rac_envs::atari::{AtariConfig, AtariEnv, AtariPreprocessing, Preprocessing};
use rac_envs::{Action, Env, Obs};
use reference_python::{python_or_skip, repo_root, scratch};
use serde::Deserialize;
use std::process::Command;

#[derive(Deserialize)]
struct Reset {
    checksums: [i64; 2],
    lives: u32,
    ram: String,
}

#[derive(Deserialize)]
struct TraceStep {
    reward: f64,
    terminated: bool,
    truncated: bool,
    lives: u32,
    checksums: [i64; 2],
    ram: Option<String>,
    obs: Option<String>,
}

#[derive(Deserialize)]
struct Trace {
    seed: u64,
    reset: Reset,
    actions: Vec<usize>,
    steps: Vec<TraceStep>,
}

fn checksums(obs: &Obs) -> [i64; 2] {
    let mut s = [0i64; 2];
    for (i, &v) in obs.iter().enumerate() {
        s[0] += v as i64;
        s[1] += v as i64 * (i as i64 % 65521 + 1);
    }
    s
}

fn hex(bytes: impl IntoIterator<Item = u8>) -> String {
    bytes.into_iter().map(|b| format!("{b:02x}")).collect()
}

fn ale_py_traces(game: &str, seeds: &[u64], steps: usize, preprocess: bool) -> Option<Vec<Trace>> {
    let python = python_or_skip(&format!("Atari differential test {game}"))?;
    let out = scratch(&format!("ale_trace_{game}_{preprocess}.json"));
    let mut cmd = Command::new(python);
    cmd.arg(repo_root().join("tests/reference/ale_trace.py"))
        .args(["--game", game, "--steps", &steps.to_string(), "--seeds"])
        .args(seeds.iter().map(u64::to_string))
        .arg("--out")
        .arg(&out);
    if preprocess {
        cmd.arg("--preprocess");
    }
    assert!(
        cmd.status().expect("the reference Python runs").success(),
        "ale_trace.py failed"
    );
    Some(serde_json::from_str(&std::fs::read_to_string(out).unwrap()).unwrap())
}

/// Replays `trace` on `env`, with `ram` reading the emulator's RAM when the trace has it;
/// returns the number of episode ends, or the first difference.
fn compare<E: Env>(
    env: &mut E,
    trace: &Trace,
    ram: impl Fn(&E) -> Option<String>,
) -> Result<usize, String> {
    let seed = trace.seed;
    let check = |ok: bool, what: String| if ok { Ok(()) } else { Err(what) };
    let (obs, info) = env.reset(Some(seed));
    check(
        checksums(&obs) == trace.reset.checksums,
        format!("seed {seed}: reset observation"),
    )?;
    check(
        info.lives == Some(trace.reset.lives),
        format!("seed {seed}: reset lives"),
    )?;
    if let Some(r) = ram(env) {
        check(r == trace.reset.ram, format!("seed {seed}: reset RAM"))?;
    }
    let mut ends = 0;
    for (t, (want, &a)) in trace.steps.iter().zip(&trace.actions).enumerate() {
        let step = env.step(&Action::Discrete(a)).unwrap();
        let at = |what: &str| format!("seed {seed}, step {t}: {what}");
        check(
            step.reward == want.reward,
            at(&format!("reward {} vs {}", step.reward, want.reward)),
        )?;
        check(step.terminated == want.terminated, at("terminated"))?;
        check(step.truncated == want.truncated, at("truncated"))?;
        check(step.info.lives == Some(want.lives), at("lives"))?;
        if let (Some(w), Some(r)) = (&want.ram, ram(env)) {
            check(&r == w, at("RAM"))?;
        }
        if let Some(w) = &want.obs {
            check(
                &hex(step.obs.iter().map(|&v| v as u8)) == w,
                at("observation"),
            )?;
        }
        check(
            checksums(&step.obs) == want.checksums,
            at("observation checksums"),
        )?;
        if step.done() {
            ends += 1;
            env.reset(None);
        }
    }
    Ok(ends)
}

fn replay<E: Env>(env: &mut E, trace: &Trace, ram: impl Fn(&E) -> Option<String>) {
    match compare(env, trace, ram) {
        Ok(ends) => eprintln!(
            "seed {}: {} steps equal ({ends} episode ends)",
            trace.seed,
            trace.steps.len()
        ),
        Err(difference) => panic!("{difference} differs from ale-py"),
    }
}

fn raw_env(game: &str) -> AtariEnv {
    AtariEnv::new(
        &format!("{game}NoFrameskip-v4"),
        AtariConfig::no_frameskip_v4(game),
    )
    .unwrap()
}

#[test]
fn breakout_no_frameskip_v4_matches_ale_py_frame_for_frame() {
    let Some(traces) = ale_py_traces("Breakout", &[0, 1, 2], 3000, false) else {
        return;
    };
    for trace in &traces {
        replay(&mut raw_env("Breakout"), trace, |env: &AtariEnv| {
            Some(hex(env.ale().ram()))
        });
    }
}

#[test]
fn breakout_preprocessing_matches_gymnasiums_atari_preprocessing() {
    let Some(traces) = ale_py_traces("Breakout", &[0, 1], 1000, true) else {
        return;
    };
    let settings = Preprocessing {
        noop_max: 0,
        ..Preprocessing::default()
    };
    for trace in &traces {
        let mut env = AtariPreprocessing::new(raw_env("Breakout"), settings).unwrap();
        replay(&mut env, trace, |_| None);
    }
    // Settings it cannot honour are errors, not panics.
    for bad in [
        Preprocessing {
            screen_size: 10,
            ..settings
        },
        Preprocessing {
            frame_skip: 0,
            ..settings
        },
    ] {
        assert!(
            AtariPreprocessing::new(raw_env("Breakout"), bad).is_err(),
            "{bad:?}"
        );
    }
    let v5 = AtariEnv::new("ALE/Breakout-v5", AtariConfig::v5("Breakout")).unwrap();
    let msg = AtariPreprocessing::new(v5, settings)
        .err()
        .unwrap()
        .to_string();
    assert!(msg.contains("use a NoFrameskip env"), "{msg}");
}

/// Where ALE 0.6 and ale-py 0.12 part on other games (the README's table): seed 0, 3000 frames
/// of random minimal-set actions, RAM and screen compared every frame. Asserts what the README
/// says: Pong, SpaceInvaders, MsPacman, Alien, Boxing, Qbert and Enduro match throughout (as
/// Breakout does), Seaquest does not (its RAM differs right after the reset).
/// `cargo test --features atari --test atari -- --ignored --nocapture`
#[test]
#[ignore = "a report: ~1 min of ale-py traces"]
fn where_ale_0_6_and_ale_py_part() {
    let games = [
        "Pong",
        "SpaceInvaders",
        "MsPacman",
        "Seaquest",
        "Alien",
        "Boxing",
        "Qbert",
        "Enduro",
    ];
    let mut matched = Vec::new();
    for game in games {
        let Some(traces) = ale_py_traces(game, &[0], 3000, false) else {
            return;
        };
        let result = compare(&mut raw_env(game), &traces[0], |env: &AtariEnv| {
            Some(hex(env.ale().ram()))
        });
        eprintln!(
            "{game}: {}",
            result.as_ref().map_or_else(
                |d| format!("first difference at {d}"),
                |_| "3000 frames equal".into()
            )
        );
        if result.is_ok() {
            matched.push(game);
        }
    }
    for game in [
        "Pong",
        "SpaceInvaders",
        "MsPacman",
        "Alien",
        "Boxing",
        "Qbert",
        "Enduro",
    ] {
        assert!(matched.contains(&game), "{game} no longer matches ale-py");
    }
    assert!(
        !matched.contains(&"Seaquest"),
        "Seaquest now matches: update the README"
    );
}

use rac_envs::registry::{available, AtariVariant, EnvKind};

const PAPER_GAMES: [&str; 4] = ["alien", "boxing", "breakout", "seaquest"];

/// Runs the env checker (seed determinism across fresh and re-seeded instances, spaces, finite
/// rewards, reset after the end, bad actions and step-before-reset as errors) on the registered
/// Atari envs that `pick` gives a step count; returns how many it checked.
fn check_atari(pick: impl Fn(&str, AtariVariant) -> Option<usize>) -> usize {
    use rac_envs::checker::check_env_with;
    let mut checked = 0;
    for spec in available().filter(|s| s.needs_atari) {
        let EnvKind::Atari { rom, variant } = spec.kind else {
            unreachable!()
        };
        let Some(steps) = pick(rom, variant) else {
            continue;
        };
        // NoFrameskip-v4 has no randomness (no sticky actions, no no-ops), as in ale-py.
        let seed_matters = variant != AtariVariant::NoFrameskipV4;
        let report = check_env_with(&|| rac_envs::make(spec.id), 3, steps, seed_matters)
            .unwrap_or_else(|e| panic!("{}: {e}", spec.id));
        assert!(
            report.problems.is_empty(),
            "{}: {:#?}",
            spec.id,
            report.problems
        );
        if matches!(variant, AtariVariant::Dqn { .. }) && rom != "boxing" {
            assert!(
                report.episodes >= 1,
                "{}: no episode ended in {steps} steps",
                spec.id
            );
        }
        checked += 1;
    }
    checked
}

/// The paper's four games in every variant; the DQN stacks for 800 steps, in which a life is
/// lost (an episode of the stack) in all but Boxing (no lives; a bout is ~1780 steps).
#[test]
fn the_papers_atari_games_pass_the_checker_in_every_variant() {
    let n = check_atari(|rom, variant| {
        PAPER_GAMES.contains(&rom).then_some(match variant {
            AtariVariant::Dqn { .. } => 800,
            _ => 200,
        })
    });
    assert_eq!(n, 4 * 4);
}

/// Every other game ALE 0.6 plays, as `NoFrameskip-v4`, 60 random steps each (it loads, steps,
/// is seeded, and its spaces hold); in two halves, which the test harness runs side by side.
fn other_games(half: usize) -> usize {
    let others: Vec<&str> = rac_envs::atari::roms::ALE_06_GAMES
        .iter()
        .copied()
        .filter(|g| !PAPER_GAMES.contains(g))
        .collect();
    check_atari(|rom, variant| {
        let i = others.iter().position(|g| *g == rom)?;
        (variant == AtariVariant::NoFrameskipV4 && i % 2 == half).then_some(60)
    })
}

#[test]
fn every_other_atari_game_passes_the_checker_first_half() {
    assert_eq!(other_games(0), 36);
}

#[test]
fn every_other_atari_game_passes_the_checker_second_half() {
    assert_eq!(other_games(1), 36);
}
