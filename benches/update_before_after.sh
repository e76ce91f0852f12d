#!/usr/bin/env bash
# The update bench (benches/update.rs) of the working tree against an earlier commit, in one run:
# both bench binaries are built first (the earlier one in a temporary git worktree that shares
# this target directory, so burn is not rebuilt), then run alternately A B A B (ROUNDS rounds)
# so that a slow period of the machine hits both alike. Prints each run's table of medians.
# Each tree's sources are touched before its build, so that each binary is built from its own
# tree (the next build of the working tree then recompiles the workspace's crates); two
# byte-equal binaries stop the script (exit 2).
#   bash benches/update_before_after.sh BASE_REV        # e.g. 04c406f; ROUNDS=2
# Compare the rows of the same regularizer; the spread table of each run gives its noise.
set -euo pipefail
cd "$(dirname "$0")/.."
BASE=${1:?usage: update_before_after.sh BASE_REV}
ROUNDS=${ROUNDS:-2}
root=$(pwd)
work=$(mktemp -d)
trap 'git -C "$root" worktree remove --force "$work/base" >/dev/null 2>&1 || true; rm -rf "$work"' EXIT
git worktree add --detach "$work/base" "$BASE" >/dev/null
build() { # prints the bench executable built in $1
  # The two trees share one target directory and cargo's fingerprints, which name the sources
  # relative to the package: without the touch, the second build would find the first one's
  # outputs newer than its own (older) sources and hand back the first tree's binary.
  (cd "$1" && find crates benches -name '*.rs' -exec touch {} + &&
    CARGO_TARGET_DIR="$root/target" MUJOCO_DYNAMIC_LINK_DIR="$root/.mujoco/lib" \
    cargo bench -p rac-agent --bench update --profile dev --no-run --message-format json 2>/dev/null) |
    python3 -c 'import json,sys
for l in sys.stdin:
    m = json.loads(l)
    if m.get("reason") == "compiler-artifact" and m.get("executable") and m["target"]["name"] == "update":
        print(m["executable"])' | tail -n 1
}
before=$(build "$work/base")
[ -n "$before" ] || { echo "update_before_after: the build of $BASE failed" >&2; exit 2; }
cp "$before" "$work/update-before"
after=$(build "$root")
[ -n "$after" ] || { echo "update_before_after: the build of the working tree failed" >&2; exit 2; }
cp "$after" "$work/update-after"
if cmp -s "$work/update-before" "$work/update-after"; then
  echo "update_before_after: $BASE and the working tree built the same bench binary; nothing to compare" >&2
  exit 2
fi
for r in $(seq 1 "$ROUNDS"); do
  for side in before after; do
    echo "### round $r: $side ($([ $side = before ] && echo "$BASE" || echo "working tree"))"
    "$work/update-$side" 2>/dev/null
  done
done
