"""Re-makes every committed summary (and its figures) from results/index.toml: each entry's
`rac-train plot` arguments with `--out` its own folder, run from the repository root.

    python3 scripts/replot_results.py [STUDY ...]      (default: every study)

RAC_TRAIN names the binary (default target/debug/rac-train, which `cargo build -p rac-train`
makes). crates/rac-train/tests/committed_results.rs checks that the committed summaries are
what this makes.
"""

import os
import subprocess
import sys
import tomllib
from pathlib import Path

root = Path(__file__).resolve().parent.parent
binary = os.environ.get("RAC_TRAIN", str(root / "target/debug/rac-train"))
index = tomllib.loads((root / "results/index.toml").read_text())
wanted = set(sys.argv[1:])
for study in index["study"]:
    if wanted and study["dir"] not in wanted:
        continue
    for entry in study.get("summary", []):
        if not entry.get("plot"):
            continue
        out = Path("results") / study["dir"] / Path(entry["file"]).parent
        cmd = [binary, "plot", *entry["plot"], "--out", str(out)]
        done = subprocess.run(cmd, cwd=root, capture_output=True, text=True)
        if done.returncode != 0:
            sys.exit(f"{' '.join(cmd)}: {done.stderr.strip()}")
        print(f"{out / Path(entry['file']).name}: {' '.join(entry['plot'])}")
