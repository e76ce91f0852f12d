#!/usr/bin/env bash
# Runs rac's wgpu path for real on a machine without a GPU: Mesa's lavapipe (llvmpipe, a Vulkan
# driver on the CPU) is the wgpu adapter. This checks that `--device wgpu` runs the same code as
# flex and gets the same numbers; it measures nothing about GPU speed (llvmpipe is a CPU).
#  1. installs lavapipe if no Vulkan driver is there (Debian's mesa-vulkan-drivers; needs root);
#  2. `cargo test -p rac-agent --features wgpu --test wgpu_same_as_flex`: a continuous and a
#     discrete learner on flex and on wgpu from the same weights, 20 updates each on the same
#     minibatches and noise, host and device optimizer: losses, Q values and greedy actions
#     within 1e-4;
#  3. short runs with `rac-train --device wgpu` (Pendulum with the optimizer on the host and on
#     the device and with `--replay device`, CartPole's discrete learner): each must finish with
#     finite evaluations.
# The wgpu build is its own (burn with the wgpu feature): 29.5 min cold on 2 cores (beside a
# training run), so this is not part of CI.
#   bash scripts/check_wgpu_cpu.sh
set -euo pipefail
cd "$(dirname "$0")/.."
[ -e .mujoco/lib/libmujoco.so ] || bash scripts/setup.sh
if ! ls /usr/share/vulkan/icd.d/lvp_icd.*.json >/dev/null 2>&1; then
  echo "check_wgpu_cpu: installing Mesa's lavapipe (mesa-vulkan-drivers)" >&2
  apt-get install -y -q mesa-vulkan-drivers libvulkan1 >/dev/null
fi
export MUJOCO_DYNAMIC_LINK_DIR="$PWD/.mujoco/lib"
cargo test -p rac-agent --features wgpu --test wgpu_same_as_flex
cargo build -p rac-train --features wgpu
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
# name | flags: Pendulum with the optimizer on the host and on the device, with the replay
# buffer's copy on the device, and the discrete learner on CartPole.
runs=(
  "pendulum-host|--env Pendulum --optimizer host"
  "pendulum-device|--env Pendulum --optimizer device"
  "pendulum-replay-device|--env Pendulum --replay device"
  "cartpole|--env CartPole"
)
for r in "${runs[@]}"; do
  name=${r%%|*}
  read -ra flags <<< "${r#*|}"
  target/debug/rac-train "${flags[@]}" --reg tsallis --lambda 0.1 --device wgpu \
    --total-steps 1500 --learning-starts 500 --eval-every 500 --eval-episodes 2 \
    --run-dir "$dir/$name" > "$dir/$name.log" 2>&1 || { tail -3 "$dir/$name.log" >&2; exit 1; }
  python3 - "$dir/$name/eval.csv" "$name" <<'EOF'
import csv, math, sys
rows = list(csv.DictReader(open(sys.argv[1])))
returns = [float(r["mean_return"]) for r in rows]
assert len(returns) == 3 and all(math.isfinite(x) for x in returns), returns
print(f"check_wgpu_cpu: {sys.argv[2]} on wgpu: eval returns {returns}")
EOF
done
echo "check_wgpu_cpu: the wgpu path runs and matches flex (lavapipe: $(ls /usr/share/vulkan/icd.d/lvp_icd.*.json))"
