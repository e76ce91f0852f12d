//! `--optimizer host|device`: on flex the device-resident update gives the host run's numbers
//! bit for bit (eval.csv and every logged loss equal), config.json records the choice, and a
//! divergence on the device path is found at its periodic check and keeps the last checkpoint.
#[path = "../../../tests/support/cli.rs"]
mod cli;
use cli::{assert_one_line_error, diverging_run, ok, rac, scratch, EXP_ON_HALFCHEETAH};

fn run(name: &str, extra: &[&str]) -> (std::path::PathBuf, std::process::Output) {
    let dir = scratch(name);
    let mut args = vec![
        "--env",
        "Pendulum",
        "--reg",
        "tsallis",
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
    ];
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
    // The default, auto, is the host Adam on flex.
    let config: serde_json::Value = serde_json::from_str(&read(&host, "config.json")).unwrap();
    assert_eq!(config["optimizer"], "host");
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
fn a_bad_optimizer_is_a_one_line_error() {
    assert_one_line_error(
        &["--env", "Pendulum", "--optimizer", "gpu"],
        "optimizer 'gpu' is not one of auto (host on CPU backends, device on GPUs), host, device",
    );
}
