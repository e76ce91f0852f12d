"""How the reference discrete SAC's CartPole episodes end (docs/results.md, "The discrete agent
on CartPole"): trains benches/ref_sac_discrete.py's learner with configs/cartpole.toml's old
settings (Adam 1e-4, lambda 0.05, 64-64, batch 256, 1000 random steps, Polyak 0.005) for 20k
steps, seed 0, and every 5000 steps plays 5 greedy episodes (seeds 1000000-1000004), printing
each episode's length and its final state (cart position x, velocity, pole angle, angular
velocity). |x| > 2.4 is the cart leaving the track, |theta| > 0.21 the pole falling.

    .venv-sb3/bin/python scripts/cartpole_failures.py [--lr 1e-4] [--steps 20000]
"""
import argparse
import os
import sys

import numpy as np
import torch

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "benches"))
import ref_sac_discrete as R  # noqa: E402


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--lr", default="1e-4")
    p.add_argument("--steps", type=int, default=20_000)
    p.add_argument("--seed", type=int, default=0)
    own = p.parse_args()
    sys.argv = ["ref_sac_discrete", "--lr", own.lr, "--total-steps", str(own.steps)]
    a = R.parse_args()
    torch.manual_seed(own.seed)
    rng = np.random.default_rng(own.seed)
    env = R.make_env("CartPole")
    learner = R.Learner(a, env.obs_shape, env.n_actions)
    buffer = R.Replay(a.total_steps, env.obs_shape, rng)
    obs = env.reset(seed=own.seed)
    for t in range(1, a.total_steps + 1):
        next_obs, _, terminated, truncated = R.collect(env, learner, buffer, obs, t, a, rng)
        obs = env.reset() if (terminated or truncated) else next_obs
        if t > a.learning_starts:
            learner.update(buffer.sample(a.batch_size))
        if t % 5000 == 0:
            probe = R.make_env("CartPole")
            for k in range(5):
                o, n = probe.reset(seed=1_000_000 + k), 0
                while True:
                    o, _, terminated, truncated = probe.step(learner.act(o, rng, greedy=True))
                    n += 1
                    if terminated or truncated:
                        break
                print(f"step {t} episode {k}: {n} steps, final x {o[0]:.2f} xdot {o[1]:.2f} "
                      f"theta {o[2]:.3f} thetadot {o[3]:.2f}", flush=True)


if __name__ == "__main__":
    main()
