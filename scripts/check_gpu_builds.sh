#!/usr/bin/env bash
# Keeps the GPU backends compiling where CI (CPU only, 45 minutes) does not build them:
# `cargo check` of rac-train with the cuda and wgpu features and of rac-agent's benches with
# cuda (`RAC_BENCH_DEVICE=cuda`, benches/gpu.sh's last row). No GPU is needed to check; ~17 min
# cold on 2 cores (burn-cuda and cubecl), seconds when nothing changed. A check does not link:
# linking cuda needs LLVM 23, which tracel-llvm-bundler's build script downloads from GitHub
# (docs/benchmarks.md#gpu). The check sets DOCS_RS, which makes that build script (and
# mujoco-rs's) skip its native work, so it also runs where GitHub cannot be reached; there
# `cargo build --features cuda` fails.
#   bash scripts/check_gpu_builds.sh
set -euo pipefail
cd "$(dirname "$0")/.."
[ -e .mujoco/lib/libmujoco.so ] || bash scripts/setup.sh
DOCS_RS=1 cargo check -p rac-train --features cuda,wgpu,atari
DOCS_RS=1 cargo check -p rac-agent --benches --features cuda
echo "check_gpu_builds: rac-train with cuda and wgpu, and rac-agent's benches with cuda, compile"
