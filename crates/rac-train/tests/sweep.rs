//! `rac-train sweep`: a grid of short Pendulum runs run locally (two at a time), skipped when
//! finished, resumed when given more steps; `--list`, `--index`, `--emit slurm`; bad sweep files.

use std::path::{Path, PathBuf};

#[path = "../../../tests/support/cli.rs"]
mod cli;
use cli::{assert_one_line_error, ok, rac};

fn fresh_dir(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// A sweep file of 4 tiny Pendulum runs (2 regularizers x 2 seeds) with `total_steps`.
fn sweep_file(root: &Path, total_steps: usize) -> PathBuf {
    let path = root.join(format!("sweep-{total_steps}.toml"));
    let text = format!(
        r#"out = "{out}"
base = "{base}"
[run]
total_steps = {total_steps}
learning_starts = 100
batch_size = 32
hidden = [16]
eval_every = 100
eval_episodes = 1
[grid]
reg = ["shannon", "tsallis"]
lambda = [0.2]
seed = [0, 1]
"#,
        out = root.join("runs").display(),
        base = Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../configs/pendulum.toml")
            .display()
    );
    std::fs::write(&path, text).unwrap();
    path
}

fn last_eval_step(dir: &Path) -> usize {
    let text = std::fs::read_to_string(dir.join("eval.csv")).unwrap();
    let last = text.lines().last().unwrap();
    last.split(',').next().unwrap().parse().unwrap()
}

fn stderr_of(args: &[&str]) -> String {
    let out = rac(args);
    let err = String::from_utf8_lossy(&out.stderr).to_string();
    assert!(out.status.success(), "{args:?}: {err}");
    err
}

#[test]
fn a_sweep_runs_every_point_skips_finished_ones_and_resumes_with_more_steps() {
    let root = fresh_dir("sweep_local");
    let small = sweep_file(&root, 200);
    let small = small.to_str().unwrap();
    let list = rac(&["sweep", "--config", small, "--list"]);
    let list = String::from_utf8_lossy(&list.stdout).to_string();
    // Seed outermost, then the regularizers; one directory per point under OUT/<env>/.
    let dirs: Vec<&str> = list
        .lines()
        .map(|l| l.rsplit('\t').next().unwrap())
        .collect();
    let names: Vec<&str> = dirs.iter().map(|d| d.rsplit('/').next().unwrap()).collect();
    assert_eq!(
        names,
        [
            "shannon-l0.2-s0",
            "tsallis-l0.2-s0",
            "shannon-l0.2-s1",
            "tsallis-l0.2-s1"
        ],
        "{list}"
    );
    assert!(list.lines().all(|l| l.contains("Fresh")), "{list}");

    let err = stderr_of(&["sweep", "--config", small, "--jobs", "2"]);
    assert!(err.contains("4 to run, 2 at a time"), "{err}");
    for d in &dirs {
        let d = Path::new(d);
        assert_eq!(last_eval_step(d), 200, "{}", d.display());
        let config: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(d.join("config.json")).unwrap()).unwrap();
        assert_eq!(config["total_steps"], 200);
        assert_eq!(config["hidden"], serde_json::json!([16]));
        assert!(d.join("finished.json").is_file());
    }
    let seeds: Vec<serde_json::Value> = dirs
        .iter()
        .map(|d| {
            let c: serde_json::Value = serde_json::from_str(
                &std::fs::read_to_string(Path::new(d).join("config.json")).unwrap(),
            )
            .unwrap();
            serde_json::json!([c["reg"], c["seed"]])
        })
        .collect();
    assert_eq!(
        seeds,
        [
            serde_json::json!(["shannon", 0]),
            serde_json::json!(["tsallis", 0]),
            serde_json::json!(["shannon", 1]),
            serde_json::json!(["tsallis", 1])
        ]
    );

    // Again: everything is finished, nothing runs.
    let err = stderr_of(&["sweep", "--config", small]);
    assert!(err.contains("4 done already, 0 to run"), "{err}");

    // The same grid with more steps: every run continues from its checkpoint to 300.
    let big = sweep_file(&root, 300);
    let big = big.to_str().unwrap();
    let list =
        String::from_utf8_lossy(&rac(&["sweep", "--config", big, "--list"]).stdout).to_string();
    assert!(list.lines().all(|l| l.contains("Resume")), "{list}");
    let err = stderr_of(&["sweep", "--config", big, "--index", "1"]);
    assert!(err.contains("resuming"), "{err}");
    // `--set` overrides a [run] setting: the small file asking for 300 steps sees the same.
    let list = String::from_utf8_lossy(
        &rac(&[
            "sweep",
            "--config",
            small,
            "--set",
            "total_steps=300",
            "--list",
        ])
        .stdout,
    )
    .to_string();
    let status: Vec<&str> = list
        .lines()
        .map(|l| l.split('\t').nth(1).unwrap())
        .collect();
    assert_eq!(status, ["Resume", "Done", "Resume", "Resume"], "{list}");
    assert_eq!(last_eval_step(Path::new(dirs[1])), 300);
    let list =
        String::from_utf8_lossy(&rac(&["sweep", "--config", big, "--list"]).stdout).to_string();
    let status: Vec<&str> = list
        .lines()
        .map(|l| l.split('\t').nth(1).unwrap())
        .collect();
    assert_eq!(status, ["Resume", "Done", "Resume", "Resume"], "{list}");
    // A run that stopped on a non-finite loss is a result: skipped, not resumed.
    std::fs::write(
        Path::new(dirs[0]).join("finished.json"),
        "{\"step\": 150, \"reason\": \"non_finite\"}\n",
    )
    .unwrap();
    let list =
        String::from_utf8_lossy(&rac(&["sweep", "--config", big, "--list"]).stdout).to_string();
    assert!(list.lines().next().unwrap().contains("Done"), "{list}");
    // A list given to --set replaces a grid axis: the seed-0 runs only.
    let list = String::from_utf8_lossy(
        &rac(&["sweep", "--config", small, "--set", "seed=[0]", "--list"]).stdout,
    )
    .to_string();
    assert_eq!(list.lines().count(), 2, "{list}");
    assert!(list.lines().all(|l| l.ends_with("-s0")), "{list}");
}

/// A folder holding a stand-in `sinfo` that prints `partitions` for `-o %P` and `cpus` for
/// `-o %c`, or fails (a machine outside any cluster) where `partitions` is `None`; put first on
/// the PATH, so that the emit checks do not depend on a Slurm this machine may run.
fn fake_sinfo(name: &str, partitions: Option<&str>, cpus: &str) -> PathBuf {
    let dir = fresh_dir(name);
    std::fs::create_dir_all(&dir).unwrap();
    let body = match partitions {
        None => "exit 1\n".to_string(),
        Some(p) => format!("case \"$*\" in *%P*) echo '{p}';; *%c*) echo {cpus};; esac\n"),
    };
    let path = dir.join("sinfo");
    std::fs::write(&path, format!("#!/bin/sh\n{body}")).unwrap();
    let mut perms = std::fs::metadata(&path).unwrap().permissions();
    std::os::unix::fs::PermissionsExt::set_mode(&mut perms, 0o755);
    std::fs::set_permissions(&path, perms).unwrap();
    dir
}

/// `rac-train ARGS` with `sinfo_dir` first on the PATH.
fn rac_with_sinfo(sinfo_dir: &Path, args: &[&str]) -> std::process::Output {
    let path = format!(
        "{}:{}",
        sinfo_dir.display(),
        std::env::var("PATH").unwrap_or_default()
    );
    std::process::Command::new(env!("CARGO_BIN_EXE_rac-train"))
        .args(args)
        .env("PATH", path)
        .output()
        .unwrap()
}

#[test]
fn emit_slurm_checks_the_cluster_it_is_written_on() {
    let root = fresh_dir("sweep_slurm_cluster");
    let file = sweep_file(&root, 200);
    let file = file.to_str().unwrap();
    let emit = |sinfo: &Path, extra: &[&str]| {
        let mut args = vec!["sweep", "--config", file, "--emit", "slurm"];
        args.extend(extra);
        rac_with_sinfo(sinfo, &args)
    };
    let refused = |out: std::process::Output, needle: &str| {
        let err = String::from_utf8_lossy(&out.stderr).to_string();
        assert_eq!(out.status.code(), Some(2), "{err}");
        assert!(err.contains(needle), "want {needle:?} in {err}");
    };
    // Nodes of 2 CPUs, a default partition `debug`.
    let two = fake_sinfo("sinfo_two_cpus", Some("debug*"), "2");
    refused(
        emit(&two, &["--population", "2"]),
        "the largest node here has 2",
    );
    ok(&emit(&two, &["--population", "2", "--cpus-per-task", "2"]));
    let script = std::fs::read_to_string(root.join("runs/sweep.slurm")).unwrap();
    assert!(script.contains("#SBATCH --cpus-per-task=2"), "{script}");
    refused(
        emit(&two, &["--partition", "gpu"]),
        "no such partition (sinfo lists debug*)",
    );
    ok(&emit(&two, &["--partition", "debug", "--time", "1-00:00"]));
    let script = std::fs::read_to_string(root.join("runs/sweep.slurm")).unwrap();
    assert!(
        script.contains("#SBATCH --partition=debug\n#SBATCH --time=1-00:00\n"),
        "{script}"
    );
    refused(
        emit(&two, &["--time", "00:03:00"]),
        "warned 120 s before its limit",
    );
    refused(emit(&two, &["--time", "soon"]), "not a Slurm time limit");
    // No default partition: one must be named.
    let none = fake_sinfo("sinfo_no_default", Some("cpu"), "64");
    refused(
        emit(&none, &[]),
        "no default partition: pass --partition NAME",
    );
    ok(&emit(&none, &["--partition", "cpu"]));
}

#[test]
fn emit_slurm_writes_a_job_array_that_runs_one_point_per_task() {
    let root = fresh_dir("sweep_slurm");
    let file = sweep_file(&root, 200);
    let file = file.to_str().unwrap();
    let outside = fake_sinfo("sinfo_outside_array", None, "");
    ok(&rac_with_sinfo(
        &outside,
        &["sweep", "--config", file, "--emit", "slurm", "--jobs", "3"],
    ));
    let script = std::fs::read_to_string(root.join("runs/sweep.slurm")).unwrap();
    assert!(script.starts_with("#!/bin/bash\n"), "{script}");
    assert!(script.contains("#SBATCH --array=0-3%3"), "{script}");
    assert!(script.contains("sweep --config '"), "{script}");
    assert!(
        script.contains("--index \"$SLURM_ARRAY_TASK_ID\""),
        "{script}"
    );
    // Slurm's warning signal stops the run with a checkpoint; the task requeues itself.
    assert!(script.contains("#SBATCH --signal=B:USR1@120"), "{script}");
    assert!(script.contains("trap 'kill -USR1"), "{script}");
    assert!(script.contains("scontrol requeue"), "{script}");
    // Every run's settings are written for the tasks; nothing has run.
    let run_toml = root.join("runs/Pendulum/tsallis-l0.2-s1/run.toml");
    let text = std::fs::read_to_string(&run_toml).unwrap();
    assert!(
        text.contains("reg = \"tsallis\"") && text.contains("seed = 1"),
        "{text}"
    );
    assert!(!root.join("runs/Pendulum/tsallis-l0.2-s1/eval.csv").exists());
    // The script is valid bash.
    let status = std::process::Command::new("bash")
        .args(["-n", root.join("runs/sweep.slurm").to_str().unwrap()])
        .status()
        .unwrap();
    assert!(status.success());
}

#[test]
fn emit_slurm_refuses_an_out_path_that_would_break_the_script() {
    let root = fresh_dir("sweep_slurm_bad_out");
    let file = root.join("bad.toml");
    std::fs::write(
        &file,
        "out = \"my runs\\n#SBATCH --mem=1\"\n[run]\nenv = \"Pendulum\"\ntotal_steps = 200\n[grid]\nseed = [0]\n",
    )
    .unwrap();
    assert_one_line_error(
        &[
            "sweep",
            "--config",
            file.to_str().unwrap(),
            "--emit",
            "slurm",
        ],
        "cannot go into the job script",
    );
}

#[test]
fn bad_sweep_files_are_refused_before_anything_runs() {
    let root = fresh_dir("sweep_bad");
    let write = |name: &str, body: &str| {
        let p = root.join(name);
        std::fs::write(
            &p,
            format!("out = \"{}\"\n{body}", root.join("runs").display()),
        )
        .unwrap();
        p.to_str().unwrap().to_string()
    };
    let cases = [
        (
            "typo.toml",
            "[grid]\nenv = [\"Pendulum\"]\nlamda = [0.1]\n",
            "lamda",
        ),
        (
            "scalar.toml",
            "[grid]\nenv = \"Pendulum\"\n",
            "grid.env must be a list",
        ),
        (
            "env.toml",
            "[grid]\nenv = [\"Pendulum\", \"Hoper\"]\n",
            "Hoper",
        ),
        (
            "lambda.toml",
            "[grid]\nenv = [\"Pendulum\"]\nlambda = [0.1, -1.0]\n",
            "lambda",
        ),
        (
            "reg.toml",
            "[grid]\nenv = [\"Pendulum\"]\nreg = [\"tsalis\"]\n",
            "tsalis",
        ),
        (
            "top.toml",
            "jobz = 2\n[grid]\nenv = [\"Pendulum\"]\n",
            "jobz",
        ),
        (
            "dupkey.toml",
            "[run]\nenv = \"Pendulum\"\nenv = \"Hopper\"\n",
            "line 4 at `env`: duplicate key",
        ),
        (
            "twice.toml",
            "[grid]\nenv = [\"Pendulum\"]\nlambda = [0.1, 0.3, 0.10]\n",
            "would both write",
        ),
        (
            "seedtwice.toml",
            "[grid]\nenv = [\"Pendulum\"]\nseed = [2, 2]\n",
            "would both write",
        ),
        (
            "rundir.toml",
            "[run]\nrun_dir = \"x\"\n[grid]\nenv = [\"Pendulum\"]\n",
            "run_dir",
        ),
    ];
    for (name, body, needle) in cases {
        let path = write(name, body);
        assert_one_line_error(&["sweep", "--config", &path], needle);
    }
    assert!(!root.join("runs").exists(), "nothing may be created");
    let ok = write("ok.toml", "[grid]\nenv = [\"Pendulum\"]\n");
    assert_one_line_error(
        &["sweep", "--config", &ok, "--index", "5"],
        "out of range: the sweep has 1 runs (indices 0 to 0)",
    );
    // An empty `out` would put the runs in the working folder: refused.
    let empty = root.join("empty-out.toml");
    std::fs::write(&empty, "out = \"\"\n[grid]\nenv = [\"Pendulum\"]\n").unwrap();
    assert_one_line_error(
        &["sweep", "--config", empty.to_str().unwrap()],
        "out is empty",
    );
    assert_one_line_error(
        &["sweep", "--config", &ok, "--set", "total_steps"],
        "KEY=VALUE",
    );
    assert_one_line_error(
        &["sweep", "--config", &ok, "--set", "env=Hopper"],
        "grid key",
    );
    assert_one_line_error(&["sweep", "--config", &ok, "--set", "lamda=0.1"], "lamda");
    for flag in ["--population", "--jobs"] {
        assert_one_line_error(&["sweep", "--config", &ok, flag, "0"], "at least 1");
    }
}

#[test]
fn a_run_that_diverges_is_a_result_of_the_sweep_not_a_failure() {
    let root = fresh_dir("sweep_diverged");
    // lr = 1e30 breaks the weights on the first update (tests/train_cli.rs); 3e-4 trains.
    let write = |name: &str| {
        let text = format!(
            "out = \"{}\"\n[run]\nenv = \"Pendulum\"\ntotal_steps = 200\nlearning_starts = 50\n\
             batch_size = 16\nhidden = [16]\neval_every = 100\neval_episodes = 1\n\
             checkpoint_every = 50\n[grid]\nreg = [\"shannon\"]\nlambda = [0.1]\nlr = [1e30, 3e-4]\n",
            root.join(name).display()
        );
        let file = root.join(format!("{name}.toml"));
        std::fs::write(&file, text).unwrap();
        file.to_str().unwrap().to_string()
    };
    // One Slurm task (--index) that diverges succeeds too, so the array does not count it failed.
    let task = write("task");
    let err = stderr_of(&["sweep", "--config", &task, "--index", "0"]);
    assert!(err.contains("diverged"), "{err}");
    let file = write("runs");
    let file = file.as_str();
    let err = stderr_of(&["sweep", "--config", file]);
    assert!(
        err.contains("diverged") && err.contains("1 runs diverged"),
        "{err}"
    );
    assert!(!err.contains("FAILED"), "{err}");
    let list =
        String::from_utf8_lossy(&rac(&["sweep", "--config", file, "--list"]).stdout).to_string();
    assert!(list.lines().all(|l| l.contains("\tDone\t")), "{list}");
    let reasons: Vec<String> = list
        .lines()
        .map(|l| {
            let dir = Path::new(l.rsplit('\t').next().unwrap());
            let f: serde_json::Value =
                serde_json::from_str(&std::fs::read_to_string(dir.join("finished.json")).unwrap())
                    .unwrap();
            f["reason"].as_str().unwrap().to_string()
        })
        .collect();
    assert_eq!(reasons, ["non_finite", "total_steps"], "{list}");
}

#[test]
fn emit_slurm_with_a_population_packs_k_runs_per_task_and_a_task_trains_its_group() {
    let root = fresh_dir("sweep_slurm_population");
    let file = sweep_file(&root, 200);
    let file = file.to_str().unwrap();
    // Written outside any cluster (this machine may run one whose nodes are small).
    let outside = fake_sinfo("sinfo_outside", None, "");
    // The script `sweep --emit slurm --population 2 EXTRA...` writes.
    let script = |extra: &[&str]| {
        let mut args = vec![
            "sweep",
            "--config",
            file,
            "--emit",
            "slurm",
            "--population",
            "2",
        ];
        args.extend_from_slice(extra);
        ok(&rac_with_sinfo(&outside, &args));
        std::fs::read_to_string(root.join("runs/sweep.slurm")).unwrap()
    };
    let plain = script(&[]);
    assert!(plain.contains("#SBATCH --array=0-1%1"), "{plain}");
    assert!(plain.contains("#SBATCH --cpus-per-task=4"), "{plain}");
    assert!(
        plain.contains("--population 2 --index \"$SLURM_ARRAY_TASK_ID\""),
        "{plain}"
    );
    // With --stacked each task trains its pair as one stack.
    let stacked = script(&["--stacked"]);
    assert!(
        stacked.contains("--population 2 --stacked --index \"$SLURM_ARRAY_TASK_ID\""),
        "{stacked}"
    );
    // Task 1 trains the second pair of points, in one process.
    ok(&rac(&[
        "sweep",
        "--config",
        file,
        "--population",
        "2",
        "--index",
        "1",
    ]));
    let list =
        String::from_utf8_lossy(&rac(&["sweep", "--config", file, "--list"]).stdout).to_string();
    let status: Vec<&str> = list
        .lines()
        .map(|l| l.split('\t').nth(1).unwrap())
        .collect();
    assert_eq!(status, ["Fresh", "Fresh", "Done", "Done"], "{list}");
    // A finished run's directory is its record: writing the sweep's run files leaves it alone.
    let done_dir = list.lines().nth(2).unwrap().split('\t').nth(2).unwrap();
    let done_toml = Path::new(done_dir).join("run.toml");
    std::fs::write(&done_toml, "# the run as it was made\n").unwrap();
    ok(&rac_with_sinfo(
        &outside,
        &[
            "sweep",
            "--config",
            file,
            "--emit",
            "slurm",
            "--population",
            "2",
        ],
    ));
    assert_eq!(
        std::fs::read_to_string(&done_toml).unwrap(),
        "# the run as it was made\n"
    );
    let out = rac(&[
        "sweep",
        "--config",
        file,
        "--population",
        "2",
        "--index",
        "2",
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("make 2 groups"));
}

#[test]
fn a_run_another_process_trains_is_left_to_it_not_failed_by_sweeps_and_populations() {
    let root = fresh_dir("sweep_busy");
    let file = sweep_file(&root, 200);
    let file = file.to_str().unwrap();
    // Run 1 (tsallis, seed 0) held by a live process: this test's own pid, in the bare-pid lock
    // format (judged by the pid alone on this machine).
    let held = root.join("runs/Pendulum/tsallis-l0.2-s0");
    std::fs::create_dir_all(&held).unwrap();
    std::fs::write(held.join("rac.lock"), format!("{}\n", std::process::id())).unwrap();
    let list =
        String::from_utf8_lossy(&rac(&["sweep", "--config", file, "--list"]).stdout).to_string();
    assert!(
        list.lines().nth(1).unwrap().contains("\tTraining\t"),
        "{list}"
    );
    for extra in [&[][..], &["--population", "2"][..]] {
        let mut args = vec!["sweep", "--config", file];
        args.extend_from_slice(extra);
        let err = stderr_of(&args);
        assert!(
            err.contains("1 runs left to the rac-train training them")
                && err.contains("tsallis-l0.2-s0")
                && !err.contains("FAILED"),
            "{extra:?}: {err}"
        );
        // The held run is untouched (nothing written into it, its lock kept); the others ran.
        let mut names: Vec<String> = std::fs::read_dir(&held)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        assert!(
            names.iter().all(|n| n == "rac.lock" || n == "run.toml"),
            "{names:?}"
        );
        let list = String::from_utf8_lossy(&rac(&["sweep", "--config", file, "--list"]).stdout)
            .to_string();
        assert_eq!(
            list.lines().filter(|l| l.contains("\tDone\t")).count(),
            3,
            "{list}"
        );
    }
    // Released: the next sweep trains it.
    std::fs::remove_file(held.join("rac.lock")).unwrap();
    let err = stderr_of(&["sweep", "--config", file]);
    assert!(!err.contains("left to"), "{err}");
    let list =
        String::from_utf8_lossy(&rac(&["sweep", "--config", file, "--list"]).stdout).to_string();
    assert!(list.lines().all(|l| l.contains("\tDone\t")), "{list}");
}
