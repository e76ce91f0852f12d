#!/usr/bin/env bash
# rac's sweeps on a real (one-node) Slurm: submitted, preempted, requeued, killed and collected,
# each run compared byte for byte with the same sweep run locally. Needs root (it starts the
# cluster of scripts/slurm_local.sh, which it leaves running; `bash scripts/slurm_local.sh stop`
# stops it) and a built rac-train (`cargo build -p rac-train`; RAC_TRAIN=PATH for another).
#   bash scripts/slurm_test.sh          about 15 min on 2 cores
#   PHASES="2 4" bash scripts/slurm_test.sh   only some of the four parts below
# Work files go to WORK (default /tmp/rac-slurm-test, made anew). Prints PASS/FAIL per check and
# exits 1 if any failed.
set -uo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
bin=${RAC_TRAIN:-$root/target/debug/rac-train}
work=${WORK:-/tmp/rac-slurm-test}
[ -x "$bin" ] || { echo "slurm_test.sh: no $bin: run cargo build -p rac-train first" >&2; exit 2; }
bash "$root/scripts/slurm_local.sh" start || exit 2
rm -rf "$work" && mkdir -p "$work"
failed=0
phases=" ${PHASES:-1 2 3 4} "
want() { [[ "$phases" == *" $1 "* ]]; }
check() { # check NAME CONDITION...
  local name=$1; shift
  if "$@"; then echo "PASS $name"; else echo "FAIL $name"; failed=1; fi
}

# A sweep file: Pendulum and CartPole, shannon and tsallis, seeds 0-1, small and short.
sweep_file() { # sweep_file PATH OUT STEPS
  cat > "$1" <<EOF
out = "$2"
[run]
total_steps = $3
learning_starts = 500
hidden = [32, 32]
batch_size = 32
eval_every = 1000
eval_episodes = 2
checkpoint_every = 500
[grid]
env = ["Pendulum", "CartPole"]
reg = ["shannon", "tsallis"]
lambda = [0.1]
seed = [0, 1]
EOF
}

# Waits until no task of job $1 is queued or running; at most $2 seconds.
wait_job() {
  local t=0
  while [ -n "$(squeue -h -j "$1" 2>/dev/null)" ]; do
    sleep 2; t=$((t + 2))
    [ "$t" -ge "$2" ] && { echo "slurm_test.sh: job $1 still queued after $2 s" >&2; squeue; return 1; }
  done
  return 0
}

# Byte-equal eval.csv and metrics.csv of every run under $1 and $2.
same_runs() {
  local a=$1 b=$2 n=0
  while IFS= read -r cfg; do
    local d rel
    d=$(dirname "$cfg"); rel=${d#"$a"/}
    for f in eval.csv metrics.csv; do
      cmp -s "$d/$f" "$b/$rel/$f" || { echo "  differs: $rel/$f" >&2; return 1; }
    done
    [ -f "$b/$rel/finished.json" ] || { echo "  not finished: $rel" >&2; return 1; }
    n=$((n + 1))
  done < <(find "$a" -name config.json)
  [ "$n" -gt 0 ]
}

submit() { # submit SCRIPT -> job id
  sbatch --parsable "$1" | cut -d';' -f1
}

# 1. The same sweep locally and on Slurm, one run per task and as populations of 2.
if want 1; then
sweep_file "$work/local.toml" "$work/local" 3000
"$bin" sweep --config "$work/local.toml" --jobs 2 > "$work/local.log" 2>&1
check "local sweep finished" test "$(find "$work/local" -name finished.json | wc -l)" -eq 8
for mode in single population; do
  sweep_file "$work/$mode.toml" "$work/$mode" 3000
  # This node has 2 cores: a population of 2 on both of them (the default asks 2 per member).
  extra=(); [ "$mode" = population ] && extra=(--population 2 --cpus-per-task 2)
  "$bin" sweep --config "$work/$mode.toml" --emit slurm --jobs 2 --time 00:30:00 "${extra[@]}" > /dev/null
  job=$(submit "$work/$mode/sweep.slurm")
  wait_job "$job" 900
  check "slurm sweep ($mode) byte-equal to the local one" same_runs "$work/local" "$work/$mode"
  "$bin" plot "$work/local" --out "$work/plot-local" > /dev/null 2>&1
  "$bin" plot "$work/$mode" --out "$work/plot-$mode" > /dev/null 2>&1
  check "plot of the slurm sweep ($mode) equals the local one" cmp -s "$work/plot-local/summary.json" "$work/plot-$mode/summary.json"
done
fi

# 2. Preemption, three ways, on one longer run each (60k steps, about a minute); each must end byte-equal to the
#    same run never interrupted.
long_file() { # long_file PATH OUT
  cat > "$1" <<EOF
out = "$2"
[run]
env = "Pendulum"
total_steps = 60000
learning_starts = 500
hidden = [32, 32]
batch_size = 32
eval_every = 1000
eval_episodes = 1
checkpoint_every = 1000
[grid]
seed = [7]
EOF
}
if want 2; then
long_file "$work/long-local.toml" "$work/long-local"
"$bin" sweep --config "$work/long-local.toml" > /dev/null 2>&1
# Waits until the only run under $1 has a checkpoint and has trained past it.
wait_checkpoint() {
  local t=0
  until [ -f "$(find "$1" -path '*checkpoint/state.json' | head -1)" ] && [ "$(find "$1" -name eval.csv -exec wc -l {} + | awk '{print $1}' | head -1)" -ge 3 ]; do
    sleep 1; t=$((t + 1)); [ "$t" -ge 300 ] && return 1
  done
  return 0
}
for how in requeue usr1 kill; do
  long_file "$work/long-$how.toml" "$work/long-$how"
  "$bin" sweep --config "$work/long-$how.toml" --emit slurm --time 01:00:00 > /dev/null
  job=$(submit "$work/long-$how/sweep.slurm")
  wait_checkpoint "$work/long-$how" || { check "long-$how got a checkpoint" false; continue; }
  case $how in
    requeue) scontrol requeue "${job}_0" ;;                  # a preemption: SIGTERM, then requeue
    usr1) scancel --signal=USR1 --batch "${job}_0" ;;        # the time-limit warning, by hand
    kill) scancel --signal=KILL --full "${job}_0"; sleep 3; scontrol requeue "${job}_0" 2>/dev/null ;;  # a hard kill, then requeued (Slurm may have requeued it already)
  esac
  wait_job "$job" 900
  check "preempted by $how, resumed, byte-equal" same_runs "$work/long-local" "$work/long-$how"
  logs=$(cat "$work/long-$how"/slurm-*.log 2>/dev/null)
  check "preempted by $how: the log shows a resume" grep -q "resuming" <<<"$logs"
done
fi

# 3. A task hitting its time limit: warned, checkpointed, requeued, resumed until done. The
#    run is made slow enough to need two starts of 3 min 1 s.
if want 3; then
cat > "$work/limit.toml" <<EOF
out = "$work/limit"
[run]
env = "Pendulum"
total_steps = 30000
learning_starts = 500
hidden = [256, 256]
batch_size = 256
eval_every = 5000
eval_episodes = 1
checkpoint_every = 1000
[grid]
seed = [3]
EOF
"$bin" sweep --config "$work/limit.toml" --emit slurm --time 00:03:01 > /dev/null
job=$(submit "$work/limit/sweep.slurm")
wait_job "$job" 1500
check "a task past its time limit finished after requeues" test -f "$(find "$work/limit" -name finished.json | head -1)"
check "the time-limit log shows an interruption and a resume" grep -q "resuming" <(cat "$work/limit"/slurm-*.log)
fi

# 4. Bad cluster input: one-line errors before sbatch (exit 2), and a task whose paths are not
#    on the node says so and is not requeued.
if want 4; then
sweep_file "$work/bad.toml" "$work/bad" 1000
out=$("$bin" sweep --config "$work/bad.toml" --emit slurm --time 00:02:00 2>&1); rc=$?
check "a time limit inside the warning is refused" test "$rc" = 2 -a -n "$(grep -o 'warned 120 s' <<<"$out")"
out=$("$bin" sweep --config "$work/bad.toml" --emit slurm --partition nosuch 2>&1); rc=$?
check "an unknown partition is refused" test "$rc" = 2 -a -n "$(grep -o 'no such partition' <<<"$out")"
out=$("$bin" sweep --config "$work/bad.toml" --emit slurm --time forever 2>&1); rc=$?
check "a malformed time limit is refused" test "$rc" = 2 -a -n "$(grep -o 'not a Slurm time limit' <<<"$out")"
out=$("$bin" sweep --config "$work/bad.toml" --emit slurm --population 4 2>&1); rc=$?
check "a task larger than any node is refused" test "$rc" = 2 -a -n "$(grep -o 'the largest node here has' <<<"$out")"
"$bin" sweep --config "$work/bad.toml" --emit slurm > /dev/null
mv "$work/bad.toml" "$work/bad-moved.toml"
job=$(submit "$work/bad/sweep.slurm")
wait_job "$job" 120
check "a path missing on the node is named in the task's log" grep -q "does not exist on" <(cat "$work/bad"/slurm-*.log)
fi

[ "$failed" = 0 ] && echo "slurm_test.sh: all checks passed" || echo "slurm_test.sh: some checks FAILED"
exit "$failed"
