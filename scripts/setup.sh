#!/usr/bin/env bash
# Installs what rac needs on a fresh Debian machine and is safe to run again:
#  - system packages for the PNG plots (fontconfig, freetype, a font, pkg-config);
#  - a Python venv in .venv with the reference solvers the tests compare against (CVXOPT).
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
echo "setup: done (.venv has $(.venv/bin/python -c 'import cvxopt; print("cvxopt", cvxopt.__version__)'))"
