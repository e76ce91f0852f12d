#!/usr/bin/env bash
# Stable-Baselines3's SAC learning curves with rac's settings and rac's evaluation, written as
# rac run directories, so that `rac-train plot --baseline sb3-sac OUT` puts them beside rac's
# `--reg shannon --lambda LAMBDA` runs (SAC with a fixed temperature).
#
# Each seed runs benches/sb3_learning.py: SAC(MlpPolicy) on ENV (rac's short name, mapped to
# its Gymnasium id: Hopper -> Hopper-v5, HalfCheetah -> HalfCheetah-v5, ...) with rac's defaults
# (crates/rac-train/src/train/settings/config.rs): 256-256 actor and twin critics (ReLU), Adam lr 3e-4
# eps 1e-8, batch 256, gamma 0.99, tau 0.005 every step, 5000 uniform-random steps, one
# gradient step per env step from step 5001 on, ent_coef = LAMBDA fixed, replay capacity
# min(1e6, STEPS), log std clamped to [-20, 2], truncations bootstrapped and terminations not.
# Evaluation as rac's (train/session/mod.rs, train/eval.rs): after the update of every step t with
# t % EVAL_EVERY == 0 (first at t = EVAL_EVERY, none at 0) and at t = STEPS, EVAL_EPISODES
# greedy episodes (tanh(mean): model.predict(obs, deterministic=True)) on a separate env,
# episode k reset with seed SEED + 1000000 + k; eval.csv gets mean and population std.
# A run goes to OUT/<ENV>/sb3-sac-l<LAMBDA>-s<SEED>/ (the naming of a rac sweep) with
# config.json ("reg": "sb3-sac"), eval.csv, metrics.csv, finished.json, train.log and sb3.json
# (versions, the exact SAC arguments). An existing run is refused (OVERWRITE=1 replaces it).
#
# What cannot be matched: the random streams (SB3: Gymnasium's PCG64 for the env resets and the
# warm-up actions, NumPy's global MT19937 for minibatches, PyTorch's for the weights and the
# policy noise; rac: ChaCha8 and Burn's), so the same seed and the same evaluation seeds give
# other initial states, actions and weights, and seeds are paired by number only; SB3's actor
# step uses the critics after this update's critic step (rac's uses them from before it, as
# crates/rac-agent/src/learner/rac.rs says SAC's reference code does); SB3's squashed log-density adds 1e-6 inside log(1 - tanh(u)^2) (rac
# computes it exactly); SB3's critic loss is half of rac's (the same Adam step up to eps);
# SB3 stores observations as float64 and feeds float32 (rac stores float32); the physics are
# Gymnasium's Hopper-v5 on MuJoCo 3.17.0 (rac re-implements the v5 task on the same libmujoco).
#
# How long: SB3 learns at ~50-56 env steps/s on one torch thread here (measured with STEPS=7000
# and 8000, while another engineer's cargo build shared the 2 cores; two runs at once got ~27
# steps/s each under the same load); the 5000 random steps take ~2 s and an evaluation of 10
# episodes ~0.2-4 s. So one 100k run takes ~30-35 min on a free core and the default 3 seeds,
# two at a time, ~1-1.5 h on a free machine (about twice that while builds run). The rac side
# (~170-250 steps/s, results/hopper-100k) takes ~7-10 min per seed.
#
# SB3 and PyTorch go into .venv-sb3 (ignored by git, ~5.5 GB; see benches/compare_sb3.sh).
#   bash benches/sb3_learning.sh                       # SEEDS="0 1 2" LAMBDA=0.1 ENV=Hopper
#   STEPS=7000 EVAL_EVERY=1000 SEEDS=0 OUT=/tmp/sb3 bash benches/sb3_learning.sh   # a smoke test
set -euo pipefail
cd "$(dirname "$0")/.."
SEEDS=${SEEDS:-0 1 2}
LAMBDA=${LAMBDA:-0.1}
ENV=${ENV:-Hopper}
STEPS=${STEPS:-100000}
EVAL_EVERY=${EVAL_EVERY:-5000}
EVAL_EPISODES=${EVAL_EPISODES:-10}
LEARNING_STARTS=${LEARNING_STARTS:-5000}
JOBS=${JOBS:-2}
OUT=${OUT:-results/sb3-hopper-100k}
OVERWRITE=${OVERWRITE:-0}
source benches/sb3_venv.sh

run_seed() {
  local seed=$1 extra=()
  [ "$OVERWRITE" = 1 ] && extra+=(--overwrite)
  "$VENV/bin/python" benches/sb3_learning.py --env "$ENV" --lambda "$LAMBDA" --seed "$seed" \
    --total-steps "$STEPS" --eval-every "$EVAL_EVERY" --eval-episodes "$EVAL_EPISODES" \
    --learning-starts "$LEARNING_STARTS" --out "$OUT" --threads 1 "${extra[@]}" 2>&1 |
    sed -u "s/^/[sb3 s$seed] /"
  return "${PIPESTATUS[0]}"
}

echo "SB3 SAC on $ENV, lambda (ent_coef) $LAMBDA, $STEPS steps ($LEARNING_STARTS random), eval every $EVAL_EVERY x $EVAL_EPISODES episodes, seeds $SEEDS, $JOBS at a time -> $OUT"
echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs)"
export OMP_NUM_THREADS=1 MKL_NUM_THREADS=1  # one thread per run (nproc honours OMP_NUM_THREADS)
failed=()
declare -A seed_of=()
for seed in $SEEDS; do
  while [ "$(jobs -rp | wc -l)" -ge "$JOBS" ]; do
    wait -n || true
  done
  run_seed "$seed" &
  seed_of[$!]=$seed
done
for pid in "${!seed_of[@]}"; do
  wait "$pid" || failed+=("${seed_of[$pid]}")
done

# LAMBDA as a sweep names it (toml_float of sb3_learning.py: 0.1 -> 0.1, 1 -> 1.0).
rac_lambda=$("$VENV/bin/python" -c '
import decimal, sys
x = float(sys.argv[1])
t = format(decimal.Decimal(repr(x)), "f")
t = t.rstrip("0").rstrip(".") if "." in t else t
print(t + (".0" if x.is_integer() else ""))' "$LAMBDA")
echo
echo "The rac side with the same settings (its defaults are these; one line per seed):"
for seed in $SEEDS; do
  echo "  cargo run -p rac-train -- --env $ENV --reg shannon --lambda $LAMBDA --seed $seed" \
    "--total-steps $STEPS --learning-starts $LEARNING_STARTS --eval-every $EVAL_EVERY" \
    "--eval-episodes $EVAL_EPISODES --run-dir $OUT/$ENV/shannon-l$rac_lambda-s$seed"
done
if [ "$ENV $LAMBDA $STEPS $EVAL_EVERY $EVAL_EPISODES $LEARNING_STARTS" = "Hopper 0.1 100000 5000 10 5000" ]; then
  echo "(results/hopper-100k/Hopper/shannon-l0.1-s0 and -s1 are rac runs with exactly these settings:"
  echo " copying them into $OUT/Hopper/ saves running those two seeds.)"
fi
echo "Then both together:"
echo "  cargo run -p rac-train -- plot $OUT --baseline sb3-sac"
if [ ${#failed[@]} -gt 0 ]; then
  echo "sb3_learning: the run(s) of seed(s) $(printf '%s\n' "${failed[@]}" | sort -n | xargs) failed (see above)" >&2
  exit 1
fi
