"""Random-policy statistics of a MinAtar game from the `minatar` package (the reference for
rac's Rust games): episodes with uniformly random actions over the full (v0) or minimal (v1)
action set, under the package's Environment (sticky actions 0.1, difficulty ramping).

Prints one JSON object: mean and standard error of the return and of the length.
"""
import argparse
import json
import logging
import math

logging.disable(logging.WARNING)  # "Cannot import matplotlib": the display is not needed

import numpy as np
from minatar import Environment


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--game", required=True, help="package name, e.g. breakout, space_invaders")
    p.add_argument("--episodes", type=int, default=1000)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--minimal", action="store_true", help="the minimal action set (v1)")
    a = p.parse_args()
    env = Environment(a.game)
    actions = env.minimal_action_set() if a.minimal else list(range(env.num_actions()))
    policy = np.random.RandomState(a.seed + 12345)
    returns, lengths = [], []
    for k in range(a.episodes):
        env.seed(a.seed * 1_000_003 + k)
        env.reset()
        ret, n, done = 0.0, 0, False
        while not done:
            r, done = env.act(actions[policy.randint(len(actions))])
            ret += r
            n += 1
        returns.append(ret)
        lengths.append(n)

    def stats(xs):
        xs = np.asarray(xs, dtype=float)
        return float(xs.mean()), float(xs.std(ddof=1) / math.sqrt(len(xs)))

    (mr, sr), (ml, sl) = stats(returns), stats(lengths)
    print(json.dumps({"mean_return": mr, "se_return": sr, "mean_length": ml, "se_length": sl,
                      "episodes": a.episodes}))


if __name__ == "__main__":
    main()
