//! Build script shared by the crates whose binaries link native libraries
//! (`build = "../../build/native_link.rs"`): MuJoCo, and the C++ runtime for the ALE.
//!
//! ALE (package feature `atari`): ale-sys builds ALE 0.6.0 as a static C++ library but does not
//! link the C++ runtime, so the link would stop on `operator new`, `__gxx_personality_v0`, ...;
//! this script adds `-lstdc++`.
//!
//! MuJoCo:
//! mujoco-rs's build script links `libmujoco.so` from `MUJOCO_DYNAMIC_LINK_DIR` (and panics,
//! naming that directory, when the library is not there); this script adds what it lacks:
//! - with the package's `mujoco` feature on and `libmujoco.so` in `MUJOCO_DYNAMIC_LINK_DIR`
//!   (`.mujoco/lib`, filled by `bash scripts/setup.sh`): link it and add an rpath, so the binaries
//!   find `libmujoco.so.3.17.0` at run time without `LD_LIBRARY_PATH`;
//! - with the feature on and the library missing: stop the build with a message that names the
//!   fix (run the setup, or build without the `mujoco` feature), not a panic;
//! - with the feature off: nothing, unless the library is there, in which case only the
//!   (harmless) rpath is added, for binaries that get MuJoCo through feature unification.
//!
//! rac-train: `RAC_COMMIT`, the short git commit of the source (`-dirty` appended when tracked
//! files differ from it), which each run records in `numerics.json`; unset outside a git checkout.

use std::path::PathBuf;

fn main() {
    if std::env::var("CARGO_PKG_NAME").as_deref() == Ok("rac-train") {
        commit();
    }
    if std::env::var_os("CARGO_FEATURE_ATARI").is_some() {
        println!("cargo::rustc-link-lib=stdc++");
    }
    println!("cargo::rerun-if-env-changed=MUJOCO_DYNAMIC_LINK_DIR");
    let dir = std::env::var_os("MUJOCO_DYNAMIC_LINK_DIR").map(PathBuf::from);
    let lib = dir.as_ref().map(|d| d.join("libmujoco.so"));
    if let Some(lib) = &lib {
        println!("cargo::rerun-if-changed={}", lib.display());
    }
    let wanted = std::env::var_os("CARGO_FEATURE_MUJOCO").is_some();
    match (dir, lib.is_some_and(|l| l.is_file())) {
        (Some(dir), true) => {
            if wanted {
                println!("cargo::rustc-link-search=native={}", dir.display());
                println!("cargo::rustc-link-lib=dylib=mujoco");
            }
            println!("cargo::rustc-link-arg=-Wl,-rpath,{}", dir.display());
        }
        (dir, _) if wanted => {
            let place = dir.map_or("(MUJOCO_DYNAMIC_LINK_DIR is not set)".to_string(), |d| {
                d.display().to_string()
            });
            println!(
                "cargo::error=MuJoCo is not installed: no libmujoco.so in {place}. \
                 Run `bash scripts/setup.sh` (it installs the `mujoco` wheel and copies libmujoco into .mujoco/lib), \
                 or build without MuJoCo: `cargo test --workspace --no-default-features`."
            );
        }
        _ => {}
    }
}

/// Emits `RAC_COMMIT` (see the module doc) and reruns when HEAD, its branch or the index moves.
fn commit() {
    let git = |args: &[&str]| {
        std::process::Command::new("git")
            .args(args)
            .output()
            .ok()
            .filter(|o| o.status.success())
            .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string())
    };
    let Some(git_dir) = git(&["rev-parse", "--absolute-git-dir"]) else {
        return;
    };
    for f in ["HEAD", "index"] {
        println!("cargo::rerun-if-changed={git_dir}/{f}");
    }
    if let Some(branch) = git(&["symbolic-ref", "-q", "HEAD"]) {
        println!("cargo::rerun-if-changed={git_dir}/{branch}");
    }
    // An edit of the sources makes the tree dirty (cargo scans a directory's files).
    let root = format!(
        "{}/../..",
        std::env::var("CARGO_MANIFEST_DIR").unwrap_or_default()
    );
    for d in ["crates", "build", "Cargo.toml", "Cargo.lock"] {
        println!("cargo::rerun-if-changed={root}/{d}");
    }
    let Some(hash) = git(&["rev-parse", "--short=12", "HEAD"]) else {
        return;
    };
    let dirty =
        git(&["status", "--porcelain", "--untracked-files=no"]).is_some_and(|s| !s.is_empty());
    println!(
        "cargo::rustc-env=RAC_COMMIT={hash}{}",
        if dirty { "-dirty" } else { "" }
    );
}
