#!/usr/bin/env bash
# The paper's MuJoCo grid (configs/sweep-paper-mujoco.toml), one population of 4 (one env's four
# regularizers) at a time, niced: HalfCheetah at lambda 0.1 and 0.01 first, then the slice order
# the study wants (lambda 0.1, then 0.01, then 1; seeds 0-4; Hopper, Walker2d, HalfCheetah, Ant). It trains into runs/paper-mujoco-100k
# (ignored), skips what is finished and resumes what was cut (bit for bit), and after each
# population copies the finished runs into results/paper-mujoco-100k in their committed form
# and updates the study's entry in results/index.toml, re-plots the study, regenerates the
# tables of docs/results.md and README.md, and commits those paths alone (`git commit --
# PATHS`, so nothing else staged goes with it; GRID_COMMIT=0 leaves the commit to you), so that
# no finished population is lost when a session ends. After the grid, the 1M calibration
# (configs/sweep-calibration-1m.toml), committed the same way.
#   nohup bash scripts/paper_grid.sh > runs/paper-grid.log 2>&1 &
# RAC_TRAIN names the binary (default target/debug/rac-train; copy it elsewhere first if you
# rebuild while the grid runs). Its numerics must be the grid's (results/index.toml).
set -uo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
cd "$root"
bin=${RAC_TRAIN:-$root/target/debug/rac-train}
[ -x "$bin" ] || { echo "paper_grid.sh: no $bin: cargo build -p rac-train first" >&2; exit 2; }
cfg=runs/paper-mujoco-100k.toml
mkdir -p runs
sed 's|^out = "results/paper-mujoco-100k"|out = "runs/paper-mujoco-100k"|; s|^base = "hopper.toml"|base = "'"$root"'/configs/hopper.toml"|' \
  configs/sweep-paper-mujoco.toml > "$cfg"
envs=(Hopper Walker2d HalfCheetah Ant)
commit_population() {
  local paths=(results/paper-mujoco-100k results/index.toml docs/results.md README.md)
  [ "${GRID_COMMIT:-1}" = 1 ] || return 0
  git add -- "${paths[@]}"
  git diff --cached --quiet -- "${paths[@]}" && return 0
  for _ in 1 2 3 4 5; do
    git commit -q -m "results: paper-mujoco-100k, $1 lambda $2 seed $3 of the four regularizers (scripts/paper_grid.sh); summaries, claims and tables regenerated" -- "${paths[@]}" && return 0
    sleep 5  # another git command holds the index
  done
  echo "paper_grid.sh: could not commit the $1 population; commit it by hand" >&2
}
# The populations in order, "lambda seed group". HalfCheetah's lambda 0.1 and 0.01 cells (group
# 2) come first: they re-make the HalfCheetah study with one numerics (results/
# study-halfcheetah-100k, whose older runs mixed binaries). Then the slices in order.
order=()
for lam in 0.1 0.01; do
  for seed in 0 1 2 3 4; do order+=("$lam $seed 2"); done
done
for lam in 0.1 0.01 1.0; do
  for seed in 0 1 2 3 4; do
    for idx in 0 1 2 3; do
      [ "$idx" = 2 ] && [ "$lam" != 1.0 ] && continue
      order+=("$lam $seed $idx")
    done
  done
done
for cell in "${order[@]}"; do
  read -r lam seed idx <<< "$cell"
  echo "$(date -u +%FT%T) lambda=$lam seed=$seed group=$idx"
  nice -n 19 "$bin" sweep --config "$cfg" --set "lambda=[$lam]" --set "seed=[$seed]" \
    --population 4 --index "$idx" || exit $?
  python3 scripts/commit_results.py --collect runs/paper-mujoco-100k results/paper-mujoco-100k
  RAC_TRAIN="$bin" python3 scripts/replot_results.py paper-mujoco-100k
  python3 scripts/results_doc.py docs/results.md README.md
  commit_population "${envs[$idx]}" "$lam" "$seed"
done

# Then issue 39's calibration (configs/sweep-calibration-1m.toml): shannon at 1M steps on
# Hopper and HalfCheetah, seeds 0-1, one population of 4 into runs/calibration-1m, committed
# as results/calibration-1m with its index entry (appended once from
# scripts/calibration-index.toml, its facts filled in by commit_results.py) and docs/results.md's
# calibration table.
cal=runs/calibration-1m.toml
sed 's|^out = "results/calibration-1m"|out = "runs/calibration-1m"|; s|^base = "hopper.toml"|base = "'"$root"'/configs/hopper.toml"|' \
  configs/sweep-calibration-1m.toml > "$cal"
echo "$(date -u +%FT%T) calibration-1m"
nice -n 19 "$bin" sweep --config "$cal" --population 4 || exit $?
grep -q '^dir = "calibration-1m"$' results/index.toml || cat scripts/calibration-index.toml >> results/index.toml
python3 scripts/commit_results.py --collect runs/calibration-1m results/calibration-1m
RAC_TRAIN="$bin" python3 scripts/replot_results.py calibration-1m
python3 scripts/results_doc.py docs/results.md README.md
if [ "${GRID_COMMIT:-1}" = 1 ]; then
  paths=(results/calibration-1m results/index.toml docs/results.md README.md)
  git add -- "${paths[@]}"
  git diff --cached --quiet -- "${paths[@]}" \
    || git commit -q -m "results: calibration-1m, rac's SAC at 1M steps on Hopper and HalfCheetah, 2 seeds (scripts/paper_grid.sh); index entry and docs/results.md table" -- "${paths[@]}"
fi
