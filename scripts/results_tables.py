#!/usr/bin/env python3
"""The markdown tables of docs/results.md's MinAtar sections, from what `rac-train plot` wrote.

    python3 scripts/results_tables.py DIR ENV

DIR is a `rac-train plot --out` directory holding `summary.json` (greedy evaluations) and
`summary-train.json` (the same plot with `--curve train`), e.g. results/minatar-500k/vs-shannon;
ENV is the env as the summaries name it, e.g. MinAtar/Seaquest. It prints two tables:

1. per group (regularizer): n, the seeds, and for the four metrics (final greedy return, greedy
   AUC, final training return, training AUC) the mean ± sample std [95% bootstrap CI];
2. per group against the plot's baseline: the difference of means [95% CI], P(X > Y), Welch's p
   and the verdict, as `plot` computed them.

Numbers are rounded so that the baseline's mean of each metric shows 3 significant digits; the
statistics themselves are `plot`'s (crates/rac-train/src/report). Nothing is recomputed here.
"""

import json
import math
import sys
from pathlib import Path

METRICS = [
    ("final greedy", "summary.json", "final"),
    ("greedy AUC", "summary.json", "auc"),
    ("final training", "summary-train.json", "final"),
    ("training AUC", "summary-train.json", "auc"),
]


def fail(msg):
    print(f"results_tables.py: {msg}", file=sys.stderr)
    sys.exit(2)


def load(path):
    try:
        return json.loads(path.read_text())
    except FileNotFoundError:
        fail(f"{path} is missing: run `rac-train plot ... --out {path.parent}` (with "
             "`--curve train` for summary-train.json) first")
    except json.JSONDecodeError as e:
        fail(f"{path} is not JSON ({e}); rerun `rac-train plot`")


def decimals(x):
    """Decimals that show `x` with 3 significant digits (at least 0, at most 4)."""
    if x == 0 or not math.isfinite(x):
        return 2
    return max(0, min(4, 2 - math.floor(math.log10(abs(x)))))


def label(reg, lam=None):
    """The row's name; `lam` (a string) is named where the env has more than one lambda."""
    name = "reference (PyTorch)" if reg.startswith("ref-") else f"rac {reg}"
    return name if lam is None else f"{name}, lambda {lam}"


def main():
    if len(sys.argv) != 3:
        fail("usage: python3 scripts/results_tables.py DIR ENV (e.g. results/minatar-500k/"
             "vs-shannon MinAtar/Seaquest)")
    root, env = Path(sys.argv[1]), sys.argv[2]
    summaries = {name: load(root / name) for name in ("summary.json", "summary-train.json")}
    baseline = summaries["summary.json"]["baseline"]
    groups = {}
    for name, summary in summaries.items():
        for g in summary["groups"]:
            if g["env"] == env:
                groups.setdefault((g["reg"], g["lambda"]), {})[name] = g
    if not groups:
        known = sorted({g["env"] for g in summaries["summary.json"]["groups"]})
        fail(f"no group of env {env!r} in {root}/summary.json (its envs: {', '.join(known)})")
    several_lambdas = len({lam for _, lam in groups}) > 1
    base = next((g for (reg, _), g in sorted(groups.items()) if reg == baseline), {})
    digits = {}
    for title, file, key in METRICS:
        ref = base.get(file) or next(iter(groups.values())).get(file)
        digits[title] = decimals(ref[key]["mean"]) if ref else 2
    # The baseline first, then the reference, then the rest by name.
    order = sorted(groups, key=lambda k: (k[0] != baseline, not k[0].startswith("ref-"), k))

    def name(key):
        return label(key[0], key[1] if several_lambdas else None)

    head = ["", "n", "seeds"] + [f"{t}: mean ± sample std [95% CI]" if i == 0 else t
                                 for i, (t, _, _) in enumerate(METRICS)]
    print(f"| {env} | " + " | ".join(head[1:]) + " |")
    print("|" + "---|" * len(head))
    for group_key in order:
        g = groups[group_key]
        first = g.get("summary.json") or g.get("summary-train.json")
        cells = [name(group_key), str(first["n"]), ",".join(str(s) for s in first["seeds"])]
        for title, file, key in METRICS:
            m = g.get(file, {}).get(key)
            d = digits[title]
            if m is None:
                cells.append("-")
            elif m.get("std") is None:
                cells.append(f"{m['mean']:.{d}f}")
            else:
                cells.append(f"{m['mean']:.{d}f} ± {m['std']:.{d}f} "
                             f"[{m['ci'][0]:.{d}f}, {m['ci'][1]:.{d}f}]")
        print("| " + " | ".join(cells) + " |")

    print()
    print(f"| against {label(baseline)} | metric | n vs n | difference [95% CI] | P(X > Y) | "
          "Welch p | verdict |")
    print("|---|---|---|---|---|---|---|")
    for reg, lam in order:
        if reg == baseline:
            continue
        for title, file, key in METRICS:
            comp = next((c for c in summaries[file]["comparisons"]
                         if c["env"] == env and c["reg"] == reg and c["lambda"] == lam), None)
            if comp is None:
                continue
            c, d = comp[key], digits[title]

            def num(x, fmt):
                return "-" if x is None else format(x, fmt)

            ci = c.get("ci") or [None, None]
            row = f"{reg}, lambda {lam}" if several_lambdas else reg
            print(f"| {row} | {title} | {comp['n']} vs {comp['n_baseline']} | "
                  f"{num(c.get('difference'), f'+.{d}f')} "
                  f"[{num(ci[0], f'+.{d}f')}, {num(ci[1], f'+.{d}f')}] | "
                  f"{num(c.get('p_improvement'), '.2f')} | {num(c.get('welch_p'), '.2f')} | "
                  f"{c['verdict']} |")


if __name__ == "__main__":
    main()
