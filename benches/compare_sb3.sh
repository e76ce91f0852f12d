#!/usr/bin/env bash
# rac-train against Stable-Baselines3's SAC (PyTorch on the CPU) on Hopper-v5, side by side.
#
# Both run SAC's settings (256-256, Adam 3e-4, batch 256, buffer 1e6, one update per env step,
# fixed temperature 0.2: rac's `--reg shannon --lambda 0.2`), WARMUP uniform-random steps, then
# STEPS learning steps; each reports env steps per second over the learning steps only. The runs
# alternate A B A B (ROUNDS rounds), so that a slow period of a shared machine hits both alike,
# and the script prints each run, the medians and the ratio.
#
# SB3 and PyTorch go into .venv-sb3 (ignored by git, ~5.5 GB: PyPI's torch wheel is the CUDA
# build, which runs on the CPU; the CPU-only index is not reachable from here). Needs
# `bash scripts/setup.sh` first (libmujoco for rac).
#   bash benches/compare_sb3.sh            # STEPS=3000 WARMUP=5000 ROUNDS=2
set -euo pipefail
cd "$(dirname "$0")/.."
STEPS=${STEPS:-3000}
WARMUP=${WARMUP:-5000}
ROUNDS=${ROUNDS:-2}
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
"$VENV/bin/python" - "$work/results.jsonl" <<'EOF'
import json, statistics, sys
rows = [json.loads(l) for l in open(sys.argv[1]) if l.strip()]
med = {k: statistics.median(r["steps_per_s"] for r in rows if r["impl"] == k) for k in ("sb3", "rac")}
print()
print("| implementation | steps/s (median) | runs |")
print("|---|---:|---|")
for k, name in (("sb3", "Stable-Baselines3 SAC (PyTorch, CPU)"), ("rac", "rac-train (Burn flex)")):
    runs = ", ".join(f"{r['steps_per_s']:.1f}" for r in rows if r["impl"] == k)
    print(f"| {name} | {med[k]:.1f} | {runs} |")
print()
print(f"ratio rac / SB3: {med['rac'] / med['sb3']:.2f}x")
EOF
