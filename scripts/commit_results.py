"""Puts a study's run directories into the form results/ commits (and replaces symlinked runs).

    python3 scripts/commit_results.py results/STUDY [results/OTHER ...]
    python3 scripts/commit_results.py --collect runs/STUDY results/STUDY
    python3 scripts/commit_results.py --copy results/FROM GLOB [GLOB ...] --into results/STUDY

With --collect, the finished runs (finished.json present) of a study trained elsewhere (an
ignored runs/ folder, so that results/ only ever holds finished runs) are copied into
results/STUDY first (config.json, eval.csv, finished.json, numerics.json, run.toml and the
logs), keeping their paths below the study folder; runs still going are left out; then the
facts of the study's entry in results/index.toml (envs, regularizers, lambdas, seeds, steps,
runs, numerics) are rewritten from its runs, which crates/rac-train/tests/committed_results.rs
checks.

With --copy, the committed runs of results/FROM that match a GLOB (a run's path below FROM,
e.g. 'HalfCheetah/*-l0.1-s*') replace the same-named runs of results/STUDY (a study that reuses
another's runs, copied, never linked), and the entry's `copied_runs` names where each came from;
then the facts are rewritten as with --collect.

For every run directory (config.json and eval.csv) under each folder given:
- metrics.csv -> metrics.csv.gz and perf.csv -> perf.csv.gz: every `rollout/ep_return` and
  `perf/sps` row (what `rac-train plot` reads: the training curve and steps/s), and of every
  other tag its last row (the end-of-run values scripts/policy_collapse.py reads), in their
  order, gzip-compressed with a zero mtime (the same input gives the same bytes). The full
  CSVs stay where they are, ignored by git (.gitignore), for local use.
- A run directory that is a symlink (a study that reused another study's runs) becomes a real
  directory holding a copy of the linked run's files, so that studies never point into each
  other; the study's entry in results/index.toml names where the copies came from.
Idempotent; prints what it changed.
"""

import gzip
import shutil
import sys
from pathlib import Path

KEEP_ALL = ("rollout/ep_return", "perf/sps")
# Files a committed run keeps (besides the .gz logs); the rest of a linked run is not copied.
COPY = ("config.json", "eval.csv", "finished.json", "numerics.json", "run.toml",
        "metrics.csv", "perf.csv", "metrics.csv.gz", "perf.csv.gz")


def slim(text):
    """The rows kept: all rows of KEEP_ALL, the last row of every other tag, in file order."""
    lines = text.splitlines(keepends=True)
    if not lines:
        return ""
    header, rows = lines[0], lines[1:]
    last = {}
    for i, row in enumerate(rows):
        parts = row.split(",", 2)
        if len(parts) == 3 and parts[1] not in KEEP_ALL:
            last[parts[1]] = i
    keep = set(last.values())
    out = [header]
    for i, row in enumerate(rows):
        parts = row.split(",", 2)
        if (len(parts) == 3 and parts[1] in KEEP_ALL) or i in keep:
            out.append(row)
    return "".join(out)


def write_gz(csv_path):
    if not csv_path.is_file():
        return False
    data = slim(csv_path.read_text()).encode()
    gz = csv_path.with_name(csv_path.name + ".gz")
    blob = gzip.compress(data, compresslevel=9, mtime=0)
    if gz.is_file() and gz.read_bytes() == blob:
        return False
    gz.write_bytes(blob)
    return True


def run_dirs(root):
    for path in sorted(root.rglob("config.json")):
        d = path.parent
        if (d / "eval.csv").is_file():
            yield d


def unlink_runs(root):
    """Replaces every symlinked directory under root by a copy of the run it points to."""
    for link in sorted(p for p in root.rglob("*") if p.is_symlink()):
        target = link.resolve()
        if not target.is_dir():
            continue
        link.unlink()
        link.mkdir()
        for name in COPY:
            if (target / name).is_file():
                shutil.copy2(target / name, link / name)
        print(f"{link}: now a copy of {target.relative_to(Path.cwd()) if target.is_relative_to(Path.cwd()) else target}")


def collect(src, dest):
    """Copies the finished runs of src into dest (the files of COPY), keeping their paths."""
    copied = 0
    for d in run_dirs(src):
        if not (d / "finished.json").is_file():
            continue
        to = dest / d.relative_to(src)
        to.mkdir(parents=True, exist_ok=True)
        for name in COPY:
            if (d / name).is_file() and not name.endswith(".gz"):
                shutil.copy2(d / name, to / name)
        copied += 1
    print(f"{dest}: {copied} finished run(s) copied from {src}")


def copy_runs(src, patterns, dest):
    """Replaces dest's runs by copies of src's runs matching `patterns`; returns their names."""
    names = sorted({d.relative_to(src).as_posix() for d in run_dirs(src)
                    if any(d.relative_to(src).match(p) for p in patterns)})
    if not names:
        sys.exit(f"{src}: no run matches {' '.join(patterns)} (a run's path below the study)")
    for name in names:
        to = dest / name
        if to.is_symlink() or to.is_file():
            to.unlink()
        elif to.is_dir():
            shutil.rmtree(to)
        to.mkdir(parents=True)
        for f in COPY:
            if (src / name / f).is_file():
                shutil.copy2(src / name / f, to / f)
    print(f"{dest}: {len(names)} run(s) copied from {src}")
    return names


def record_copies(study, src, names):
    """Rewrites the `copied_runs` of `study`'s entry in results/index.toml: `names` come from
    `src` (a study folder beside it); earlier entries for other runs stay."""
    index = Path("results/index.toml")
    lines = index.read_text().split("\n")
    start = next((i for i, l in enumerate(lines) if l == f'dir = "{study.name}"'), None)
    if start is None:
        sys.exit(f"{study}: no entry in results/index.toml; add one (see the others)")
    end = next((i for i in range(start + 1, len(lines)) if lines[i] == "[[study]]"), len(lines))
    first = next((i for i in range(start, end) if lines[i].startswith("copied_runs = [")), None)
    kept = []
    if first is not None:
        last = next(i for i in range(first, end) if lines[i] == "]")
        kept = [l for l in lines[first + 1:last]
                if l.split('"')[1] not in names]
        del lines[first:last + 1]
    else:
        first = next((i for i in range(start, end) if lines[i].startswith("[[study.")), end)
    new = [f'    {{ run = "{n}", from = "{src.name}/{n}" }},' for n in names]
    body = sorted(kept + new, key=lambda l: l.split('"')[1])
    lines[first:first] = ["copied_runs = ["] + body + ["]"]
    index.write_text("\n".join(lines))


def label(v):
    """A lambda as `rac-train plot` labels it (the shortest decimal; `auto` as it is)."""
    try:
        x = float(v)
    except (TypeError, ValueError):
        return str(v)
    text = repr(x)
    return text[:-2] if text.endswith(".0") else text


def update_index(study):
    """Rewrites the fact lines of `study`'s entry in results/index.toml from its runs."""
    import json
    runs = list(run_dirs(study))
    facts = {"envs": set(), "regularizers": set(), "lambdas": set(), "seeds": set(),
             "steps": set(), "numerics": set()}
    for d in runs:
        c = json.loads((d / "config.json").read_text())
        facts["envs"].add(c["env"]); facts["regularizers"].add(c["reg"])
        facts["lambdas"].add(label(c["lambda"])); facts["seeds"].add(int(c["seed"]))
        if "total_steps" in c:
            facts["steps"].add(int(c["total_steps"]))
        n = d / "numerics.json"
        facts["numerics"].add(json.loads(n.read_text())["numerics"] if n.is_file() else "unrecorded")
    index = Path("results/index.toml")
    lines = index.read_text().split("\n")
    start = next((i for i, l in enumerate(lines) if l == f'dir = "{study.name}"'), None)
    if start is None:
        print(f"{study}: no entry in results/index.toml; add one (see the others)")
        return
    end = next((i for i in range(start + 1, len(lines)) if lines[i] == "[[study]]"), len(lines))
    order = {"lambdas": lambda x: (len(x), x)}
    for i in range(start, end):
        key = lines[i].split(" = ", 1)[0]
        if key in facts:
            values = sorted(facts[key], key=order.get(key))
            lines[i] = f"{key} = {json.dumps(values)}"
        elif key == "runs":
            lines[i] = f"runs = {len(runs)}"
    index.write_text("\n".join(lines))
    print(f"results/index.toml: {study.name} now {len(runs)} runs")


def main():
    args = sys.argv[1:]
    if len(args) >= 5 and args[0] == "--copy" and args[-2] == "--into":
        src, dest = Path(args[1]), Path(args[-1])
        for d in (src, dest):
            if not d.is_dir():
                sys.exit(f"{d}: not a directory (give study folders under results/)")
        names = copy_runs(src, args[2:-2], dest)
        record_copies(dest, src, names)
        update_index(dest)
        args = [args[-1]]
    elif len(args) == 3 and args[0] == "--collect":
        src, dest = Path(args[1]), Path(args[2])
        if not src.is_dir():
            sys.exit(f"{src}: not a directory (the folder the sweep wrote)")
        collect(src, dest)
        update_index(dest)
        args = [args[2]]
    if not args:
        sys.exit("usage: python3 scripts/commit_results.py results/STUDY [...] | --collect SRC DEST"
                 " | --copy FROM GLOB [...] --into STUDY")
    for arg in args:
        root = Path(arg)
        if not root.is_dir():
            sys.exit(f"{root}: not a directory (give a study folder under results/)")
        unlink_runs(root)
        changed = 0
        for d in run_dirs(root):
            changed += write_gz(d / "metrics.csv") + write_gz(d / "perf.csv")
        print(f"{root}: {changed} compressed log(s) written")


if __name__ == "__main__":
    main()
