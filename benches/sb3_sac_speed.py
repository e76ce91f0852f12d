"""Stable-Baselines3 SAC on Gymnasium's Hopper-v5 with rac's Hopper settings, timed.

The reference side of benches/compare_sb3.sh: SAC with net_arch 256-256, Adam 3e-4, batch 256,
buffer 1e6, gamma 0.99, tau 0.005, one gradient step per env step, a fixed entropy coefficient
(rac's `--reg shannon --lambda 0.2` is SAC with alpha = 0.2), `learning_starts` uniform random
steps, no evaluation. Prints one JSON line: the env steps per second of the learning phase (from
the step after the warm-up to the end), which is what rac's side reports too.
"""

import argparse
import json
import time

import gymnasium as gym
import torch
from stable_baselines3 import SAC
from stable_baselines3.common.callbacks import BaseCallback


class Clock(BaseCallback):
    """Wall time at the first step after the warm-up and at the end."""

    def __init__(self, learning_starts):
        super().__init__()
        self.learning_starts = learning_starts
        self.t0 = None
        self.t1 = None

    def _on_step(self):
        if self.num_timesteps == self.learning_starts:
            self.t0 = time.perf_counter()
        return True

    def _on_training_end(self):
        self.t1 = time.perf_counter()


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--steps", type=int, required=True, help="learning steps after the warm-up")
    p.add_argument("--learning-starts", type=int, default=5000)
    p.add_argument("--seed", type=int, default=0)
    a = p.parse_args()
    env = gym.make("Hopper-v5")
    model = SAC(
        "MlpPolicy",
        env,
        learning_rate=3e-4,
        buffer_size=1_000_000,
        learning_starts=a.learning_starts,
        batch_size=256,
        tau=0.005,
        gamma=0.99,
        train_freq=1,
        gradient_steps=1,
        ent_coef=0.2,
        policy_kwargs={"net_arch": [256, 256]},
        seed=a.seed,
        device="cpu",
        verbose=0,
    )
    clock = Clock(a.learning_starts)
    model.learn(total_timesteps=a.learning_starts + a.steps, callback=clock)
    elapsed = clock.t1 - clock.t0
    print(
        json.dumps(
            {
                "impl": "sb3",
                "steps": a.steps,
                "seconds": elapsed,
                "steps_per_s": a.steps / elapsed,
                "torch": torch.__version__,
                "threads": torch.get_num_threads(),
            }
        )
    )


if __name__ == "__main__":
    main()
