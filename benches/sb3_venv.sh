# Sourced by the Stable-Baselines3 benches: makes sure .venv-sb3 holds SB3 and PyTorch (ignored by
# git, ~5.5 GB: PyPI's torch wheel is the CUDA build, which runs on the CPU) and sets VENV.
VENV=.venv-sb3
if ! "$VENV/bin/python" -c "import stable_baselines3, torch, gymnasium, mujoco, imageio, packaging" 2>/dev/null; then
  echo "installing stable-baselines3 and torch into $VENV (large download)"
  python3 -m venv "$VENV"
  "$VENV/bin/python" -m pip install -q --disable-pip-version-check \
    stable-baselines3==2.9.2 torch==2.15.0 "gymnasium[mujoco]==1.4.0" mujoco==3.17.0
fi
