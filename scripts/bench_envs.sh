#!/usr/bin/env bash
# Env-speed comparison, rac vs Gymnasium, on the same machine in the same run: single-env steps
# per second under random actions (benches/envs.rs and tests/reference/bench_gym.py, same loop
# and step counts), env by env in the order rac, Gymnasium, Gymnasium, rac, so that a change of
# the machine's speed during the run (shared cores) hits both sides alike; then a Markdown table
# of each side's mean of its two medians and their ratio (rac / Gymnasium).
# Results: target/bench/{rac,gym}_{a,b}_<n>_<env>.json.
#
# usage: bash scripts/bench_envs.sh [--quick] [--repeats N] [--atari]   (from any directory)
# --atari: also the paper's four Atari games (rac built with `--features atari`, ale-py).
# Needs `bash scripts/setup.sh` first (the .venv with Gymnasium and MuJoCo).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
cd "$root"

pass=()
features=()
gym_extra=()
while [ $# -gt 0 ]; do
  case "$1" in
    --quick) pass+=(--quick); shift ;;
    --atari) features=(--features atari); gym_extra=(--atari); shift ;;
    --repeats)
      [ $# -ge 2 ] || { echo "bench_envs: --repeats needs a number" >&2; exit 2; }
      pass+=(--repeats "$2"); shift 2 ;;
    *) echo "bench_envs: unknown argument '$1' (usage: bench_envs.sh [--quick] [--repeats N] [--atari])" >&2; exit 2 ;;
  esac
done

out="$root/target/bench"
mkdir -p "$out"
rm -f "$out"/rac_[ab]_*.json "$out"/gym_[ab]_*.json
# An absolute --json path: cargo runs the bench in crates/rac-envs.
rac() { cargo bench -q -p rac-envs "${features[@]}" --bench envs -- --only "$1" --json "$2" "${pass[@]}" >/dev/null; }
gym() { .venv/bin/python tests/reference/bench_gym.py --only "$1" --json "$2" "${pass[@]}" "${gym_extra[@]}" >/dev/null 2>&1; }
n=0
for env in $(.venv/bin/python tests/reference/bench_gym.py --list "${gym_extra[@]}" 2>/dev/null); do
  n=$((n + 1))
  tag="$(printf '%02d' "$n")_${env//\//_}"
  rac "$env" "$out/rac_a_$tag.json"; gym "$env" "$out/gym_a_$tag.json"
  gym "$env" "$out/gym_b_$tag.json"; rac "$env" "$out/rac_b_$tag.json"
  echo "bench_envs: $env done" >&2
done

python3 - "$out" <<'EOF'
import glob, json, os, sys

out = sys.argv[1]
rows = {}
for path in sorted(glob.glob(os.path.join(out, "*_[ab]_[0-9][0-9]_*.json")), key=lambda p: os.path.basename(p)[6:]):
    side = os.path.basename(path).split("_")[0]
    for r in json.load(open(path)):
        rows.setdefault(r["env"], {}).setdefault(side, []).append(r["steps_per_s_median"])
mean = lambda v: sum(v) / len(v)
print()
print("| env | rac steps/s | Gymnasium steps/s | ratio |")
print("|---|---:|---:|---:|")
for env, sides in rows.items():
    a, b = mean(sides.get("rac", [0])), mean(sides.get("gym", [0]))
    ratio = f"{a / b:.1f}x" if a and b else "-"
    print(f"| {env} | {a:,.0f} | {b:,.0f} | {ratio} |")
EOF
