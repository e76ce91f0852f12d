//! Training options beyond the basics: the update schedule (`--train-freq`,
//! `--gradient-steps`), the replay buffer in checkpoints (`--save-buffer`), `--device`, their
//! bad values, and `rac-train plot` on hand-made run directories.

use std::path::{Path, PathBuf};
use std::process::Output;

#[path = "../../../tests/support/cli.rs"]
mod cli;
use cli::{assert_one_line_error, rac};

fn fresh_dir(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

fn state(dir: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(dir.join("checkpoint/state.json")).unwrap())
        .unwrap()
}

fn ok(out: &Output) -> String {
    let err = String::from_utf8_lossy(&out.stderr).to_string();
    assert!(out.status.success(), "{err}");
    err
}

#[test]
fn train_freq_and_gradient_steps_set_the_number_of_updates() {
    let dir = fresh_dir("options_schedule");
    let out = rac(&[
        "--env",
        "Pendulum",
        "--total-steps",
        "300",
        "--learning-starts",
        "100",
        "--train-freq",
        "4",
        "--gradient-steps",
        "2",
        "--target-update-interval",
        "3",
        "--batch-size",
        "16",
        "--hidden",
        "16,16",
        "--eval-every",
        "300",
        "--eval-episodes",
        "1",
        "--run-dir",
        dir.to_str().unwrap(),
    ]);
    ok(&out);
    // Steps 101..=300 that are multiples of 4: 104, 108, ..., 300 = 50 rounds of 2.
    assert_eq!(state(&dir)["updates"], 100);
    let config: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("config.json")).unwrap()).unwrap();
    assert_eq!(
        (
            &config["train_freq"],
            &config["gradient_steps"],
            &config["target_update_interval"]
        ),
        (&4.into(), &2.into(), &3.into())
    );
}

#[test]
fn save_buffer_puts_the_replay_buffer_in_the_checkpoint_and_resume_restores_it() {
    let dir = fresh_dir("options_buffer");
    let d = dir.to_str().unwrap();
    let common = [
        "--learning-starts",
        "100",
        "--batch-size",
        "16",
        "--hidden",
        "16,16",
        "--eval-every",
        "200",
        "--eval-episodes",
        "1",
    ];
    let mut first = vec![
        "--env",
        "CartPole",
        "--total-steps",
        "400",
        "--save-buffer",
        "--run-dir",
        d,
    ];
    first.extend(common);
    ok(&rac(&first));
    // CartPole: 4 obs + 4 next obs + 1 action + reward + terminated, f32, 400 transitions;
    // the resumed run's buffer holds 600 (min(buffer_size, total_steps)), so they are copied.
    let bin = std::fs::metadata(dir.join("checkpoint/buffer.bin")).unwrap();
    assert_eq!(bin.len(), 400 * 4 * (4 + 4 + 1 + 1 + 1));
    let err = ok(&rac(&["--resume", d, "--total-steps", "600"]));
    assert!(err.contains("400 transitions restored"), "{err}");
    assert_eq!(state(&dir)["step"], 600);
}

#[test]
fn bad_options_and_missing_backends_are_one_line_errors() {
    let cases: [(&[&str], &str); 6] = [
        (
            &["--env", "CartPole", "--train-freq", "0"],
            "train_freq must be at least 1",
        ),
        (
            &["--env", "CartPole", "--tau", "0"],
            "tau must be in (0, 1]",
        ),
        (
            &["--env", "CartPole", "--adam-eps", "0"],
            "adam_eps must be a finite number > 0",
        ),
        (
            &["--env", "CartPole", "--device", "wgpu"],
            "built without the wgpu backend",
        ),
        (
            &["--env", "CartPole", "--device", "tpu"],
            "is not one of flex, ndarray, wgpu, cuda, cuda:N",
        ),
        (
            &["--env", "CartPole", "--device", "cuda:1"],
            "built without the CUDA backend",
        ),
    ];
    for (args, needle) in cases {
        assert_one_line_error(args, needle);
    }
}

#[test]
fn a_refused_start_leaves_no_directory_behind() {
    // The run directory (and the parents it needed) are created for the lock and removed again
    // when the run stops before writing anything; an existing directory stays.
    let root = fresh_dir("options_refused");
    let dir = root.join("a/b");
    for bad in [["--device", "cuda:1"], ["--env", "Hopperr"]] {
        let mut args = vec!["--env", "CartPole", "--run-dir", dir.to_str().unwrap()];
        args.extend(bad);
        assert_one_line_error(&args, "");
        assert!(!root.exists(), "{bad:?} left {}", root.display());
    }
    std::fs::create_dir_all(&dir).unwrap();
    assert_one_line_error(
        &[
            "--env",
            "CartPole",
            "--device",
            "cuda:1",
            "--run-dir",
            dir.to_str().unwrap(),
        ],
        "built without the CUDA backend",
    );
    assert!(dir.exists(), "a directory that was there stays");
}

#[test]
fn plot_averages_seeds_and_writes_curves_and_a_table() {
    let root = fresh_dir("options_plot");
    let runs = [("a", 0, "0.0", "100.0"), ("b", 1, "100.0", "200.0")];
    // Training episodes (step, return): a: 10 at 500, 20 at 1500; b: 30 at 900, 40 and 56
    // at 2000 (a window of eval_every = 1000 steps ends at 1000 and 2000).
    let episodes = [
        "500,rollout/ep_return,10\n1500,rollout/ep_return,20\n",
        "900,rollout/ep_return,30\n2000,rollout/ep_length,7\n2000,rollout/ep_return,40\n\
         2000,rollout/ep_return,56\n",
    ];
    for ((name, seed, r1, r2), episodes) in runs.into_iter().zip(episodes) {
        let dir = root.join(name);
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(
            dir.join("config.json"),
            format!(
                r#"{{"env": "Hopper", "reg": "tsallis", "lambda": 0.1, "seed": {seed}, "eval_every": 1000}}"#
            ),
        )
        .unwrap();
        std::fs::write(
            dir.join("metrics.csv"),
            format!("step,tag,value\n{episodes}"),
        )
        .unwrap();
        std::fs::write(
            dir.join("eval.csv"),
            format!("step,mean_return,std_return\n1000,{r1},1\n2000,{r2},1\n"),
        )
        .unwrap();
    }
    let out = rac(&["plot", root.to_str().unwrap()]);
    ok(&out);
    let table = std::fs::read_to_string(root.join("summary.md")).unwrap();
    // Finals 100 and 200: 150 +- 70.7 (sample std, 100 / sqrt(2)), the t-interval
    // 150 -+ t_{0.975, 1} 50 = 150 -+ 635.3 (scipy: t.ppf(0.975, 1) = 12.7062), IQM 150; mean
    // over training: 50 and 150, 100 -+ 635.3.
    assert!(
        table.contains(
            "| Hopper | tsallis | 0.1 | 2 | 2000 | 150.0 ± 70.7 | [-485.3, 785.3] | 150.0 | 100.0 ± 70.7 | [-535.3, 735.3] | 100.0 | - | - |"
        ),
        "{table}"
    );
    assert_eq!(String::from_utf8_lossy(&out.stdout), table);
    let png = std::fs::read(root.join("curves.png")).unwrap();
    assert_eq!(&png[..4], b"\x89PNG");
    let svg = std::fs::read_to_string(root.join("curves.svg")).unwrap();
    assert!(svg.contains("<svg") && svg.contains("tsallis lambda=0.1"));
    // --curve train: finals 20 and 48 (34 +- 19.8, t-interval 34 -+ 12.7062 * 14); over training
    // (10+20)/2 and (30+48)/2 (27 +- 17.0, 27 -+ 12.7062 * 12).
    let out = rac(&["plot", root.to_str().unwrap(), "--curve", "train"]);
    ok(&out);
    let table = std::fs::read_to_string(root.join("summary-train.md")).unwrap();
    assert!(
        table.contains("| Hopper | tsallis | 0.1 | 2 | 2000 | 34.0 ± 19.8 | [-143.9, 211.9] | 34.0 | 27.0 ± 17.0 | [-125.5, 179.5] | 27.0 | - |")
            && table.contains("the last training episode return of a run"),
        "{table}"
    );
    let json = std::fs::read_to_string(root.join("summary-train.json")).unwrap();
    assert!(json.contains(r#""curve": "train""#), "{json}");
    let svg = std::fs::read_to_string(root.join("curves-train.svg")).unwrap();
    assert!(svg.contains("training episode return"));
    // --min-steps leaves out runs that stopped early.
    let out = rac(&["plot", root.to_str().unwrap(), "--min-steps", "3000"]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("left out (run up to step 2000") && err.contains("2 left out"),
        "{err}"
    );
    let empty = fresh_dir("options_plot_empty");
    std::fs::create_dir_all(&empty).unwrap();
    let out = rac(&["plot", empty.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("no runs under"));
}

/// A 400-step run of a committed config (200 random steps, then learning; one evaluation of
/// `eval_episodes` at step 400) into `dir`; returns stderr.
fn short_run(config: &str, eval_episodes: &str, dir: &Path) -> String {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let out = rac(&[
        "--config",
        root.join("configs").join(config).to_str().unwrap(),
        "--total-steps",
        "400",
        "--learning-starts",
        "200",
        "--eval-every",
        "400",
        "--eval-episodes",
        eval_episodes,
        "--run-dir",
        dir.to_str().unwrap(),
    ]);
    ok(&out)
}

#[test]
fn a_minatar_game_trains_with_the_cnn_through_the_cli() {
    let dir = fresh_dir("options_minatar");
    let err = short_run("minatar-breakout.toml", "2", &dir);
    assert!(err.contains("MinAtar/Breakout-v1"), "{err}");
    // Steps 201..=400 with train_freq 4: 50 gradient steps.
    assert_eq!(state(&dir)["updates"], 50);
    let eval = std::fs::read_to_string(dir.join("eval.csv")).unwrap();
    assert!(
        eval.lines().nth(1).is_some_and(|l| l.starts_with("400,")),
        "{eval}"
    );
}

/// Real Atari through the CLI (`--features atari`): the DQN stack of Breakout, the Nature CNN,
/// byte observations in the replay buffer, and episodes reported as whole games with raw
/// returns.
#[cfg(feature = "atari")]
#[test]
fn an_atari_game_trains_with_the_nature_cnn_through_the_cli() {
    let dir = fresh_dir("options_atari");
    let err = short_run("atari-breakout.toml", "1", &dir);
    // 400 transitions of 2 x 84x84x4 bytes + action, reward, terminated (4 bytes each).
    assert!(
        err.contains("Breakout-dqn") && err.contains("replay buffer 22.6 MB"),
        "{err}"
    );
    assert_eq!(state(&dir)["updates"], 50);
    let eval = std::fs::read_to_string(dir.join("eval.csv")).unwrap();
    assert!(
        eval.lines().nth(1).is_some_and(|l| l.starts_with("400,")),
        "{eval}"
    );
    // Random Breakout games last ~130-200 steps of the stack (5 lives): whole games are
    // reported, so every logged length is longer than one life's.
    let metrics = std::fs::read_to_string(dir.join("metrics.csv")).unwrap();
    let lengths: Vec<f64> = metrics
        .lines()
        .filter(|l| l.contains("rollout/ep_length"))
        .map(|l| l.rsplit(',').next().unwrap().parse().unwrap())
        .collect();
    assert!(!lengths.is_empty(), "{metrics}");
    assert!(lengths.iter().all(|&l| l >= 60.0), "{lengths:?}");
}

#[cfg(not(feature = "atari"))]
#[test]
fn atari_without_the_feature_is_a_one_line_error_naming_it() {
    assert_one_line_error(
        &["--env", "Breakout", "--total-steps", "10"],
        "--features atari",
    );
}

/// `--eval-batch` through the CLI: a CartPole run (64-64 networks, where a batch's rows are the
/// bits of each row alone) writes the same `eval.csv` and `eval/*` scalars with its 6 evaluation
/// episodes one by one, 4 and 6 side by side; `rac-train eval --eval-batch` prints the same line.
#[test]
fn eval_batch_plays_the_same_evaluations_side_by_side() {
    let run = |batch: &str| {
        let dir = fresh_dir(&format!("options_eval_batch_{batch}"));
        let d = dir.to_str().unwrap().to_string();
        ok(&rac(&[
            "--env",
            "CartPole",
            "--hidden",
            "64,64",
            "--total-steps",
            "600",
            "--learning-starts",
            "200",
            "--batch-size",
            "32",
            "--eval-every",
            "200",
            "--eval-episodes",
            "6",
            "--eval-batch",
            batch,
            "--run-dir",
            &d,
        ]));
        let eval = std::fs::read_to_string(dir.join("eval.csv")).unwrap();
        let metrics = std::fs::read_to_string(dir.join("metrics.csv")).unwrap();
        let scalars: Vec<String> = metrics
            .lines()
            .filter(|l| l.contains("eval/"))
            .map(str::to_string)
            .collect();
        let out = rac(&[
            "eval",
            "--checkpoint",
            &d,
            "--episodes",
            "5",
            "--eval-batch",
            batch,
        ]);
        ok(&out);
        (
            eval,
            scalars,
            String::from_utf8_lossy(&out.stdout).to_string(),
        )
    };
    let alone = run("1");
    assert_eq!(alone.0.lines().count(), 4, "{}", alone.0);
    assert!(
        alone.1.iter().any(|l| l.contains("eval/q_bias")),
        "{:?}",
        alone.1
    );
    for batch in ["4", "6"] {
        assert_eq!(run(batch), alone, "--eval-batch {batch}");
    }
}
