#!/usr/bin/env bash
# The learning tests alone (real training runs with the committed configs, ~5 min on 2 cores;
# `cargo test --workspace` runs them too), then the ignored one: CartPole solved on at least 4
# of 5 seeds by each of shannon, tsallis and cos (~15 min).
set -euo pipefail
cd "$(dirname "$0")/.."
cargo test -p rac-train --test learning -- --nocapture
cargo test -p rac-train --test learning -- --ignored --nocapture
