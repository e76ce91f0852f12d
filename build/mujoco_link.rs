//! Build script shared by the crates whose binaries link MuJoCo (`build = "../../build/mujoco_link.rs"`).
//!
//! mujoco-rs links `libmujoco.so` from `MUJOCO_DYNAMIC_LINK_DIR` (set to `.mujoco/lib` by
//! `.cargo/config.toml`; `bash scripts/setup.sh` puts the library there) but adds no rpath, so
//! this script adds one: the binaries find `libmujoco.so.3.17.0` without `LD_LIBRARY_PATH`.
//! With the package's `mujoco` feature on and the library missing, it stops the build with a
//! message that names the fix instead of mujoco-rs's build-script panic.

use std::path::PathBuf;

fn main() {
    println!("cargo::rerun-if-env-changed=MUJOCO_DYNAMIC_LINK_DIR");
    let dir = std::env::var_os("MUJOCO_DYNAMIC_LINK_DIR").map(PathBuf::from);
    let lib = dir.as_ref().map(|d| d.join("libmujoco.so"));
    if let Some(lib) = &lib {
        println!("cargo::rerun-if-changed={}", lib.display());
    }
    let found = lib.as_ref().is_some_and(|l| l.exists());
    if found {
        // Harmless when nothing links MuJoCo; needed whenever feature unification pulls it in.
        let dir = dir.expect("found implies a directory");
        println!("cargo::rustc-link-arg=-Wl,-rpath,{}", dir.display());
    } else if std::env::var_os("CARGO_FEATURE_MUJOCO").is_some() {
        let place = dir.map_or("(MUJOCO_DYNAMIC_LINK_DIR is not set)".to_string(), |d| d.display().to_string());
        println!(
            "cargo::error=MuJoCo is not installed: no libmujoco.so in {place}. \
             Run `bash scripts/setup.sh` (it installs the `mujoco` wheel and copies libmujoco into .mujoco/lib), \
             or build without MuJoCo: `cargo test --workspace --no-default-features`."
        );
    }
}
