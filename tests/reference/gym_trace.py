"""Gymnasium traces for rac's differential env tests.

For each seed: gym.make(ENV), reset(seed), read the initial state and set it again
(env.unwrapped.set_state for MuJoCo, env.unwrapped.state = ... for classic control), then step
with float64 actions, through the wrappers until the first termination and through
env.unwrapped after it (as rac's `envs rollout` does). Writes one JSON list of traces:
  [{"env", "seed", "init_state": {"qpos", "qvel"} | {"state"}, "actions": [...],
    "steps": [{"obs", "reward", "terminated"}]}]
Floats are written with repr, so they round-trip exactly.

usage: gym_trace.py --env Hopper-v5 --seeds 0 1 2 3 4 --steps 300 --out trace.json
"""

import argparse
import warnings
import json

import gymnasium as gym
import numpy as np

MUJOCO = {"Hopper-v5", "Walker2d-v5", "HalfCheetah-v5", "Ant-v5"}


def action_for(env_id, space, rng, seed, obs):
    """A float64 action (an int for CartPole). Box actions are drawn 10% beyond the bounds to
    exercise the envs' own clipping (MuJoCo's ctrl clamp, Pendulum's torque clip); for odd seeds
    MountainCarContinuous follows an energy-pumping policy so that it reaches the goal."""
    if env_id == "CartPole-v1":
        return int(rng.integers(0, 2))
    if env_id == "MountainCarContinuous-v0" and seed % 2 == 1:
        return [1.0 if obs[1] >= 0 else -1.0]
    low = space.low.astype(np.float64)
    high = space.high.astype(np.float64)
    mid, half = (high + low) / 2, (high - low) / 2
    return [float(x) for x in mid + 1.1 * half * rng.uniform(-1.0, 1.0, size=low.shape)]


def trace(env_id, seed, steps):
    env = gym.make(env_id)
    obs, _ = env.reset(seed=seed)
    base = env.unwrapped
    if env_id in MUJOCO:
        qpos, qvel = base.data.qpos.copy(), base.data.qvel.copy()
        base.set_state(qpos, qvel)
        init = {"qpos": [float(x) for x in qpos], "qvel": [float(x) for x in qvel]}
    else:
        state = np.array(base.state, dtype=np.float64)
        base.state = state.copy()
        init = {"state": [float(x) for x in state]}
    rng = np.random.default_rng(10_000 + seed)
    actions, out = [], []
    target, terminated_once = env, False
    for _ in range(steps):
        a = action_for(env_id, env.action_space, rng, seed, obs)
        step_a = a if isinstance(a, int) else np.array(a, dtype=np.float64)
        obs, reward, terminated, truncated, _ = target.step(step_a)
        actions.append(a)
        out.append({"obs": [float(x) for x in np.asarray(obs).ravel()], "reward": float(reward), "terminated": bool(terminated)})
        if terminated and not terminated_once:
            terminated_once, target = True, base
    env.close()
    return {"env": env_id, "seed": seed, "init_state": init, "actions": actions, "steps": out}


def main():
    # CartPole warns when stepped past a termination; the traces do that on purpose.
    warnings.filterwarnings("ignore", message=".*already returned terminated = True.*")
    p = argparse.ArgumentParser()
    p.add_argument("--env", required=True)
    p.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2, 3, 4])
    p.add_argument("--steps", type=int, default=300)
    p.add_argument("--out", required=True)
    args = p.parse_args()
    traces = [trace(args.env, s, args.steps) for s in args.seeds]
    with open(args.out, "w") as f:
        json.dump(traces, f)


if __name__ == "__main__":
    main()
