//! README's two commands share one build: every dependency that `cargo run -p rac-train` compiles
//! is compiled with the same features by the test command, so the tests add only what they need
//! (the dev-dependencies, the ALE and rac's own crates with `atari`) and never compile burn again.
//! The features come from `cargo tree` (Cargo.lock, offline); a dependency whose features differ
//! is named with the fix (the workspace-hack list in crates/rac-train/Cargo.toml).

use std::collections::BTreeSet;
use std::path::Path;
use std::process::Command;

/// `cargo tree` as `{package} [{features}]` lines, one per package build, workspace members left out.
fn packages(args: &[&str]) -> BTreeSet<String> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let out = Command::new(cargo)
        .current_dir(&root)
        .args(["tree", "--offline", "--prefix", "none", "-f", "{p} [{f}]"])
        .args(args)
        .output()
        .expect("cargo runs");
    assert!(
        out.status.success(),
        "cargo tree {args:?} failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout)
        .expect("utf-8")
        .lines()
        .map(|l| l.trim_end_matches(" (*)").to_string())
        .filter(|l| !l.is_empty() && !l.contains("/crates/rac-"))
        .collect()
}

#[test]
fn the_test_command_reuses_the_training_build() {
    let run = packages(&["-p", "rac-train", "-e", "normal,build"]);
    let test = packages(&[
        "--workspace",
        "--features",
        "atari",
        "-e",
        "normal,build,dev",
    ]);
    assert!(
        run.len() > 100,
        "cargo tree listed only {} packages",
        run.len()
    );
    let rebuilt: Vec<_> = run.difference(&test).collect();
    assert!(
        rebuilt.is_empty(),
        "the test command builds these with other features than `cargo run -p rac-train` \
         (add the test command's features to the workspace-hack list in crates/rac-train/Cargo.toml): {rebuilt:?}"
    );
}
