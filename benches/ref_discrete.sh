#!/usr/bin/env bash
# The reference discrete SAC (benches/ref_sac_discrete.py, PyTorch, CleanRL's sac_atari.py
# style) on rac's settings, one rac run directory per seed, so that
#   rac-train plot OUT --baseline ref-sac-discrete
# puts rac's discrete runs beside it (docs/results.md, "The discrete agent").
# Settings default to configs/cartpole.toml's (64-64, Adam 1e-3, batch 256, 1000 random steps,
# Polyak 0.005 every update, one update per step, evaluation every 2500 steps); every one can be
# overridden, and EXTRA passes more flags (e.g. EXTRA="--target-update-interval 8000 --tau 1").
# ALGO=dqn runs the script's CleanRL-style DQN instead (reg ref-dqn; its CartPole settings are
# CleanRL's dqn.py: HIDDEN=120,84 LR=2.5e-4 BATCH=128 LEARNING_STARTS=10000 EXTRA="--train-freq 10
# --tau 1 --target-update-interval 50"; the interval counts updates, CleanRL's 500 env steps).
# Runs JOBS at a time, one torch thread each (~150-200 steps/s on CartPole here). An existing
# run is refused (OVERWRITE=1 replaces it). SB3's venv holds torch (benches/sb3_venv.sh).
#   bash benches/ref_discrete.sh                                  # CartPole, seeds 0-4
#   ENV=MinAtar/Breakout LAMBDA=0.01 STEPS=500000 HIDDEN=128 LR=1e-4 BATCH=32 LEARNING_STARTS=5000 \
#     EVAL_EVERY=10000 EXTRA="--train-freq 4 --tau 1 --target-update-interval 2500 --adam-eps 1.5e-3 \
#     --buffer-size 100000" OUT=results/discrete-minatar bash benches/ref_discrete.sh
#     (configs/minatar-breakout.toml's settings: the paper's Atari ones at MinAtar's sizes)
set -euo pipefail
cd "$(dirname "$0")/.."
source benches/sb3_venv.sh
"$VENV/bin/python" -c "import minatar" 2>/dev/null ||
  "$VENV/bin/python" -m pip install -q --disable-pip-version-check --no-deps minatar==1.0.15
SEEDS=${SEEDS:-0 1 2 3 4}
ENV=${ENV:-CartPole}
LAMBDA=${LAMBDA:-0.05}
STEPS=${STEPS:-50000}
EVAL_EVERY=${EVAL_EVERY:-2500}
EVAL_EPISODES=${EVAL_EPISODES:-10}
LEARNING_STARTS=${LEARNING_STARTS:-1000}
HIDDEN=${HIDDEN:-64,64}
LR=${LR:-1e-3}
BATCH=${BATCH:-256}
JOBS=${JOBS:-2}
OUT=${OUT:-results/discrete-cartpole}
EXTRA=${EXTRA:-}
ALGO=${ALGO:-sac}
flags=()
[ "${OVERWRITE:-0}" = 1 ] && flags+=(--overwrite)
for seed in $SEEDS; do
  echo "$seed"
done | xargs -P "$JOBS" -I{} "$VENV/bin/python" benches/ref_sac_discrete.py --algo "$ALGO" --env "$ENV" \
  --lambda "$LAMBDA" --seed {} --total-steps "$STEPS" --eval-every "$EVAL_EVERY" \
  --eval-episodes "$EVAL_EPISODES" --learning-starts "$LEARNING_STARTS" --hidden "$HIDDEN" \
  --lr "$LR" --batch-size "$BATCH" --out "$OUT" "${flags[@]}" $EXTRA
