#!/usr/bin/env bash
# The Hopper-v5 experiments (the paper's MuJoCo runs at this machine's scale):
# shannon lambda 0.2 (= SAC, alpha 0.2), tsallis 0.1 and exp 0.1, seeds 0 and 1, 100k steps each,
# JOBS runs at a time (default 1: a run already uses both cores of a 2-core machine). Each run
# goes to $OUT/<reg>-l<lambda>-s<seed>/; finished runs are skipped, a killed one resumes from its
# checkpoint, one that stopped on a non-finite loss is reported and skipped. Then
# `rac-train plot` draws curves.png/svg and summary.md. Needs `bash scripts/setup.sh` first (libmujoco and the model files).
set -euo pipefail
cd "$(dirname "$0")/.."
OUT=${OUT:-results/hopper-100k-three-regularizers}
STEPS=${STEPS:-100000}
JOBS=${JOBS:-1}
SEEDS=${SEEDS:-"0 1"}
cargo build -p rac-train
BIN=${BIN:-target/debug/rac-train}
mkdir -p "$OUT"
for seed in $SEEDS; do
  for spec in "shannon 0.2" "tsallis 0.1" "exp 0.1"; do
    echo "$spec $seed"
  done
done | xargs -P "$JOBS" -L 1 bash -c '
  reg=$0 lambda=$1 seed=$2 dir='"$OUT"'/$0-l$1-s$2
  if [ -f "$dir/eval.csv" ] && tail -n 1 "$dir/eval.csv" | grep -q "^'"$STEPS"',"; then
    echo "$dir: done, skipped"; exit 0
  fi
  if grep -q "not finite" "$dir.log" 2>/dev/null; then
    echo "$dir: diverged before (see $dir.log), skipped"; exit 0
  fi
  if [ -f "$dir/checkpoint/state.json" ]; then
    args=(--resume "$dir")
  else
    args=(--config configs/hopper.toml --reg "$reg" --lambda "$lambda" --seed "$seed" --run-dir "$dir")
  fi
  '"$BIN"' "${args[@]}" --total-steps '"$STEPS"' > "$dir.log" 2>&1 || { echo "$dir failed: see $dir.log"; exit 0; }
  echo "$dir: $(tail -n 1 "$dir/eval.csv")"
'
# Every run, the diverged ones too (their curves end where they stopped).
"$BIN" plot "$OUT"
