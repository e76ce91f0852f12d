//! The numerics identity holds: the reference runs (`tests/support/reference_runs.rs`) give
//! `eval.csv` and `metrics.csv` whose hashes are those recorded for this numerics version and
//! these kernels (`rac_train::train::checkpoint::numerics::GOLDEN`). A change that moves any of them
//! changes the numbers of runs, so it must bump `NUMERICS_VERSION` and record the new hashes
//! (this test prints them); otherwise runs of two codes would carry one identity and `plot`
//! would compare them as one numerics.
//!
//! Kernels with no recorded hashes (a CPU of another SIMD level than the ones recorded) cannot
//! be checked: the test fails and prints the rows to add.

#[path = "../../../tests/support/cli.rs"]
mod cli;
#[path = "../../../tests/support/reference_runs.rs"]
mod reference_runs;

use cli::rac;
use rac_train::train::checkpoint::numerics::{fnv1a, kernels, numerics, GOLDEN};
use rac_train::train::DeviceArg;
use std::path::Path;

fn hash_of(dir: &Path) -> u64 {
    let mut bytes = std::fs::read(dir.join("eval.csv")).unwrap();
    bytes.extend(std::fs::read(dir.join("metrics.csv")).unwrap());
    fnv1a(&bytes)
}

#[test]
fn reference_runs_hash_to_the_recorded_numerics() {
    let root = Path::new(env!("CARGO_TARGET_TMPDIR")).join("numerics_identity");
    let _ = std::fs::remove_dir_all(&root);
    let k = kernels(DeviceArg::Flex);
    let mut wrong = Vec::new();
    let mut rows = Vec::new();
    for name in reference_runs::names() {
        let dir = root.join(name);
        let mut flags = reference_runs::flags(name);
        flags.extend(["--run-dir", dir.to_str().unwrap()]);
        let out = rac(&flags);
        assert!(
            out.status.success(),
            "{name}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        let recorded = std::fs::read_to_string(dir.join("numerics.json")).unwrap();
        assert!(recorded.contains(&numerics(DeviceArg::Flex)), "{recorded}");
        let got = hash_of(&dir);
        rows.push(format!("    (\"{k}\", \"{name}\", 0x{got:016x}),"));
        match GOLDEN.iter().find(|(gk, gn, _)| *gk == k && *gn == name) {
            Some((_, _, want)) if *want == got => {}
            Some((_, _, want)) => {
                wrong.push(format!("{name}: 0x{got:016x}, recorded 0x{want:016x}"))
            }
            None => wrong.push(format!("{name}: no hash recorded for kernels {k}")),
        }
    }
    assert!(
        wrong.is_empty(),
        "the reference runs do not give the numbers recorded for {} ({}). If the change was \
         meant to alter runs' numbers, bump NUMERICS_VERSION in crates/rac-train/src/train/checkpoint/numerics.rs \
         and set GOLDEN's rows for these kernels to:\n{}",
        numerics(DeviceArg::Flex),
        wrong.join("; "),
        rows.join("\n")
    );
}
