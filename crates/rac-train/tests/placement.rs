//! `--optimizer host|device` and `--replay host|device`: on flex the device-resident update and
//! the device copy of the replay buffer give the host run's numbers bit for bit (eval.csv and
//! every logged loss equal, continuous and discrete), config.json records the choices, a
//! divergence on the device path is found at its periodic check and keeps the last checkpoint,
//! and a device copy that cannot fit is refused before anything is allocated.
#[path = "../../../tests/support/cli.rs"]
mod cli;
use cli::{assert_one_line_error, diverging_run, ok, rac, scratch, EXP_ON_HALFCHEETAH};

/// Pendulum, tsallis with a learned lambda, and `extra`.
fn run(name: &str, extra: &[&str]) -> (std::path::PathBuf, std::process::Output) {
    run_env(name, &["--env", "Pendulum", "--reg", "tsallis"], extra)
}

fn run_env(name: &str, env: &[&str], extra: &[&str]) -> (std::path::PathBuf, std::process::Output) {
    let dir = scratch(name);
    let mut args = env.to_vec();
    args.extend([
        "--lambda",
        "auto",
        "--total-steps",
        "2000",
        "--learning-starts",
        "300",
        "--eval-every",
        "1000",
        "--eval-episodes",
        "2",
        "--batch-size",
        "64",
        "--hidden",
        "32,32",
        "--seed",
        "4",
        "--run-dir",
        dir.to_str().unwrap(),
    ]);
    args.extend(extra);
    let out = rac(&args);
    (dir, out)
}

fn read(dir: &std::path::Path, file: &str) -> String {
    std::fs::read_to_string(dir.join(file)).unwrap()
}

/// The rows of metrics.csv that are not wall-clock measurements.
fn numbers(metrics: &str) -> Vec<&str> {
    metrics.lines().filter(|l| !l.contains("perf/")).collect()
}

#[test]
fn the_device_optimizer_trains_the_host_run_on_flex() {
    let (host, out) = run("placement_host", &["--optimizer", "host"]);
    ok(&out);
    let (device, out) = run(
        "placement_device",
        &["--optimizer", "device", "--sync-every", "7"],
    );
    ok(&out);
    assert_eq!(read(&host, "eval.csv"), read(&device, "eval.csv"));
    let (h, d) = (read(&host, "metrics.csv"), read(&device, "metrics.csv"));
    assert_eq!(numbers(&h), numbers(&d));
    assert!(h.contains("train/lambda") && h.contains("train/critic_loss"));
    let config: serde_json::Value = serde_json::from_str(&read(&device, "config.json")).unwrap();
    assert_eq!(
        (config["optimizer"].as_str(), config["sync_every"].as_u64()),
        (Some("device"), Some(7))
    );
    let config: serde_json::Value = serde_json::from_str(&read(&host, "config.json")).unwrap();
    assert_eq!(config["optimizer"], "host");
}

#[test]
fn the_device_replay_trains_the_host_run_on_flex() {
    // Continuous (Pendulum, the update's noise uploaded apart from the batch) and discrete
    // (CartPole's sparse head, no noise), each with the device optimizer too.
    for (env, reg) in [("Pendulum", "tsallis"), ("CartPole", "cos")] {
        let args = ["--env", env, "--reg", reg];
        let name = |side: &str| format!("replay_{env}_{side}");
        let (host, out) = run_env(&name("host"), &args, &["--replay", "host"]);
        ok(&out);
        let both = ["--replay", "device", "--optimizer", "device"];
        for (side, extra) in [("device", &both[..2]), ("both", &both[..])] {
            let (device, out) = run_env(&name(side), &args, extra);
            ok(&out);
            assert_eq!(
                read(&host, "eval.csv"),
                read(&device, "eval.csv"),
                "{env} {side}"
            );
            let (h, d) = (read(&host, "metrics.csv"), read(&device, "metrics.csv"));
            assert_eq!(numbers(&h), numbers(&d), "{env} {side}");
            let config: serde_json::Value =
                serde_json::from_str(&read(&device, "config.json")).unwrap();
            assert_eq!(config["replay"], "device");
        }
    }
}

#[test]
fn a_device_replay_that_cannot_fit_is_refused_before_it_is_allocated() {
    // A Pendulum buffer of 60% of the available memory fits; with its copy (as large) it does
    // not, and the run stops before allocating either.
    let info = std::fs::read_to_string("/proc/meminfo").expect("Linux /proc/meminfo");
    let kb: usize = info
        .lines()
        .find(|l| l.starts_with("MemAvailable:"))
        .and_then(|l| l.split_whitespace().nth(1)?.parse().ok())
        .expect("MemAvailable");
    // 4 bytes x (2 x 3 obs + 1 action + reward + terminated) per transition, on either side.
    let capacity = (0.6 * (kb * 1024) as f64 / 36.0) as usize;
    let (size, dir) = (capacity.to_string(), scratch("replay_too_big"));
    assert_one_line_error(
        &[
            "--run-dir",
            dir.to_str().unwrap(),
            "--env",
            "Pendulum",
            "--replay",
            "device",
            "--buffer-size",
            &size,
            "--total-steps",
            &size,
        ],
        "pass --replay host or a smaller --buffer-size",
    );
}

#[test]
fn a_divergence_on_the_device_path_is_found_at_its_check_and_keeps_the_checkpoint() {
    // exp's raw phi overflows on HalfCheetah's first batch (train_cli.rs has the host case).
    let extra = [
        "--density-extension",
        "raw",
        "--optimizer",
        "device",
        "--sync-every",
        "10",
    ];
    let (err, finished, step) =
        diverging_run("placement_diverge", &[EXP_ON_HALFCHEETAH, &extra].concat());
    assert!(
        err.contains("critic loss of an update since the last check"),
        "{err}"
    );
    assert!(err.contains("went back 10 updates"), "{err}");
    assert!(err.contains("the checkpoint of step 100"), "{err}");
    assert_eq!(step, 100);
    assert_eq!(finished["reason"], "non_finite");
}

#[test]
fn a_bad_placement_is_a_one_line_error() {
    for flag in ["--optimizer", "--replay"] {
        assert_one_line_error(
            &["--env", "Pendulum", flag, "gpu"],
            "'gpu' is not one of auto (the measured choice per backend), host, device",
        );
    }
}
