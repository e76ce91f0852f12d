#!/usr/bin/env bash
# Env-speed comparison, rac vs Gymnasium, on the same machine in the same run: single-env steps
# per second under random actions for every registered env (benches/envs.rs, then
# tests/reference/bench_gym.py, same loop and step counts), then a Markdown table of the medians
# and their ratio (rac / Gymnasium). Results: target/bench/{rac_envs,gym_envs}.json.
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
# An absolute path: cargo runs the bench in crates/rac-envs.
cargo bench -p rac-envs "${features[@]}" --bench envs -- --json "$out/rac_envs.json" "${pass[@]}"
.venv/bin/python tests/reference/bench_gym.py --json "$out/gym_envs.json" "${pass[@]}" "${gym_extra[@]}"

python3 - "$out/rac_envs.json" "$out/gym_envs.json" <<'EOF'
import json, sys

rac, gym = ({r["env"]: r for r in json.load(open(p))} for p in sys.argv[1:3])
fmt = lambda r: f"{r['steps_per_s_median']:,.0f}" if r else "-"
print()
print("| env | rac steps/s (median) | Gymnasium steps/s (median) | ratio |")
print("|---|---:|---:|---:|")
for env in list(rac) + [e for e in gym if e not in rac]:
    a, b = rac.get(env), gym.get(env)
    ratio = f"{a['steps_per_s_median'] / b['steps_per_s_median']:.1f}x" if a and b else "-"
    print(f"| {env} | {fmt(a)} | {fmt(b)} | {ratio} |")
EOF
