//! The numerics identity holds: short reference runs, one per learner and env family, give
//! `eval.csv` and `metrics.csv` whose hashes are those recorded for this numerics version and
//! these kernels (`rac_train::train::checkpoint::numerics::GOLDEN`). A change that moves any of them
//! changes the numbers of runs, so it must bump `NUMERICS_VERSION` and record the new hashes
//! (this test prints them); otherwise runs of two codes would carry one identity and `plot`
//! would compare them as one numerics.
//!
//! Kernels with no recorded hashes (a CPU of another SIMD level than the ones recorded) cannot
//! be checked: the test fails and prints the rows to add.

#[path = "../../../tests/support/cli.rs"]
mod cli;

use cli::rac;
use rac_train::train::checkpoint::numerics::{fnv1a, kernels, numerics, GOLDEN};
use rac_train::train::DeviceArg;
use std::path::Path;

/// `(name, flags)`: small networks and few updates, so that all run in seconds. They are the
/// refactors' reference runs too (a change of structure must leave them byte-equal): a learned
/// lambda (Pendulum), the discrete sparse and softmax heads (CartPole tsallis and shannon), the
/// MinAtar CNN, HalfCheetah exp, Hopper shannon, and the other branches of an update (the
/// critic-first order, the device optimizer with its guard, the device replay).
const RUNS: &[(&str, &[&str])] = &[
    (
        "pendulum-tsallis-auto",
        &[
            "--env",
            "Pendulum",
            "--reg",
            "tsallis",
            "--lambda",
            "auto",
            "--total-steps",
            "1500",
            "--learning-starts",
            "500",
            "--eval-every",
            "500",
            "--eval-episodes",
            "2",
            "--hidden",
            "32,32",
            "--batch-size",
            "32",
            "--seed",
            "3",
        ],
    ),
    (
        "cartpole-tsallis",
        &[
            "--env",
            "CartPole",
            "--reg",
            "tsallis",
            "--lambda",
            "0.1",
            "--total-steps",
            "1500",
            "--learning-starts",
            "500",
            "--eval-every",
            "500",
            "--eval-episodes",
            "2",
            "--hidden",
            "32,32",
            "--batch-size",
            "32",
            "--seed",
            "1",
        ],
    ),
    (
        "hopper-shannon",
        &[
            "--env",
            "Hopper",
            "--reg",
            "shannon",
            "--lambda",
            "0.1",
            "--total-steps",
            "800",
            "--learning-starts",
            "300",
            "--eval-every",
            "400",
            "--eval-episodes",
            "1",
            "--hidden",
            "32,32",
            "--batch-size",
            "32",
            "--seed",
            "0",
        ],
    ),
    (
        "minatar-breakout-cos",
        &[
            "--env",
            "MinAtar/Breakout",
            "--reg",
            "cos",
            "--lambda",
            "0.01",
            "--total-steps",
            "700",
            "--learning-starts",
            "500",
            "--eval-every",
            "350",
            "--eval-episodes",
            "1",
            "--batch-size",
            "16",
            "--seed",
            "2",
        ],
    ),
    (
        "cartpole-shannon-softmax",
        &[
            "--env",
            "CartPole",
            "--reg",
            "shannon",
            "--lambda",
            "0.1",
            "--total-steps",
            "1500",
            "--learning-starts",
            "500",
            "--eval-every",
            "500",
            "--eval-episodes",
            "2",
            "--hidden",
            "32,32",
            "--batch-size",
            "32",
            "--seed",
            "4",
        ],
    ),
    (
        "halfcheetah-exp",
        &[
            "--env",
            "HalfCheetah",
            "--reg",
            "exp",
            "--lambda",
            "0.1",
            "--total-steps",
            "800",
            "--learning-starts",
            "300",
            "--eval-every",
            "400",
            "--eval-episodes",
            "1",
            "--hidden",
            "32,32",
            "--batch-size",
            "32",
            "--seed",
            "0",
        ],
    ),
    (
        "pendulum-shannon-auto-critic-first-device",
        &[
            "--env",
            "Pendulum",
            "--reg",
            "shannon",
            "--lambda",
            "auto",
            "--total-steps",
            "1500",
            "--learning-starts",
            "500",
            "--eval-every",
            "500",
            "--eval-episodes",
            "2",
            "--hidden",
            "32,32",
            "--batch-size",
            "32",
            "--seed",
            "5",
            "--update-order",
            "critic-first",
            "--optimizer",
            "device",
            "--sync-every",
            "7",
            "--replay",
            "device",
        ],
    ),
];

fn hash_of(dir: &Path) -> u64 {
    let mut bytes = std::fs::read(dir.join("eval.csv")).unwrap();
    bytes.extend(std::fs::read(dir.join("metrics.csv")).unwrap());
    fnv1a(&bytes)
}

#[test]
fn reference_runs_hash_to_the_recorded_numerics() {
    let root = Path::new(env!("CARGO_TARGET_TMPDIR")).join("numerics_identity");
    let _ = std::fs::remove_dir_all(&root);
    let k = kernels(DeviceArg::Flex);
    let mut wrong = Vec::new();
    let mut rows = Vec::new();
    for (name, flags) in RUNS {
        let dir = root.join(name);
        let out = rac(&[flags, &["--run-dir", dir.to_str().unwrap()][..]].concat());
        assert!(
            out.status.success(),
            "{name}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        let recorded = std::fs::read_to_string(dir.join("numerics.json")).unwrap();
        assert!(recorded.contains(&numerics(DeviceArg::Flex)), "{recorded}");
        let got = hash_of(&dir);
        rows.push(format!("    (\"{k}\", \"{name}\", 0x{got:016x}),"));
        match GOLDEN.iter().find(|(gk, gn, _)| *gk == k && gn == name) {
            Some((_, _, want)) if *want == got => {}
            Some((_, _, want)) => {
                wrong.push(format!("{name}: 0x{got:016x}, recorded 0x{want:016x}"))
            }
            None => wrong.push(format!("{name}: no hash recorded for kernels {k}")),
        }
    }
    assert!(
        wrong.is_empty(),
        "the reference runs do not give the numbers recorded for {} ({}). If the change was \
         meant to alter runs' numbers, bump NUMERICS_VERSION in crates/rac-train/src/train/checkpoint/numerics.rs \
         and set GOLDEN's rows for these kernels to:\n{}",
        numerics(DeviceArg::Flex),
        wrong.join("; "),
        rows.join("\n")
    );
}
