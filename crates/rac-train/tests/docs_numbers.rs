//! The tables of docs/results.md and README.md that quote committed summaries are what
//! `scripts/results_doc.py` generates from those summaries now: a re-plotted study whose
//! document was not regenerated fails here, as does a hand edit of a generated number.

#[path = "../../../tests/support/reference_python.rs"]
mod reference_python;

use reference_python::repo_root;
use std::process::Command;

#[test]
fn the_generated_tables_match_the_committed_summaries() {
    let root = repo_root();
    let out = Command::new("python3")
        .arg(root.join("scripts/results_doc.py"))
        .args(["--check", "docs/results.md", "README.md"])
        .current_dir(&root)
        .output()
        .expect("python3 runs (the standard library is all the script needs)");
    assert!(
        out.status.success(),
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    // The blocks are there: a document that lost its markers would pass the check vacuously.
    let results = std::fs::read_to_string(root.join("docs/results.md")).unwrap();
    assert!(
        results.matches("<!-- verdicts: ").count() >= 8,
        "docs/results.md lost its generated blocks"
    );
    let readme = std::fs::read_to_string(root.join("README.md")).unwrap();
    assert!(readme.contains("<!-- verdicts: results/sb3-hopper-100k/summary.json -->"));
}
