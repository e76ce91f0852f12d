//! The reference runs (shared via `#[path]`): short runs, one per learner and env family and one
//! per other branch of an update, whose `eval.csv` and `metrics.csv` define the numerics
//! identity (`tests/numerics_identity.rs`, `rac_train::train::numerics::GOLDEN`) and which a
//! change of structure must leave byte-equal: a learned lambda (Pendulum), the discrete sparse
//! and softmax heads (CartPole tsallis and shannon), the MinAtar CNN, HalfCheetah exp, Hopper
//! shannon, and the critic-first order with the device optimizer, its guard and the device
//! replay.
#![allow(dead_code)]

/// Small networks and minibatches, so that all run in seconds.
const SMALL: &[&str] = &["--hidden", "32,32", "--batch-size", "32"];
/// Classic control: 1500 steps, 500 of them random, an evaluation of 2 episodes every 500.
const CLASSIC: &[&str] = &[
    "--total-steps",
    "1500",
    "--learning-starts",
    "500",
    "--eval-every",
    "500",
    "--eval-episodes",
    "2",
];
/// MuJoCo: 800 steps, 300 random, an evaluation of 1 episode every 400.
const MUJOCO: &[&str] = &[
    "--total-steps",
    "800",
    "--learning-starts",
    "300",
    "--eval-every",
    "400",
    "--eval-episodes",
    "1",
];

/// `(name, schedule, the run's own flags)`; [`flags`] puts them together.
const RUNS: &[(&str, &[&str], &[&str])] = &[
    (
        "pendulum-tsallis-auto",
        CLASSIC,
        &[
            "--env", "Pendulum", "--reg", "tsallis", "--lambda", "auto", "--seed", "3",
        ],
    ),
    (
        "cartpole-tsallis",
        CLASSIC,
        &[
            "--env", "CartPole", "--reg", "tsallis", "--lambda", "0.1", "--seed", "1",
        ],
    ),
    (
        "hopper-shannon",
        MUJOCO,
        &[
            "--env", "Hopper", "--reg", "shannon", "--lambda", "0.1", "--seed", "0",
        ],
    ),
    (
        "minatar-breakout-cos",
        &[
            "--total-steps",
            "700",
            "--learning-starts",
            "500",
            "--eval-every",
            "350",
            "--eval-episodes",
            "1",
        ],
        // MinAtar's CNN at its own size; only the minibatch is small.
        &[
            "--env",
            "MinAtar/Breakout",
            "--reg",
            "cos",
            "--lambda",
            "0.01",
            "--seed",
            "2",
        ],
    ),
    (
        "cartpole-shannon-softmax",
        CLASSIC,
        &[
            "--env", "CartPole", "--reg", "shannon", "--lambda", "0.1", "--seed", "4",
        ],
    ),
    (
        "halfcheetah-exp",
        MUJOCO,
        &[
            "--env",
            "HalfCheetah",
            "--reg",
            "exp",
            "--lambda",
            "0.1",
            "--seed",
            "0",
        ],
    ),
    (
        "pendulum-shannon-auto-critic-first-device",
        CLASSIC,
        &[
            "--env",
            "Pendulum",
            "--reg",
            "shannon",
            "--lambda",
            "auto",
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

/// The names of the reference runs, in order.
pub fn names() -> Vec<&'static str> {
    RUNS.iter().map(|(name, _, _)| *name).collect()
}

/// The flags of reference run `name` (without `--run-dir`).
pub fn flags(name: &str) -> Vec<&'static str> {
    let (_, schedule, own) = RUNS
        .iter()
        .find(|(n, _, _)| *n == name)
        .unwrap_or_else(|| panic!("no reference run {name}"));
    let small: &[&str] = if name.starts_with("minatar") {
        &["--batch-size", "16"]
    } else {
        SMALL
    };
    [*own, *schedule, small].concat()
}
