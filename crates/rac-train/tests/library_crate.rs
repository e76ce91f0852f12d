//! rac as a library from outside its workspace: tests/library is a crate of its own (its own
//! `[workspace]`) that depends on rac-core, rac-envs and rac-train by path, as docs/library.md
//! shows. It is built here with cargo (offline, with rac's Cargo.lock and target directory, so
//! only what differs is compiled) and run without `LD_LIBRARY_PATH`: it makes Hopper-v5 (libmujoco
//! found through the rpath its build.rs adds) and trains its own regularizer on Pendulum.

use std::path::Path;
use std::process::Command;

#[test]
fn an_outside_crate_builds_finds_libmujoco_and_trains_its_own_regularizer() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .canonicalize()
        .expect("the workspace root");
    let krate = root.join("tests/library");
    // The same versions as rac's own build (the crate's lock file is not committed).
    std::fs::copy(root.join("Cargo.lock"), krate.join("Cargo.lock")).expect("copy Cargo.lock");
    let target =
        std::env::var_os("CARGO_TARGET_DIR").map_or_else(|| root.join("target"), Into::into);
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let out = Command::new(&cargo)
        .current_dir(&krate)
        .args(["build", "--offline", "--quiet"])
        .env("CARGO_TARGET_DIR", &target)
        // As rac's .cargo/config.toml resolves it, so that rac's own artifacts are reused (and
        // no DOCS_RS, which rac's build does not set either: a different value would re-run
        // mujoco-rs's build script and rebuild, in this shared target directory, the artifacts
        // the rest of the workspace's tests and doc-tests link against).
        .env("MUJOCO_DYNAMIC_LINK_DIR", root.join(".mujoco/lib"))
        .env_remove("DOCS_RS")
        .output()
        .expect("cargo runs");
    assert!(
        out.status.success(),
        "the outside crate does not build:\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let run_dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("library_user_run");
    let _ = std::fs::remove_dir_all(&run_dir);
    let out = Command::new(target.join("debug/rac-library-user"))
        .current_dir(&krate)
        .env_remove("LD_LIBRARY_PATH")
        .arg(&run_dir)
        .arg("600")
        .output()
        .expect("the binary starts");
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "the outside crate's binary failed:\n{stdout}\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        stdout.contains("Hopper-v5 reset: 11 observations"),
        "{stdout}"
    );
    assert!(stdout.contains("trained 600 steps"), "{stdout}");
    let config: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(run_dir.join("config.json")).unwrap())
            .unwrap();
    assert_eq!(config["reg"], "half-square");
    let eval = std::fs::read_to_string(run_dir.join("eval.csv")).unwrap();
    assert!(
        eval.lines().nth(1).is_some_and(|l| l.starts_with("600,")),
        "{eval}"
    );
}
