"""ale-py traces for rac's Atari differential test (crates/rac-envs/tests/atari.rs).

Drives ale-py 0.12's AtariEnv through Gymnasium: `gym.make("<Game>NoFrameskip-v4")` (raw) or
Gymnasium's AtariPreprocessing on it with noop_max=0 (`--preprocess`; rac draws its no-op
count from another generator, so the count is taken out of the comparison). reset(seed), then
actions drawn from numpy's default_rng(seed + 1000) over the action space; on the end of an
episode reset() without a seed (the ALE stream goes on) and keep going.
Each step records reward, terminated, truncated, lives, and the observation as two checksums
(sum of the bytes, and sum of byte_i * (i % 65521 + 1)); the raw env also records the RAM (hex),
and every 50th step the whole observation (hex).

usage: ale_trace.py --game Breakout --seeds 0 1 --steps 2000 [--preprocess] --out trace.json
"""

import argparse
import json

import ale_py
import gymnasium as gym
import numpy as np

gym.register_envs(ale_py)


def checksums(obs):
    flat = np.asarray(obs, dtype=np.int64).ravel()
    weights = np.arange(flat.size, dtype=np.int64) % 65521 + 1
    return [int(flat.sum()), int((flat * weights).sum())]


def trace(game, seed, steps, preprocess):
    env = gym.make(f"{game}NoFrameskip-v4")
    if preprocess:
        env = gym.wrappers.AtariPreprocessing(env, noop_max=0)
    ale = env.unwrapped.ale
    rng = np.random.default_rng(seed + 1000)
    obs, info = env.reset(seed=seed)
    out = {"game": game, "seed": seed, "preprocess": preprocess,
           "reset": {"checksums": checksums(obs), "lives": info["lives"], "ram": ale.getRAM().tobytes().hex()},
           "actions": [], "steps": []}
    for t in range(steps):
        a = int(rng.integers(0, env.action_space.n))
        obs, reward, terminated, truncated, info = env.step(a)
        rec = {"reward": float(reward), "terminated": bool(terminated), "truncated": bool(truncated),
               "lives": int(info["lives"]), "checksums": checksums(obs)}
        if not preprocess:
            rec["ram"] = ale.getRAM().tobytes().hex()
        if t % 50 == 0:
            rec["obs"] = np.asarray(obs, dtype=np.uint8).tobytes().hex()
        out["actions"].append(a)
        out["steps"].append(rec)
        if terminated or truncated:
            env.reset()
    return out


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--game", required=True)
    p.add_argument("--seeds", type=int, nargs="+", default=[0])
    p.add_argument("--steps", type=int, default=2000)
    p.add_argument("--preprocess", action="store_true")
    p.add_argument("--out", required=True)
    args = p.parse_args()
    traces = [trace(args.game, s, args.steps, args.preprocess) for s in args.seeds]
    with open(args.out, "w") as f:
        json.dump(traces, f)


if __name__ == "__main__":
    main()
