//! MinAtar games against the `minatar` package 1.0.15 (tests/reference/minatar_stats.py):
//! random-policy statistics over 1000 seeded episodes (500 for Freeway, whose episodes are
//! 2501 frames). Required: the mean return and the mean
//! length each agree within 3 combined standard errors (`|m1 - m2| <= 3 sqrt(se1^2 + se2^2)`).

#[path = "../../../tests/support/reference_python.rs"]
mod reference_python;

use rac_envs::{make, Action, Space};
use rand::{Rng, SeedableRng};
use reference_python::{python_or_skip, repo_root};
use serde::Deserialize;
use std::process::Command;

#[derive(Debug, Deserialize)]
struct Stats {
    mean_return: f64,
    se_return: f64,
    mean_length: f64,
    se_length: f64,
}

fn mean_se(xs: &[f64]) -> (f64, f64) {
    let n = xs.len() as f64;
    let mean = xs.iter().sum::<f64>() / n;
    let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0);
    (mean, (var / n).sqrt())
}

fn rac_stats(id: &str, episodes: usize) -> Stats {
    let mut env = make(id).unwrap();
    let Space::Discrete { n } = *env.action_space() else {
        panic!("{id}: discrete actions expected")
    };
    let mut policy = rand_chacha::ChaCha8Rng::seed_from_u64(7);
    let (mut returns, mut lengths) = (Vec::new(), Vec::new());
    for k in 0..episodes {
        env.reset(Some(1_000 + k as u64));
        let (mut ret, mut len) = (0.0, 0.0);
        loop {
            let step = env
                .step(&Action::Discrete(policy.random_range(0..n)))
                .unwrap();
            ret += step.reward;
            len += 1.0;
            if step.terminated || step.truncated {
                break;
            }
        }
        returns.push(ret);
        lengths.push(len);
    }
    let ((mean_return, se_return), (mean_length, se_length)) =
        (mean_se(&returns), mean_se(&lengths));
    Stats {
        mean_return,
        se_return,
        mean_length,
        se_length,
    }
}

fn compare(id: &str, package_game: &str, minimal: bool, episodes: usize) {
    let Some(python) = python_or_skip(&format!("MinAtar reference {id}")) else {
        return;
    };
    let mut cmd = Command::new(python);
    cmd.arg(repo_root().join("tests/reference/minatar_stats.py"))
        .args(["--game", package_game, "--episodes", &episodes.to_string()]);
    if minimal {
        cmd.arg("--minimal");
    }
    let out = cmd.output().expect("python runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let reference: Stats = serde_json::from_slice(&out.stdout).unwrap();
    let ours = rac_stats(id, episodes);
    eprintln!("{id}: rac {ours:?}\n{id}: minatar {reference:?}");
    let within =
        |a: f64, sa: f64, b: f64, sb: f64| (a - b).abs() <= 3.0 * (sa * sa + sb * sb).sqrt();
    assert!(
        within(
            ours.mean_return,
            ours.se_return,
            reference.mean_return,
            reference.se_return
        ),
        "{id}: mean return {} vs the package's {} (3 combined SE)",
        ours.mean_return,
        reference.mean_return
    );
    assert!(
        within(
            ours.mean_length,
            ours.se_length,
            reference.mean_length,
            reference.se_length
        ),
        "{id}: mean length {} vs the package's {} (3 combined SE)",
        ours.mean_length,
        reference.mean_length
    );
}

#[test]
fn breakout_matches_the_package() {
    compare("MinAtar/Breakout-v0", "breakout", false, 1000);
    compare("MinAtar/Breakout-v1", "breakout", true, 1000);
}

#[test]
fn asterix_matches_the_package() {
    compare("MinAtar/Asterix-v0", "asterix", false, 1000);
    compare("MinAtar/Asterix-v1", "asterix", true, 1000);
}

#[test]
fn freeway_matches_the_package() {
    compare("MinAtar/Freeway-v0", "freeway", false, 500);
    compare("MinAtar/Freeway-v1", "freeway", true, 500);
}

#[test]
fn seaquest_matches_the_package() {
    compare("MinAtar/Seaquest-v0", "seaquest", false, 1000);
    compare("MinAtar/Seaquest-v1", "seaquest", true, 1000);
}

#[test]
fn space_invaders_matches_the_package() {
    compare("MinAtar/SpaceInvaders-v0", "space_invaders", false, 1000);
    compare("MinAtar/SpaceInvaders-v1", "space_invaders", true, 1000);
}
