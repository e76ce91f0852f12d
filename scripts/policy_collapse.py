#!/usr/bin/env python3
"""Which discrete runs ended in a deterministic policy, from their run directories.

    python3 scripts/policy_collapse.py DIR [--tail N]

DIR holds run directories (each with `config.json`, `eval.csv` and `metrics.csv`, as `rac-train`
writes them), at any depth, e.g. results/minatar-500k/MinAtar_SpaceInvaders. For each finished
run it prints one markdown row:

- reg, lambda, seed and the final greedy return (the last row of `eval.csv`);
- `flat evals`: how many evaluations at the end returned the final mean with std 0;
- `same train eps`: the share of the last N training episodes (`rollout/ep_return`, N = 200
  unless --tail) whose return equals the most common one;
- `diag/entropy`, `train/policy_sparsity` (the share of actions at probability 0) and
  `diag/max_prob` at the last logged step;
- `collapsed`: yes when the final evaluation has std 0, at least 3 evaluations at the end are
  flat and at least 95% of the last N training episodes return the same. Training episodes are
  sampled from the stochastic policy, so a policy that still explores does not pass that test.

Rows are sorted by reg, lambda (numbers, then `auto`) and seed. A missing DIR, a DIR without runs or a malformed file
is a one-line error, exit 2.
"""

import argparse
import csv
import gzip
import json
import sys
from collections import Counter
from pathlib import Path


def fail(msg):
    print(f"policy_collapse.py: {msg}", file=sys.stderr)
    sys.exit(2)


def read_rows(path):
    """The rows of a CSV, or of its gzip-compressed `.gz` (committed studies keep metrics.csv
    as the slim metrics.csv.gz of scripts/commit_results.py: every episode, each tag's last row)."""
    gz = path.with_name(path.name + ".gz")
    try:
        if not path.exists() and gz.exists():
            with gzip.open(gz, "rt", newline="") as f:
                return list(csv.DictReader(f))
        with path.open(newline="") as f:
            return list(csv.DictReader(f))
    except (OSError, csv.Error) as e:
        fail(f"cannot read {path}: {e}")


def last_scalars(metrics, tags):
    """The value of each tag at its last logged step (None where the tag is absent)."""
    last = {t: (-1, None) for t in tags}
    for row in metrics:
        tag = row["tag"]
        if tag in last:
            step = int(row["step"])
            if step >= last[tag][0]:
                last[tag] = (step, float(row["value"]))
    return {t: v for t, (_, v) in last.items()}


def run_row(run, tail):
    try:
        cfg = json.loads((run / "config.json").read_text())
        evals = read_rows(run / "eval.csv")
        metrics = read_rows(run / "metrics.csv")
        means = [float(r["mean_return"]) for r in evals]
        stds = [float(r["std_return"]) for r in evals]
        episodes = [float(r["value"]) for r in metrics if r["tag"] == "rollout/ep_return"]
        diag = last_scalars(metrics, ["diag/entropy", "train/policy_sparsity", "diag/max_prob"])
        reg, lam, seed = cfg["reg"], lambda_text(cfg["lambda"]), int(cfg["seed"])
    except (OSError, ValueError, KeyError, TypeError) as e:
        fail(f"{run}: {e} (expected a rac-train run directory; rerun the run or remove it)")
    if not means:
        fail(f"{run}/eval.csv has no evaluation (the run has not evaluated yet; wait or remove it)")
    flat = 0
    for m, s in zip(reversed(means), reversed(stds)):
        if m != means[-1] or s != 0.0:
            break
        flat += 1
    last_eps = episodes[-tail:]
    same = Counter(last_eps).most_common(1)[0][1] / len(last_eps) if last_eps else float("nan")
    collapsed = stds[-1] == 0.0 and flat >= 3 and same >= 0.95
    return (reg, lam, seed, means[-1], flat, same, diag, collapsed)


def lambda_text(lam):
    """A config's lambda as the table shows it: `0.01` for 0.01, `auto` as written."""
    return f"{lam:g}" if isinstance(lam, (int, float)) else str(lam)


def lambda_order(lam):
    """Numeric lambdas in increasing order, then the rest (e.g. `auto`) by name."""
    try:
        return (0, float(lam), "")
    except ValueError:
        return (1, 0.0, lam)


def fmt(x):
    return "-" if x is None else f"{x + 0.0:.3g}"


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("dir", type=Path)
    ap.add_argument("--tail", type=int, default=200, help="training episodes at the end to compare")
    args = ap.parse_args()
    if args.tail < 1:
        fail(f"--tail must be at least 1, got {args.tail}")
    if not args.dir.is_dir():
        fail(f"{args.dir} is not a directory (give the folder that holds the run directories)")
    runs = sorted(p.parent for p in args.dir.rglob("finished.json"))
    runs = [r for r in runs if (r / "config.json").exists()]
    if not runs:
        fail(f"no finished run under {args.dir} (a run directory holds finished.json and config.json)")
    rows = sorted((run_row(r, args.tail) for r in runs), key=lambda r: (r[0], lambda_order(r[1]), r[2]))
    print(f"| reg | lambda | seed | final greedy | flat evals | same train eps (last {args.tail}) "
          "| entropy | sparsity | max prob | collapsed |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for reg, lam, seed, final, flat, same, diag, collapsed in rows:
        print(f"| {reg} | {lam} | {seed} | {final:g} | {flat} | {same:.2f} "
              f"| {fmt(diag['diag/entropy'])} | {fmt(diag['train/policy_sparsity'])} "
              f"| {fmt(diag['diag/max_prob'])} | {'yes' if collapsed else 'no'} |")


if __name__ == "__main__":
    main()
