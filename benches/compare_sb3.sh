#!/usr/bin/env bash
# rac-train against Stable-Baselines3's SAC (PyTorch on the CPU) on Hopper-v5, side by side.
#
# Both run SAC's settings (256-256, Adam 3e-4, batch 256, buffer 1e6, one update per env step,
# fixed temperature 0.2: rac's `--reg shannon --lambda 0.2`), WARMUP uniform-random steps, then
# STEPS learning steps; each reports env steps per second over the learning steps only. The runs
# alternate A B A B (ROUNDS rounds), so that a slow period of a shared machine hits both alike,
# and the script prints each run, the medians and the ratio of the medians, then the ratio per
# round with its geometric mean and a 95% CI (Student's t on the log ratios) against TARGET
# (2.5x).
#
# SB3 and PyTorch go into .venv-sb3 (ignored by git, ~5.5 GB: PyPI's torch wheel is the CUDA
# build, which runs on the CPU; the CPU-only index is not reachable from here). Needs
# `bash scripts/setup.sh` first (libmujoco for rac).
#   bash benches/compare_sb3.sh            # STEPS=3000 WARMUP=5000 ROUNDS=2 TARGET=2.5
#   ROUNDS=6 bash benches/compare_sb3.sh   # an interval worth reading
set -euo pipefail
cd "$(dirname "$0")/.."
STEPS=${STEPS:-3000}
WARMUP=${WARMUP:-5000}
ROUNDS=${ROUNDS:-2}
TARGET=${TARGET:-2.5}
source benches/sb3_venv.sh
[ -f .mujoco/lib/libmujoco.so ] || bash scripts/setup.sh
cargo build -p rac-train
BIN=target/debug/rac-train
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

rac_run() {
  local dir="$work/rac-$1"
  "$BIN" --env Hopper --reg shannon --lambda 0.2 --seed "$1" \
    --total-steps $((WARMUP + STEPS)) --learning-starts "$WARMUP" \
    --eval-every 100000000 --eval-episodes 1 --checkpoint-every 100000000 \
    --run-dir "$dir" > "$dir.log" 2>&1
  # perf/sps is the mean speed since the start, logged every 1000 steps: the learning phase's
  # speed is (T - WARMUP) / (elapsed(T) - elapsed(WARMUP)) with elapsed(t) = t / sps(t).
  "$VENV/bin/python" - "$dir/perf.csv" "$WARMUP" "$STEPS" <<'EOF'
import csv, json, sys
path, warmup, steps = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
sps = {int(r["step"]): float(r["value"]) for r in csv.DictReader(open(path)) if r["tag"] == "perf/sps"}
end = max(sps)
elapsed = (end / sps[end]) - (warmup / sps[warmup])
print(json.dumps({"impl": "rac", "steps": end - warmup, "seconds": elapsed,
                  "steps_per_s": (end - warmup) / elapsed}))
EOF
}

sb3_run() {
  "$VENV/bin/python" benches/sb3_sac_speed.py --steps "$STEPS" --learning-starts "$WARMUP" --seed "$1" 2>/dev/null | tail -n 1
}

echo "Hopper-v5, SAC settings, $WARMUP random steps then $STEPS learning steps, $ROUNDS rounds (A B A B)"
echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs)"
: > "$work/results.jsonl"
for round in $(seq 1 "$ROUNDS"); do
  sb3_run "$round" | tee -a "$work/results.jsonl"
  rac_run "$round" | tee -a "$work/results.jsonl"
done
"$VENV/bin/python" - "$work/results.jsonl" "$TARGET" <<'EOF'
import json, math, statistics, sys
rows = [json.loads(l) for l in open(sys.argv[1]) if l.strip()]
target = float(sys.argv[2])
med = {k: statistics.median(r["steps_per_s"] for r in rows if r["impl"] == k) for k in ("sb3", "rac")}
print()
print("| implementation | steps/s (median) | runs |")
print("|---|---:|---|")
for k, name in (("sb3", "Stable-Baselines3 SAC (PyTorch, CPU)"), ("rac", "rac-train (Burn flex)")):
    runs = ", ".join(f"{r['steps_per_s']:.1f}" for r in rows if r["impl"] == k)
    print(f"| {name} | {med[k]:.1f} | {runs} |")
print()
print(f"ratio of the medians rac / SB3: {med['rac'] / med['sb3']:.2f}x")
# The ratio per round (its two runs back to back share the machine's state), summarized on the
# log scale: geometric mean, the sample std of the log ratios, and a 95% CI from Student's t.
sb3 = [r["steps_per_s"] for r in rows if r["impl"] == "sb3"]
rac = [r["steps_per_s"] for r in rows if r["impl"] == "rac"]
logs = [math.log(b / a) for a, b in zip(sb3, rac)]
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
print(f"ratio rac / SB3, n = {n} rounds: geometric mean {math.exp(mean):.2f}x, "
      f"sample std of ln(ratio) {sd:.3f}, 95% CI [{lo:.2f}, {hi:.2f}]")
if lo > target:
    verdict = f"above {target}x (the CI excludes it)"
elif hi < target:
    verdict = f"below {target}x (the CI excludes it)"
else:
    verdict = f"no detectable difference from {target}x (the CI contains it)"
print(f"against the target {target}x: {verdict}")
EOF
