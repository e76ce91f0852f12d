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
  "$VENV/bin/python" benches/learning_sps.py "$dir/perf.csv" "$WARMUP" rac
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
"$VENV/bin/python" benches/ratio_ci.py "$work/results.jsonl" sb3 "Stable-Baselines3 SAC (PyTorch, CPU)" \
  rac "rac-train (Burn flex)" "$TARGET"
