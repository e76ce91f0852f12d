"""Checks that benches/ref_sac_discrete.py's batched evaluation (the episodes side by side) plays
the same episodes as one after another: the same actions, lengths and returns, on CartPole and
three MinAtar games, SAC and DQN, two random networks each (weights scaled up so that the greedy
policies vary; episodes capped at 2000 steps here). Prints one line per case; any DIFFERENT is a
failure (exit 1).

    .venv-sb3/bin/python benches/ref_batched_eval_check.py
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import torch  # noqa: E402

import ref_sac_discrete as R  # noqa: E402


class Recorded:
    """An env that records its episode's length and actions."""

    def __init__(self, env):
        self.env, self.steps, self.actions = env, 0, []

    def reset(self, seed=None):
        self.steps = 0
        return self.env.reset(seed=seed)

    def step(self, action):
        self.steps += 1
        self.actions.append(int(action))
        return self.env.step(action)


def one_after_another(learner, env, episodes, seed):
    """The evaluation as it was: episode k reset with seed + k, played to its end or the cap."""
    out = []
    for k in range(episodes):
        obs, ret, first = env.reset(seed=seed + k), 0.0, len(env.actions)
        for _ in range(R.EVAL_MAX_STEPS):
            obs, reward, terminated, truncated = env.step(learner.act(obs, None, greedy=True))
            ret += reward
            if terminated or truncated:
                break
        out.append((ret, env.steps, tuple(env.actions[first:])))
    return out


def main():
    R.EVAL_MAX_STEPS = 2000
    failed = False
    for env_name in ("CartPole", "MinAtar/Breakout", "MinAtar/Seaquest", "MinAtar/SpaceInvaders"):
        for algo in ("sac", "dqn"):
            for seed in (1, 2):
                torch.manual_seed(seed)
                hidden = "128" if env_name.startswith("MinAtar") else "64,64"
                sys.argv = ["check", "--env", env_name, "--hidden", hidden, "--algo", algo]
                a = R.parse_args()
                env = R.make_env(env_name)
                learner = (R.Learner if algo == "sac" else R.DqnLearner)(a, env.obs_shape,
                                                                          env.n_actions)
                with torch.no_grad():
                    for p in (learner.actor if algo == "sac" else learner.q).parameters():
                        p.mul_(8.0)
                before = one_after_another(learner, Recorded(R.make_env(env_name)), 10, 1_000_000)
                envs = [Recorded(R.make_env(env_name)) for _ in range(10)]
                returns = R.evaluate(learner, envs, 1_000_000)
                now = [(r, e.steps, tuple(e.actions)) for r, e in zip(returns, envs)]
                same = before == now
                failed |= not same
                print(env_name, algo, f"seed {seed}:", "equal" if same else "DIFFERENT",
                      "returns", [r for r, _, _ in before], "lengths", [n for _, n, _ in before])
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main()
