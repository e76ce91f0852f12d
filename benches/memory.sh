#!/usr/bin/env bash
# Peak memory of a Hopper-v5 run with a full-size replay buffer (1e6 transitions), against the
# bound peak RSS <= 1.2 x the buffer's raw bytes + 300 MB. The buffer's storage is written
# when it is allocated (all resident from step 0), so a short run shows the peak of a long one:
# 1000 random steps, learning until the first evaluation at step 3000 (2000 updates), then
# --stop-return ends the run (a checkpoint is written, as at the end of every run).
# Needs `bash scripts/setup.sh` first.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build -p rac-train
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
/usr/bin/time -v target/debug/rac-train --env Hopper --reg shannon --lambda 0.2 \
  --total-steps 1000000 --buffer-size 1000000 --learning-starts 1000 \
  --eval-every 3000 --eval-episodes 1 --stop-return -1e9 --run-dir "$dir/run" \
  > "$dir/out.log" 2> "$dir/time.log" || { cat "$dir/out.log" "$dir/time.log"; exit 1; }
grep -m1 "replay buffer" "$dir/time.log" || true
rss_kb=$(awk -F: '/Maximum resident set size/ {gsub(/ /, "", $2); print $2}' "$dir/time.log")
python3 - "$rss_kb" <<'PY'
import sys
rss = int(sys.argv[1]) * 1024 / 1e6
raw = 1_000_000 * 4 * (2 * 11 + 3 + 2) / 1e6
bound = 1.2 * raw + 300
print(f"peak RSS {rss:.1f} MB; buffer raw bytes {raw:.1f} MB; bound 1.2 x raw + 300 = {bound:.1f} MB: "
      + ("within" if rss <= bound else "ABOVE") + " the bound")
PY
