#!/usr/bin/env bash
# The paper's sparsity-threshold claim (Section 5.1, Appendix H: "cos has the strongest sparseness
# power", i.e. it reaches full support last as lambda grows) over random MDPs of many seeds.
#
# For each seed, `rac-train tabular figures` solves the random MDP (S = 50, A = 10, the paper's
# Appendix H.1 generator with that seed) exactly by RPI for the seven regularizers of Section 5.1
# on LAMBDAS log-spaced lambdas in [1e-3, 1e2], and records the smallest lambda at which the
# optimal policy has full support (Definition 1's delta = 1). This script collects those
# thresholds into OUT/thresholds.csv (seed, reg, lambda) and OUT/summary.json: per regularizer
# n, mean, sample std and a percentile-bootstrap 95% CI of log10(threshold) (10,000 resamples,
# seed 0), and how often each regularizer is the last to reach full support (ties shared).
# Seed 0's full figure set (CSVs, summary.json, PNGs) goes to OUT/seed0.
#   bash scripts/sparsity_seeds.sh            # SEEDS=20 LAMBDAS=81 OUT=results/tabular-sparsity
# Needs `bash scripts/setup.sh` (the .venv's NumPy); ~15 s per seed here.
set -euo pipefail
cd "$(dirname "$0")/.."
SEEDS=${SEEDS:-20}
LAMBDAS=${LAMBDAS:-81}
OUT=${OUT:-results/tabular-sparsity}
cargo build -q -p rac-train
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
for s in $(seq 0 $((SEEDS - 1))); do
  target/debug/rac-train tabular figures --out "$work/seed$s" --seed "$s" --lambdas "$LAMBDAS" > /dev/null
done
mkdir -p "$OUT"
rm -rf "$OUT/seed0"
cp -r "$work/seed0" "$OUT/seed0"
.venv/bin/python - "$work" "$SEEDS" "$OUT" "$LAMBDAS" <<'PY'
import csv, json, sys
import numpy as np
work, n, out, n_lambdas = sys.argv[1], int(sys.argv[2]), sys.argv[3], int(sys.argv[4])
rows, per_reg = [], {}
for s in range(n):
    summary = json.load(open(f"{work}/seed{s}/summary.json"))["random_mdp"]
    regs = sorted(k for k, v in summary.items() if isinstance(v, dict) and "smallest_lambda_with_full_support" in v)
    for reg in regs:
        lam = summary[reg]["smallest_lambda_with_full_support"]
        rows.append((s, reg, lam))
        per_reg.setdefault(reg, []).append(lam)
with open(f"{out}/thresholds.csv", "w", newline="") as f:
    w = csv.writer(f)
    w.writerow(["seed", "reg", "smallest_lambda_with_full_support"])
    w.writerows(rows)
rng = np.random.default_rng(0)
last = {reg: 0.0 for reg in per_reg}
for s in range(n):
    vals = {reg: per_reg[reg][s] for reg in per_reg}
    top = max(v for v in vals.values() if v is not None)
    winners = [r for r, v in vals.items() if v == top]
    for r in winners:
        last[r] += 1.0 / len(winners)
groups = {}
for reg, lams in per_reg.items():
    x = np.log10(np.array([np.inf if v is None else v for v in lams]))
    boot = rng.choice(x, size=(10000, len(x)), replace=True).mean(axis=1)
    groups[reg] = {
        "n": len(x), "thresholds": lams,
        "log10_mean": float(x.mean()), "log10_std": float(x.std(ddof=1)),
        "log10_ci95": [float(np.percentile(boot, 2.5)), float(np.percentile(boot, 97.5))],
        "geometric_mean": float(10 ** x.mean()),
        "min": float(np.min(lams)), "max": float(np.max(lams)),
        "times_last_to_full_support": last[reg],
    }
json.dump({"seeds": n, "lambdas": n_lambdas, "lambda_range": [1e-3, 1e2],
           "bootstrap": {"resamples": 10000, "seed": 0, "confidence": 0.95},
           "groups": groups}, open(f"{out}/summary.json", "w"), indent=1)
print(f"| regularizer | n | geometric mean of the threshold | log10: mean ± sample std | 95% CI of the log10 mean | range | last to full support (of {n}) |")
print("|---|---|---|---|---|---|---|")
for reg, g in sorted(groups.items(), key=lambda kv: -kv[1]["log10_mean"]):
    print(f"| {reg} | {g['n']} | {g['geometric_mean']:.3g} | {g['log10_mean']:.3f} ± {g['log10_std']:.3f} | "
          f"[{g['log10_ci95'][0]:.3f}, {g['log10_ci95'][1]:.3f}] | {g['min']:.3g} - {g['max']:.3g} | {g['times_last_to_full_support']:g} |")
PY
