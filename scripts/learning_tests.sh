#!/usr/bin/env bash
# The learning tests (real training runs, minutes each on 2 cores), kept out of `cargo test`.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo test -p rac-train --test learning -- --ignored --test-threads 1
