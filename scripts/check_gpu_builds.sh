#!/usr/bin/env bash
# Keeps the GPU backends compiling where CI (CPU only, 45 minutes) does not build them:
# `cargo check` of rac-train with the cuda and wgpu features and of rac-agent's benches with
# cuda (`RAC_BENCH_DEVICE=cuda`, benches/gpu.sh's last row). No GPU is needed to check; ~17 min
# cold on 2 cores (burn-cuda and cubecl), seconds when nothing changed.
#   bash scripts/check_gpu_builds.sh
set -euo pipefail
cd "$(dirname "$0")/.."
[ -e .mujoco/lib/libmujoco.so ] || bash scripts/setup.sh
cargo check -p rac-train --features cuda,wgpu,atari
cargo check -p rac-agent --benches --features cuda
echo "check_gpu_builds: rac-train with cuda and wgpu, and rac-agent's benches with cuda, compile"
