//! `rac-train --env ...`: a short real training run writes its run directory, and bad input is a
//! one-line error with exit code 2.
#[path = "../../../tests/support/cli.rs"]
mod cli;
use cli::{assert_one_line_error, diverging_run, rac, EXP_ON_HALFCHEETAH};

#[test]
fn a_short_pendulum_run_writes_config_eval_and_metrics() {
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("train_pendulum");
    let _ = std::fs::remove_dir_all(&dir);
    let out = rac(&[
        "--env",
        "Pendulum",
        "--reg",
        "tsallis",
        "--lambda",
        "0.1",
        "--total-steps",
        "1200",
        "--learning-starts",
        "200",
        "--eval-every",
        "600",
        "--eval-episodes",
        "2",
        "--batch-size",
        "64",
        "--seed",
        "1",
        "--run-dir",
        dir.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let eval = std::fs::read_to_string(dir.join("eval.csv")).unwrap();
    let lines: Vec<&str> = eval.lines().collect();
    assert_eq!(lines[0], "step,mean_return,std_return");
    assert_eq!(lines.len(), 3, "{eval}");
    for line in &lines[1..] {
        let fields: Vec<f64> = line.split(',').map(|f| f.parse().unwrap()).collect();
        // Pendulum returns over 200 steps lie in [-16.3 * 200, 0].
        assert!(
            fields[1] <= 0.0 && fields[1] >= -3300.0 && fields[2] >= 0.0,
            "{line}"
        );
    }
    let metrics = std::fs::read_to_string(dir.join("metrics.csv")).unwrap();
    assert!(metrics.starts_with("step,tag,value\n"));
    for tag in [
        "rollout/ep_return",
        "train/critic_loss",
        "train/actor_loss",
        "train/q_mean",
        "train/lambda",
        "eval/return",
        "diag/entropy",
        "diag/h_phi",
        "diag/twin_gap",
        "diag/td_error",
        "diag/target_mean",
        "diag/critic_grad_norm",
        "diag/actor_grad_norm",
    ] {
        assert!(
            metrics.contains(&format!(",{tag},")),
            "{tag} missing from metrics.csv"
        );
    }
    // Pendulum's episodes are cut at 200 steps, fewer than the 459 of margin that gamma 0.99
    // asks of a cut episode: no state has a usable Monte Carlo return.
    assert!(!metrics.contains(",eval/q_bias,"), "{metrics}");
    // The wall-clock rows go to perf.csv.
    let perf = std::fs::read_to_string(dir.join("perf.csv")).unwrap();
    assert!(perf.contains(",perf/sps,"), "{perf}");
    assert!(!metrics.contains(",perf/"), "{metrics}");
    let config: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("config.json")).unwrap()).unwrap();
    assert_eq!(config["reg"], "tsallis");
    assert_eq!(config["hidden"], serde_json::json!([256, 256]));
    assert_eq!(config["total_steps"], 1200);
}

#[test]
fn bad_training_input_is_a_one_line_error() {
    let cases: [(&[&str], &str); 4] = [
        (&["--env", "Hopperr"], "did you mean 'Hopper'"),
        (&["--env", "Pendulum", "--lambda", "0"], "lambda"),
        (&["--env", "Pendulum", "--reg", "tsalis"], "tsalis"),
        (&["--env", "CartPole", "--total-steps", "0"], "at least 1"),
    ];
    for (args, needle) in cases {
        assert_one_line_error(args, needle);
    }
}

#[test]
fn a_short_cartpole_run_uses_the_discrete_agent_and_logs_sparsity() {
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("train_cartpole");
    let _ = std::fs::remove_dir_all(&dir);
    let out = rac(&[
        "--env",
        "CartPole",
        "--reg",
        "tsallis",
        "--lambda",
        "0.05",
        "--total-steps",
        "1000",
        "--learning-starts",
        "200",
        "--eval-every",
        "1000",
        "--eval-episodes",
        "2",
        "--batch-size",
        "64",
        "--run-dir",
        dir.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let metrics = std::fs::read_to_string(dir.join("metrics.csv")).unwrap();
    let sparsity: Vec<f64> = metrics
        .lines()
        .filter(|l| l.contains(",train/policy_sparsity,"))
        .map(|l| l.rsplit(',').next().unwrap().parse().unwrap())
        .collect();
    assert!(
        !sparsity.is_empty() && sparsity.iter().all(|s| (0.0..=1.0).contains(s)),
        "{sparsity:?}"
    );
    let scalar = |tag: &str| -> f64 {
        let row = metrics
            .lines()
            .find(|l| l.contains(&format!(",{tag},")))
            .unwrap_or_else(|| panic!("{tag} missing from metrics.csv"));
        row.rsplit(',').next().unwrap().parse().unwrap()
    };
    // The discrete diagnostics, in their ranges for 2 actions.
    let entropy = scalar("diag/entropy");
    assert!(
        (0.0..=2f64.ln() + 1e-6).contains(&entropy),
        "entropy {entropy}"
    );
    let max_prob = scalar("diag/max_prob");
    assert!(
        (0.5 - 1e-6..=1.0 + 1e-6).contains(&max_prob),
        "max_prob {max_prob}"
    );
    assert!(scalar("diag/q_spread") >= 0.0);
    // The critics against Monte Carlo returns: early CartPole episodes end at a terminal state,
    // so their states count; the returns of 1 per step lie in [1, 100) for gamma 0.99.
    let (q, g, bias) = (
        scalar("eval/q_estimate"),
        scalar("eval/mc_return"),
        scalar("eval/q_bias"),
    );
    assert!((1.0..100.0).contains(&g), "mc_return {g}");
    assert!((bias - (q - g)).abs() < 1e-9, "{q} - {g} != {bias}");
    let eval = std::fs::read_to_string(dir.join("eval.csv")).unwrap();
    let ret: f64 = eval
        .lines()
        .last()
        .unwrap()
        .split(',')
        .nth(1)
        .unwrap()
        .parse()
        .unwrap();
    assert!(
        (1.0..=500.0).contains(&ret),
        "CartPole returns lie in [1, 500]: {ret}"
    );
}

#[test]
fn configs_parse_and_flags_override_them() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../configs");
    for name in ["hopper.toml", "pendulum.toml", "cartpole.toml"] {
        // An unknown env would fail before training; a zero step count fails after parsing.
        let out = rac(&[
            "--config",
            root.join(name).to_str().unwrap(),
            "--total-steps",
            "0",
        ]);
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains("at least 1"), "{name}: {err}");
    }
    let bad = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("bad_config.toml");
    std::fs::write(&bad, "env = \"Pendulum\"\nlamda = 0.1\n").unwrap();
    let out = rac(&["--config", bad.to_str().unwrap()]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        err.contains("line 2 at `lamda`: unknown field `lamda`") && !err.contains("panicked"),
        "{err}"
    );
    // Errors toml reports without a line get the line and the text there.
    for (text, want) in [
        (
            "env = \"Pendulum\"\n\nenv = \"Hopper\"\n",
            "line 3 at `env`: duplicate key",
        ),
        (
            "env = \"Pendulum\"\ntotal_steps = -5\n",
            "line 2 at `-5`: invalid value",
        ),
    ] {
        std::fs::write(&bad, text).unwrap();
        let out = rac(&["--config", bad.to_str().unwrap()]);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{err}");
        assert!(err.contains(want), "{text:?}: want {want:?} in {err}");
    }
}

#[test]
fn a_run_resumes_from_its_checkpoint_and_its_policy_can_be_evaluated() {
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("train_resume");
    let _ = std::fs::remove_dir_all(&dir);
    let d = dir.to_str().unwrap();
    let common = [
        "--eval-every",
        "400",
        "--eval-episodes",
        "1",
        "--batch-size",
        "32",
        "--learning-starts",
        "100",
        "--checkpoint-every",
        "400",
    ];
    let first = [
        &[
            "--env",
            "Pendulum",
            "--lambda",
            "auto",
            "--total-steps",
            "800",
            "--run-dir",
            d,
        ][..],
        &common[..],
    ]
    .concat();
    let out = rac(&first);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let state: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("checkpoint/state.json")).unwrap())
            .unwrap();
    assert_eq!(state["step"], 800);
    for file in [
        "actor.bpk",
        "critic.bpk",
        "critic_target.bpk",
        "actor_opt.bpk",
        "critic_opt.bpk",
        "log_lambda.bpk",
        "lambda_opt.bpk",
    ] {
        assert!(
            dir.join("checkpoint").join(file).is_file(),
            "{file} missing from the checkpoint"
        );
    }
    // Resuming at the end is refused with a hint; a larger --total-steps continues.
    let out = rac(&["--resume", d]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--total-steps larger than"));
    let out = rac(&["--resume", d, "--total-steps", "1200"]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success() && err.contains("resuming"), "{err}");
    let eval = std::fs::read_to_string(dir.join("eval.csv")).unwrap();
    let steps: Vec<&str> = eval
        .lines()
        .skip(1)
        .map(|l| l.split(',').next().unwrap())
        .collect();
    assert_eq!(steps, ["400", "800", "1200"], "{eval}");
    let state: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("checkpoint/state.json")).unwrap())
            .unwrap();
    assert_eq!(state["step"], 1200);
    let out = rac(&["eval", "--checkpoint", d, "--episodes", "2"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value =
        serde_json::from_str(String::from_utf8_lossy(&out.stdout).trim()).unwrap();
    assert_eq!(v["episodes"], 2);
    assert!(
        v["mean_return"]
            .as_f64()
            .is_some_and(|r| (-3300.0..=0.0).contains(&r)),
        "{v}"
    );
    let out = rac(&["eval", "--checkpoint", "/nonexistent/run"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("not a rac run directory"));
}

/// The same exp run with the default continuous face (the tangent extension of phi beyond
/// density 1) trains to the end: every logged loss finite, and config.json records the
/// extension.
#[test]
fn exp_on_halfcheetah_trains_with_the_tangent_extension() {
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("exp_tangent");
    let _ = std::fs::remove_dir_all(&dir);
    // Losses are logged every 1000 steps: run to 1000.
    let mut args: Vec<&str> = EXP_ON_HALFCHEETAH
        .iter()
        .map(|a| if *a == "400" { "1000" } else { a })
        .collect();
    args.extend(["--eval-episodes", "1", "--run-dir", dir.to_str().unwrap()]);
    let out = rac(&args);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let finished = std::fs::read_to_string(dir.join("finished.json")).unwrap();
    assert!(finished.contains("total_steps"), "{finished}");
    let metrics = std::fs::read_to_string(dir.join("metrics.csv")).unwrap();
    let losses: Vec<f64> = metrics
        .lines()
        .filter(|l| l.contains("train/critic_loss") || l.contains("train/actor_loss"))
        .map(|l| l.rsplit(',').next().unwrap().parse().unwrap())
        .collect();
    assert!(
        !losses.is_empty() && losses.iter().all(|v| v.is_finite()),
        "{losses:?}"
    );
    let config: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("config.json")).unwrap()).unwrap();
    assert_eq!(config["density_extension"], "tangent");
}

#[test]
fn a_bad_density_extension_is_a_one_line_error() {
    assert_one_line_error(
        &["--env", "Pendulum", "--density-extension", "linear"],
        "unknown density extension 'linear': use 'tangent' (the default) or 'raw'",
    );
}

#[test]
fn a_non_finite_loss_stops_the_run_and_checkpoints_the_state_it_came_from() {
    // exp's raw phi = e - e^x overflows on HalfCheetah's first batch (docs/regularizers.md):
    // one sampled density above ~45 is enough, which a batch of 256 holds for most seeds (5 of
    // the seeds 0-5; seed 3 is one).
    let (err, finished, step) = diverging_run(
        "diverge_loss",
        &[EXP_ON_HALFCHEETAH, &["--density-extension", "raw"]].concat(),
    );
    assert!(err.contains("critic loss is not finite"), "{err}");
    assert!(
        err.contains("the state before this step (step 100) is saved"),
        "{err}"
    );
    assert_eq!(
        finished,
        serde_json::json!({"step": 100, "reason": "non_finite"})
    );
    assert_eq!(step, 100);
}

#[test]
fn broken_weights_stop_the_run_and_keep_the_last_good_checkpoint() {
    // A learning rate of 1e30 leaves finite losses but weights whose forward pass overflows: the
    // first action after the first update is NaN. The step-50 checkpoint must survive.
    let (err, finished, step) = diverging_run(
        "diverge_weights",
        &[
            "--env",
            "Pendulum",
            "--reg",
            "shannon",
            "--lambda",
            "0.1",
            "--lr",
            "1e30",
            "--learning-starts",
            "50",
            "--total-steps",
            "300",
            "--eval-every",
            "100",
            "--hidden",
            "16,16",
            "--batch-size",
            "16",
            "--checkpoint-every",
            "50",
        ],
    );
    assert!(err.contains("is not finite"), "{err}");
    assert!(err.contains("the checkpoint of step 50"), "{err}");
    assert_eq!(finished["reason"], "non_finite", "{finished}");
    assert_eq!(step, 50, "the good checkpoint was overwritten");
}
