//! `RUN_DIR/numerics.json`: what produced a run's numbers, so that a comparison never sets the
//! runs of one code against the runs of another by accident.
//!
//! `{"numerics": "rac-1/flex-x86-64-v4", "commit": "3f0a9c1e2b4d", "dirty": false}`:
//!
//! - `numerics` is [`NUMERICS_VERSION`] and the kernels the numbers were computed with
//!   ([`kernels`]). The version changes whenever a change to the code changes any run's numbers
//!   (a new random stream, another order of a sum); the kernels part, because burn-flex picks
//!   its SIMD kernels at run time (AVX-512 where the CPU has it, else AVX2, ...), and kernels
//!   that tile a matmul differently round differently, so the same code and seed give other,
//!   equally valid numbers on another CPU or backend. The version is guarded by
//!   `crates/rac-train/tests/numerics_identity.rs`: short reference runs whose CSV hashes
//!   must equal [`GOLDEN`]'s for these kernels; a change that moves them must bump the version
//!   and record the new hashes.
//! - `commit` and `dirty`: the git commit the binary was built from and whether its tracked
//!   files had uncommitted changes (`unknown` outside a git checkout). Informative: two commits
//!   with one `numerics` give the same numbers.
//!
//! Written when a run starts; a resume refuses a binary of other numerics before it writes
//! anything, so one run is never computed by two numerics. `rac-train plot` refuses to
//! compare groups whose runs differ here (`--allow-mixed-numerics` to do it anyway, marked).

use anyhow::{bail, Context, Result};
use serde::{Deserialize, Serialize};
use std::path::Path;

use crate::train::settings::device::DeviceArg;

/// The version of rac's numbers: bump it (and [`GOLDEN`]) when a change alters any run's
/// `eval.csv` or `metrics.csv` for the same settings, seed and kernels.
pub const NUMERICS_VERSION: u32 = 1;

/// The golden hashes of the reference runs of `tests/numerics_identity.rs` at
/// [`NUMERICS_VERSION`]: `(kernels, run, FNV-1a 64 of eval.csv then metrics.csv)`. Kernels
/// without a row cannot be checked there: that test fails and says how to record them.
pub const GOLDEN: &[(&str, &str, u64)] = &[
    (
        "flex-x86-64-v4",
        "pendulum-tsallis-auto",
        0xb8d4_9b18_9172_b087,
    ),
    ("flex-x86-64-v4", "cartpole-tsallis", 0x02f4_51aa_8a6d_8749),
    ("flex-x86-64-v4", "hopper-shannon", 0x6ed8_e5c8_60fd_d114),
    (
        "flex-x86-64-v4",
        "minatar-breakout-cos",
        0x237b_4290_0437_a4a9,
    ),
    (
        "flex-x86-64-v4",
        "cartpole-shannon-softmax",
        0xd6a8_9831_6d1b_4882,
    ),
    ("flex-x86-64-v4", "halfcheetah-exp", 0xf5eb_5777_3896_bb5c),
    (
        "flex-x86-64-v4",
        "pendulum-shannon-auto-critic-first-device",
        0x3ab6_d3ef_f6bb_55bc,
    ),
];

/// The file's name in a run directory.
pub const FILE: &str = "numerics.json";

/// The contents of `numerics.json`.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Provenance {
    /// `rac-<version>/<kernels>`, see the module doc.
    pub numerics: String,
    /// The short commit of the binary's source, or `unknown`.
    pub commit: String,
    /// Whether that source had uncommitted changes to tracked files.
    pub dirty: bool,
}

impl Provenance {
    /// This binary's, for runs on `device`.
    pub fn current(device: DeviceArg) -> Self {
        let (commit, dirty) = match option_env!("RAC_COMMIT").unwrap_or("unknown") {
            c if c.ends_with("-dirty") => (c.trim_end_matches("-dirty").to_string(), true),
            c => (c.to_string(), false),
        };
        Provenance {
            numerics: numerics(device),
            commit,
            dirty,
        }
    }
}

/// The suffix of the numerics of a run trained as a member of a stacked population
/// (`rac-train sweep --population K --stacked`): one batched update for all members, whose
/// sums round in another order than the member's own learner's, so its numbers are other
/// numbers (within float tolerance of its own learner's, tested), not the same.
pub const STACKED: &str = "/stacked";

impl Provenance {
    /// This provenance for a member of a stacked population (`numerics` + [`STACKED`]).
    pub fn stacked(mut self) -> Self {
        self.numerics.push_str(STACKED);
        self
    }
}

/// What a resume that changes between a stacked population and a run's own learner must do.
fn stacked_hint(recorded: &str, current: &str) -> &'static str {
    match (recorded.ends_with(STACKED), current.ends_with(STACKED)) {
        (true, false) => " (it was trained in a stacked population: resume it with --stacked)",
        (false, true) => " (it was trained by its own learner: resume it without --stacked)",
        _ => "",
    }
}

/// `rac-<version>/<kernels>`: the numerics of this binary on `device`.
pub fn numerics(device: DeviceArg) -> String {
    format!("rac-{NUMERICS_VERSION}/{}", kernels(device))
}

/// The kernels a run on `device` computes with: `flex-` and the x86-64 microarchitecture level
/// whose SIMD burn-flex and gemm dispatch to on this CPU (`x86-64-v4`: AVX-512 F/BW/CD/DQ/VL;
/// `x86-64-v3`: AVX2 and FMA; `x86-64`: neither), or the CPU's architecture elsewhere; the
/// backend's name for the others (a GPU's own kernels).
pub fn kernels(device: DeviceArg) -> String {
    match device {
        DeviceArg::Flex => format!("flex-{}", cpu_level()),
        DeviceArg::Ndarray => format!("ndarray-{}", cpu_level()),
        DeviceArg::Wgpu => "wgpu".into(),
        DeviceArg::Cuda(_) => "cuda".into(),
    }
}

#[cfg(target_arch = "x86_64")]
fn cpu_level() -> &'static str {
    use std::arch::is_x86_feature_detected as has;
    if has!("avx512f")
        && has!("avx512bw")
        && has!("avx512cd")
        && has!("avx512dq")
        && has!("avx512vl")
    {
        "x86-64-v4"
    } else if has!("avx2") && has!("fma") {
        "x86-64-v3"
    } else {
        "x86-64"
    }
}

#[cfg(not(target_arch = "x86_64"))]
fn cpu_level() -> &'static str {
    std::env::consts::ARCH
}

/// Reads `RUN_DIR/numerics.json`: `None` where there is none (a run of a binary older than the
/// file, or of another program), an error naming the file where it cannot be read.
pub fn read(run_dir: &Path) -> Result<Option<Provenance>> {
    let path = run_dir.join(FILE);
    if !path.exists() {
        return Ok(None);
    }
    let text = std::fs::read_to_string(&path)
        .with_context(|| format!("cannot read {}", path.display()))?;
    let p = serde_json::from_str(&text).with_context(|| {
        format!(
            "{} is not a numerics record (want {{\"numerics\": \"rac-1/flex-x86-64-v4\", \"commit\": \"...\", \"dirty\": false}})",
            path.display()
        )
    })?;
    Ok(Some(p))
}

/// Writes `RUN_DIR/numerics.json`.
pub fn write(run_dir: &Path, p: &Provenance) -> Result<()> {
    let path = run_dir.join(FILE);
    let text = serde_json::to_string(p)? + "\n";
    std::fs::write(&path, text).with_context(|| format!("cannot write {}", path.display()))
}

/// The check a resume makes before it writes: the run's recorded numerics must be this
/// binary's (`current`), so that one run is computed by one numerics.
pub fn check_resume(run_dir: &Path, current: &Provenance) -> Result<()> {
    match read(run_dir)? {
        Some(p) if p.numerics == current.numerics => Ok(()),
        Some(p) => bail!(
            "{} was computed with numerics {} (commit {}) and this binary computes {}{}: a \
             resume would mix two numerics in one run; resume it with a binary of its numerics \
             (on a CPU of the same kernels), or start it afresh with --overwrite",
            run_dir.display(),
            p.numerics,
            p.commit,
            current.numerics,
            stacked_hint(&p.numerics, &current.numerics)
        ),
        None => bail!(
            "{} has no {FILE} (a binary older than numerics records started it): a resume would \
             mix that binary's numbers with this one's ({}); start it afresh with --overwrite",
            run_dir.display(),
            current.numerics
        ),
    }
}

/// FNV-1a, 64 bits, of `bytes` (the hash of [`GOLDEN`]).
pub fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scratch::Scratch;

    #[test]
    fn the_identity_names_version_backend_and_kernels() {
        let n = numerics(DeviceArg::Flex);
        assert!(
            n.starts_with(&format!("rac-{NUMERICS_VERSION}/flex-")),
            "{n}"
        );
        assert_eq!(
            numerics(DeviceArg::Cuda(3)),
            format!("rac-{NUMERICS_VERSION}/cuda")
        );
        // FNV-1a 64 of "a" (the published test vector).
        assert_eq!(fnv1a(b"a"), 0xaf63_dc4c_8601_ec8c);
    }

    #[test]
    fn a_resume_refuses_other_or_unrecorded_numerics() {
        let dir = Scratch::new("numerics");
        let here = Provenance::current(DeviceArg::Flex);
        let err = check_resume(&dir, &here).unwrap_err().to_string();
        assert!(err.contains("has no numerics.json"), "{err}");
        write(&dir, &here).unwrap();
        check_resume(&dir, &here).unwrap();
        assert_eq!(read(&dir).unwrap(), Some(here.clone()));
        let other = Provenance {
            numerics: "rac-0/flex-x86-64-v3".into(),
            ..here.clone()
        };
        write(&dir, &other).unwrap();
        let err = check_resume(&dir, &here).unwrap_err().to_string();
        assert!(
            err.contains("rac-0/flex-x86-64-v3") && err.contains("--overwrite"),
            "{err}"
        );
        std::fs::write(dir.join(FILE), "{").unwrap();
        let err = format!("{:#}", check_resume(&dir, &here).unwrap_err());
        assert!(err.contains("not a numerics record"), "{err}");
    }
}
