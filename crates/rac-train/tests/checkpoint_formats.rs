//! A checkpoint of the previous format loads and continues bit for bit. The committed fixture
//! `tests/fixtures/checkpoint-v1/pendulum-tsallis-auto` is a run of format 1 (no `format` in
//! `state.json` or `config.json`, `temperature.json` not JSON), written by rac at d361f45 (before
//! the one training state and the format versions): `tests/numerics_identity.rs`'s
//! `pendulum-tsallis-auto` reference run (`tests/support/reference_runs.rs`) stopped at 1000 of
//! its 1500 steps. Resumed to 1500 steps by this
//! binary, its `eval.csv` and `metrics.csv` must equal, byte for byte, those of the same run made
//! straight by this binary, and its new checkpoint is of the current format.
//!
//! The fixture's numbers are those of the kernels it was made with (`flex-x86-64-v4`, its
//! `numerics.json`): on a CPU of other kernels the resume is refused (one run, one numerics),
//! and this test fails saying so.

#[path = "../../../tests/support/cli.rs"]
mod cli;
#[path = "../../../tests/support/reference_runs.rs"]
mod reference_runs;

use cli::{ok, rac, scratch};
use rac_train::train::checkpoint::numerics::{kernels, numerics};
use rac_train::train::DeviceArg;
use std::path::Path;

const FIXTURE: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../tests/fixtures/checkpoint-v1/pendulum-tsallis-auto"
);

/// The fixture's run, a reference run ([`reference_runs`]) stopped at 1000 of its 1500 steps.
const RUN: &str = "pendulum-tsallis-auto";

/// A copy of the directory tree `from` at `to`.
fn copy_dir(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for entry in std::fs::read_dir(from).unwrap().map(Result::unwrap) {
        let dst = to.join(entry.file_name());
        if entry.file_type().unwrap().is_dir() {
            copy_dir(&entry.path(), &dst);
        } else {
            std::fs::copy(entry.path(), dst).unwrap();
        }
    }
}

fn logs(dir: &Path) -> (String, String) {
    let read = |f: &str| std::fs::read_to_string(dir.join(f)).unwrap();
    (read("eval.csv"), read("metrics.csv"))
}

#[test]
fn a_format_1_checkpoint_resumes_bit_for_bit() {
    let fixture = Path::new(FIXTURE);
    let recorded = std::fs::read_to_string(fixture.join("numerics.json")).unwrap();
    let ours = numerics(DeviceArg::Flex);
    assert!(
        recorded.contains(&ours),
        "the fixture was made with other kernels ({recorded}) than this CPU's ({}): its numbers \
         cannot be continued here",
        kernels(DeviceArg::Flex)
    );
    let state = std::fs::read_to_string(fixture.join("checkpoint/state.json")).unwrap();
    assert!(!state.contains("\"format\""), "the fixture is of format 1");

    let resumed = scratch("checkpoint_formats_resumed");
    copy_dir(fixture, &resumed);
    ok(&rac(&[
        "--resume",
        resumed.to_str().unwrap(),
        "--total-steps",
        "1500",
    ]));
    let straight = scratch("checkpoint_formats_straight");
    let mut flags = reference_runs::flags(RUN);
    flags.extend(["--run-dir", straight.to_str().unwrap()]);
    ok(&rac(&flags));
    assert!(
        logs(&resumed) == logs(&straight),
        "the resumed format-1 run differs from the straight run"
    );
    let state: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(resumed.join("checkpoint/state.json")).unwrap(),
    )
    .unwrap();
    assert_eq!(
        state["format"],
        rac_train::train::CHECKPOINT_FORMAT,
        "the resumed run writes the current format"
    );
    let temperature = std::fs::read_to_string(resumed.join("checkpoint/temperature.json")).unwrap();
    let t: serde_json::Value = serde_json::from_str(&temperature).unwrap();
    assert!(
        t["lambda"].as_f64().is_some() && t["target"].as_f64().is_some(),
        "{t}"
    );
}
