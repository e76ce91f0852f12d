#!/usr/bin/env bash
# Checkpoint time and size of a Hopper-v5 run with a full replay buffer (1e6 transitions) saved
# in it (--save-buffer), and the time to resume from it. 1e6 uniform-random steps fill the
# buffer (learning_starts = total_steps: no update, only env steps), the checkpoint at the last
# step holds the networks, the optimizer states and the whole buffer; the run logs the save's
# wall time and the checkpoint's size as perf/checkpoint_seconds and perf/checkpoint_mb
# (perf.csv). Then `--resume` for one more step loads it all back (timed as a whole process:
# start, load, one update, one evaluation episode and its own save). Prints one markdown table.
# Needs `bash scripts/setup.sh` first. About 2-4 minutes here.
#   bash benches/checkpoint.sh
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build -p rac-train
bin=target/debug/rac-train
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
steps=${STEPS:-1000000}
"$bin" --env Hopper --reg shannon --lambda 0.2 --total-steps "$steps" --buffer-size "$steps" \
  --learning-starts "$steps" --eval-every "$steps" --eval-episodes 1 --checkpoint-every "$steps" \
  --save-buffer --run-dir "$dir/run" > "$dir/out.log" 2>&1 || { cat "$dir/out.log"; exit 1; }
start=$(date +%s.%N)
"$bin" --resume "$dir/run" --total-steps $((steps + 1)) > "$dir/resume.log" 2>&1 ||
  { cat "$dir/resume.log"; exit 1; }
end=$(date +%s.%N)
python3 - "$dir/run/perf.csv" "$start" "$end" "$steps" "$(nproc)" <<'PY'
import sys
path, start, end, steps, cores = sys.argv[1], float(sys.argv[2]), float(sys.argv[3]), int(sys.argv[4]), sys.argv[5]
rows = [l.strip().split(",") for l in open(path) if ",perf/checkpoint_" in l]
first, second = {}, {}
for step, tag, value in rows:
    if int(step) == steps:
        first.setdefault(tag, float(value))
    elif int(step) == steps + 1:
        second.setdefault(tag, float(value))
print(f"| Hopper-v5, {steps} transitions in the buffer ({cores} cores) | value |")
print("|---|---|")
print(f"| checkpoint size (networks, optimizer states, buffer) | {first['perf/checkpoint_mb']:.1f} MB |")
print(f"| checkpoint save (write, fsync, swap) | {first['perf/checkpoint_seconds']:.2f} s |")
print(f"| resume: a whole `--resume` process for one more step (start, load, one update, one evaluation episode, its own checkpoint save) | {end - start:.2f} s |")
print(f"| of which that final checkpoint save | {second.get('perf/checkpoint_seconds', float('nan')):.2f} s |")
PY
