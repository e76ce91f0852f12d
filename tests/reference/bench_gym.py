"""Env-speed bench, Gymnasium side: single-env steps per second of the envs rac registers, as
gym.make(id) builds them, under env.action_space.sample() actions (seeded), resetting whenever
an episode is terminated or truncated. Sampling the action is part of the timed loop. It is the
same loop, step counts, repeats and JSON format as rac's `benches/envs.rs`:

  each env is warmed up (a tenth of the steps), then 20k steps (MuJoCo, MinAtar), 200k steps
  (classic control) or 5k steps (Atari) are timed --repeats times (default 5); --quick takes
  10x fewer steps. Atari (--atari): ale-py's NoFrameskip-v4 and ALE/<Game>-v5 of the paper's four
  games, and for rac's <Game>-dqn stack Gymnasium's AtariPreprocessing + FrameStackObservation(4)
  on NoFrameskip-v4 (SB3's life-loss, FIRE-reset and reward-clipping wrappers are cheap next to
  the emulator and the resize, and are left out).
  JSON: [{"env", "steps_per_s_median", "steps_per_s_best", "repeats", "steps"}]

usage: .venv/bin/python tests/reference/bench_gym.py [--json PATH] [--repeats N] [--quick]
(scripts/bench_envs.sh runs both benches and prints the comparison)
"""

import argparse
import json
import os
import statistics
import time

import gymnasium as gym

SEED = 0
MUJOCO = ["Hopper-v5", "Walker2d-v5", "HalfCheetah-v5", "Ant-v5"]
CLASSIC = ["Pendulum-v1", "CartPole-v1", "MountainCarContinuous-v0"]
# The minatar package's own Gymnasium registration (MinAtar/<Game>-v0: 6 actions, -v1: minimal).
MINATAR = [f"MinAtar/{g}-v{v}" for g in ["Breakout", "Asterix", "Freeway", "Seaquest", "SpaceInvaders"]
           for v in (1, 0)]


ATARI_GAMES = ["Alien", "Boxing", "Breakout", "Seaquest"]
ATARI = [f"{g}{v}" for g in ATARI_GAMES for v in ("NoFrameskip-v4", "-dqn")] + [f"ALE/{g}-v5" for g in ATARI_GAMES]


def make(env_id):
    if env_id.endswith("-dqn"):
        game = env_id[: -len("-dqn")]
        env = gym.wrappers.AtariPreprocessing(gym.make(f"{game}NoFrameskip-v4"))
        return gym.wrappers.FrameStackObservation(env, 4)
    return gym.make(env_id)


def bench_env(env_id, steps, repeats):
    env = make(env_id)
    env.reset(seed=SEED)
    env.action_space.seed(SEED)

    def timed(n):
        start = time.perf_counter()
        for _ in range(n):
            _, _, terminated, truncated, _ = env.step(env.action_space.sample())
            if terminated or truncated:
                env.reset()
        return n / (time.perf_counter() - start)

    timed(steps // 10)  # warm-up
    rates = [timed(steps) for _ in range(repeats)]
    env.close()
    return {
        "env": env_id,
        "steps_per_s_median": statistics.median(rates),
        "steps_per_s_best": max(rates),
        "repeats": repeats,
        "steps": steps,
    }


def positive_int(text):
    value = int(text)
    if value <= 0:
        raise argparse.ArgumentTypeError(f"expected a positive integer, got {text}")
    return value


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--json", help="write the results to this JSON file")
    parser.add_argument("--repeats", type=positive_int, default=5)
    parser.add_argument("--quick", action="store_true", help="10x fewer steps")
    parser.add_argument("--atari", action="store_true", help="also the Atari envs (ale-py)")
    parser.add_argument("--only", help="only this env id")
    parser.add_argument("--list", action="store_true", help="print the env ids and exit")
    args = parser.parse_args()

    if not args.list:
        print(f"Gymnasium {gym.__version__} env bench: {args.repeats} repeat(s){', quick' if args.quick else ''}")
        print(f"{'env':<26} {'steps':>8} {'median step/s':>14} {'best step/s':>14}")
    results = []
    import logging
    logging.disable(logging.WARNING)  # minatar: "Cannot import matplotlib" (not needed)
    from minatar.gym import register_envs
    register_envs()
    atari = []
    if args.atari:
        import ale_py
        gym.register_envs(ale_py)
        atari = ATARI
    ids = [e for e in MUJOCO + CLASSIC + MINATAR + atari if args.only in (None, e)]
    if args.list:
        print("\n".join(ids))
        return
    for env_id in ids:
        steps = 200_000 if env_id in CLASSIC else 5_000 if env_id in ATARI else 20_000
        r = bench_env(env_id, steps // 10 if args.quick else steps, args.repeats)
        print(f"{r['env']:<26} {r['steps']:>8} {r['steps_per_s_median']:>14.0f} {r['steps_per_s_best']:>14.0f}")
        results.append(r)
    if args.json:
        os.makedirs(os.path.dirname(args.json) or ".", exist_ok=True)
        with open(args.json, "w") as f:
            json.dump(results, f, indent=2)
            f.write("\n")
        print(f"wrote {args.json}")


if __name__ == "__main__":
    main()
