"""Two implementations' speeds measured in alternated rounds, compared.

Reads JSON lines {"impl", "steps_per_s"} (A and B alternated, one of each per round) and
prints a table of each side's runs and median, the ratio of the medians B / A, the ratio per
round (its two runs back to back share the machine's state) summarized on the log scale:
geometric mean, the sample std of the log ratios and a 95% CI from Student's t; and, given a
TARGET, whether the CI excludes it.
    python benches/ratio_ci.py RESULTS.jsonl A "A's name" B "B's name" [TARGET]
"""
import json
import math
import statistics
import sys

path, a, a_name, b, b_name = sys.argv[1:6]
target = float(sys.argv[6]) if len(sys.argv) > 6 else None
rows = [json.loads(l) for l in open(path) if l.strip()]
runs = {k: [r["steps_per_s"] for r in rows if r["impl"] == k] for k in (a, b)}
med = {k: statistics.median(v) for k, v in runs.items()}
print()
print("| implementation | steps/s (median) | runs |")
print("|---|---:|---|")
for k, name in ((a, a_name), (b, b_name)):
    print(f"| {name} | {med[k]:.1f} | {', '.join(f'{x:.1f}' for x in runs[k])} |")
print()
print(f"ratio of the medians {b} / {a}: {med[b] / med[a]:.2f}x")
logs = [math.log(y / x) for x, y in zip(runs[a], runs[b])]
n = len(logs)
print("ratio per round: " + ", ".join(f"{math.exp(x):.2f}" for x in logs))
if n < 2:
    print("one round: no interval (ROUNDS=5 or more for one worth reading)")
    sys.exit(0)
# Two-sided 95% quantiles of Student's t for df = 1..30; beyond, the normal's 1.96.
T975 = [12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228, 2.201, 2.179,
        2.160, 2.145, 2.131, 2.120, 2.110, 2.101, 2.093, 2.086, 2.080, 2.074, 2.069, 2.064,
        2.060, 2.056, 2.052, 2.048, 2.045, 2.042]
t = T975[n - 2] if n - 1 <= len(T975) else 1.96
mean, sd = statistics.mean(logs), statistics.stdev(logs)
half = t * sd / math.sqrt(n)
lo, hi = math.exp(mean - half), math.exp(mean + half)
print(f"ratio {b} / {a}, n = {n} rounds: geometric mean {math.exp(mean):.2f}x, "
      f"sample std of ln(ratio) {sd:.3f}, 95% CI [{lo:.2f}, {hi:.2f}]")
if target is not None:
    if lo > target:
        verdict = f"above {target}x (the CI excludes it)"
    elif hi < target:
        verdict = f"below {target}x (the CI excludes it)"
    else:
        verdict = f"no detectable difference from {target}x (the CI contains it)"
    print(f"against the target {target}x: {verdict}")
