#!/usr/bin/env bash
# Installs what rac needs on a fresh Debian machine and is safe to run again:
#  - system packages for the PNG plots (fontconfig, freetype, a font, pkg-config);
#  - a Python venv in .venv with the references the tests compare against (CVXOPT, Gymnasium);
#  - MuJoCo: the C library from the `mujoco` wheel and Gymnasium's model files, copied into
#    .mujoco/ (ignored by git) where the build (.cargo/config.toml) and the binaries (rpath) find it;
#  - Atari (cargo feature `atari`): cmake (ale-sys builds ALE 0.6 with it) and the ROMs of the
#    `ale-py` wheel, copied into .ale/roms (ignored by git);
#  - cargo-deny (cargo install), which the supply-chain test runs against deny.toml.
# Nothing third-party is committed: everything comes from Debian's packages and PyPI.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
cd "$root"

missing=()
command -v pkg-config >/dev/null 2>&1 || missing+=(pkg-config)
dpkg -s libfontconfig1-dev >/dev/null 2>&1 || missing+=(libfontconfig1-dev)
dpkg -s libfreetype-dev >/dev/null 2>&1 || missing+=(libfreetype-dev)
dpkg -s fonts-dejavu-core >/dev/null 2>&1 || missing+=(fonts-dejavu-core)
command -v python3 >/dev/null 2>&1 || missing+=(python3 python3-venv)
command -v cmake >/dev/null 2>&1 || missing+=(cmake)
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  SUDO=""
  [ "$(id -u)" -eq 0 ] || SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq "${missing[@]}"
fi

if [ ! -x .venv/bin/python ]; then
  echo "setup: creating the Python venv in .venv"
  python3 -m venv .venv
fi
.venv/bin/python -m pip install -q --disable-pip-version-check -r tests/reference/requirements.txt
# The MinAtar reference (its rules; tests compare random-policy statistics). --no-deps: the games
# need only NumPy; matplotlib/seaborn/pandas/scipy are for its display and are imported optionally.
.venv/bin/python -m pip install -q --disable-pip-version-check --no-deps minatar==1.0.15

# MuJoCo for rac-envs: copy (not link) the library so that the binaries' rpath does not depend on
# the venv, and give it the unversioned name mujoco-rs's build script looks for.
site="$(.venv/bin/python -c 'import sysconfig; print(sysconfig.get_paths()["purelib"])')"
mkdir -p .mujoco/lib .mujoco/assets
cp -f "$site/mujoco/libmujoco.so.3.17.0" .mujoco/lib/
ln -sf libmujoco.so.3.17.0 .mujoco/lib/libmujoco.so
for xml in hopper.xml walker2d_v5.xml half_cheetah.xml ant.xml; do
  cp -f "$site/gymnasium/envs/mujoco/assets/$xml" .mujoco/assets/
done
# cargo-deny, the supply-chain check of deny.toml (crates/rac-train/tests/supply_chain.rs):
# built from crates.io once (about 5 min on 2 cores), pinned.
deny_version=0.22.3
if [ "$(cargo deny --version 2>/dev/null)" != "cargo-deny $deny_version" ]; then
  echo "setup: installing cargo-deny $deny_version (cargo install, once)"
  cargo install --locked --quiet cargo-deny --version "$deny_version"
fi
# cargo deny runs offline in that test, and its `cargo metadata` reads every crate of
# Cargo.lock, those of other platforms too (wasip2, android_system_properties, ...), which a
# build on this platform never downloads: fetch them all once.
cargo fetch --locked --quiet
# The Atari ROMs (ale-py ships them; ALE 0.6 plays 76 of them, see crates/rac-envs/src/atari/roms.rs).
mkdir -p .ale/roms
cp -f "$site"/ale_py/roms/*.bin .ale/roms/
echo "setup: done (.venv: $(.venv/bin/python -c 'import cvxopt, gymnasium, mujoco; print("cvxopt", cvxopt.__version__, "gymnasium", gymnasium.__version__, "mujoco", mujoco.__version__)'); .mujoco: libmujoco.so.3.17.0 + 4 model files; .ale/roms: $(ls .ale/roms | wc -l) ROMs)"
