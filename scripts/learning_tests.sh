#!/usr/bin/env bash
# The learning tests alone (real training runs with the committed configs, ~3.5 min on 2 cores);
# `cargo test --workspace` runs them too.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo test -p rac-train --test learning -- --nocapture
