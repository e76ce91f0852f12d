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

use std::path::PathBuf;

fn main() {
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
