//! The `rac-train` binary as rac-train's integration tests call it (shared via `#[path]`).
#![allow(dead_code)]

use std::process::{Child, Command, Output};

/// Runs `rac-train ARGS` and collects its output.
pub fn rac(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_rac-train"))
        .args(args)
        .output()
        .expect("the rac-train binary runs")
}

/// `rac-train ARGS` fails with exit code 2 and a message containing `needle`, without a panic
/// or a backtrace.
pub fn assert_one_line_error(args: &[&str], needle: &str) {
    let out = rac(args);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
    assert!(err.contains(needle), "{args:?}: want {needle:?} in {err}");
    assert!(
        !err.contains("panicked") && !err.contains("RUST_BACKTRACE"),
        "{args:?}: {err}"
    );
}

/// Sends `signal` (`-TERM`, `-INT`, ...) to `child`.
pub fn send(signal: &str, child: &Child) {
    let status = Command::new("kill")
        .args([signal, &child.id().to_string()])
        .status()
        .unwrap();
    assert!(status.success(), "kill {signal} {}", child.id());
}

/// `child` stopped by SIGTERM: its exit code and stderr (piped).
pub fn terminate(child: Child) -> (Option<i32>, String) {
    send("-TERM", &child);
    let out = child.wait_with_output().unwrap();
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stderr).to_string(),
    )
}

/// A path `name` under the test's scratch folder, removed if an earlier run left it.
pub fn scratch(name: &str) -> std::path::PathBuf {
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

/// Asserts that a `rac-train` process succeeded, showing its stderr if not.
pub fn ok(out: &Output) {
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// A short exp run on HalfCheetah whose first batches hold densities far above 1.
pub const EXP_ON_HALFCHEETAH: &[&str] = &[
    "--env",
    "HalfCheetah",
    "--reg",
    "exp",
    "--lambda",
    "0.1",
    "--learning-starts",
    "100",
    "--total-steps",
    "400",
    "--eval-every",
    "200",
    "--batch-size",
    "256",
    "--checkpoint-every",
    "100",
    "--seed",
    "3",
];

/// Runs a training job expected to diverge; returns (stderr, finished.json, the checkpoint's step).
pub fn diverging_run(name: &str, args: &[&str]) -> (String, serde_json::Value, u64) {
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&dir);
    let mut all = args.to_vec();
    all.extend(["--eval-episodes", "1", "--run-dir", dir.to_str().unwrap()]);
    let out = rac(&all);
    let err = String::from_utf8_lossy(&out.stderr).into_owned();
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(!err.contains("panicked"), "{err}");
    let read = |f: &str| -> serde_json::Value {
        serde_json::from_str(&std::fs::read_to_string(dir.join(f)).unwrap()).unwrap()
    };
    let step = read("checkpoint/state.json")["step"].as_u64().unwrap();
    (err, read("finished.json"), step)
}

/// The text of `path`, or "" where it cannot be read (not there yet).
pub fn read(path: &std::path::Path) -> String {
    std::fs::read_to_string(path).unwrap_or_default()
}

/// Waits (polling every 10 ms) until `done`, failing the test after `secs` seconds.
pub fn wait_for(what: &str, secs: u64, mut done: impl FnMut() -> bool) {
    let t0 = std::time::Instant::now();
    while !done() {
        assert!(
            t0.elapsed() < std::time::Duration::from_secs(secs),
            "timed out waiting for {what}"
        );
        std::thread::sleep(std::time::Duration::from_millis(10));
    }
}

/// A sweep file `root/grid.toml` whose runs go to `root/runs`, with the `[run]` and `[grid]`
/// tables' lines given (`key = value` each, TOML); returns its path.
pub fn write_sweep(root: &std::path::Path, run: &[&str], grid: &[&str]) -> std::path::PathBuf {
    std::fs::create_dir_all(root).unwrap();
    let file = root.join("grid.toml");
    let text = format!(
        "out = \"{}\"\n[run]\n{}\n[grid]\n{}\n",
        root.join("runs").display(),
        run.join("\n"),
        grid.join("\n")
    );
    std::fs::write(&file, text).unwrap();
    file
}
