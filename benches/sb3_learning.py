"""Stable-Baselines3's SAC trained with rac's settings and rac's evaluation, written as a rac run.

The learning-curve side of the SB3 comparison (benches/sb3_learning.sh runs the seeds). One run
of `rac-train --env ENV --reg shannon --lambda L --seed S` is matched setting by setting:

- SAC(MlpPolicy, net_arch [256, 256] for the actor and both critics, ReLU), Adam lr 3e-4
  (eps 1e-8, PyTorch's default), batch 256, gamma 0.99, tau 0.005 every gradient step,
  train_freq 1 and gradient_steps 1, a fixed entropy coefficient ent_coef = L (rac's shannon
  lambda is SAC's alpha), replay capacity min(buffer_size, total_steps) as rac's
  (crates/rac-train/src/train/session/run.rs), log std clamped to [-20, 2] (both).
- Steps 1..learning_starts take uniform random actions; the first gradient step follows env
  step learning_starts + 1 (SB3 and rac count the same way). Time-limit truncations
  bootstrap, terminations do not (both).
- The training env is reset with `seed` first, then unseeded (both).
- Evaluation exactly on rac's schedule: after env step t (and after that step's update) for
  every t % eval_every == 0 and at t == total_steps; eval_episodes greedy episodes
  (`model.predict(obs, deterministic=True)`, i.e. tanh(mean)) on a separate env, episode k
  reset with seed + 1_000_000 + k, at most 27000 steps; mean and population std (ddof 0).

It writes OUT/<env>/sb3-sac-l<lambda>-s<seed>/ (the name a rac sweep gives its runs,
`<reg>-l<lambda>-s<seed>`): config.json (RunConfig's keys that mean something here, with
"reg": "sb3-sac"), eval.csv (`step,mean_return,std_return`), metrics.csv (`step,tag,value`:
rollout/ep_return, rollout/ep_length, train/critic_loss, train/actor_loss, train/lambda,
perf/sps, eval/return), finished.json, train.log and sb3.json (versions and the exact SAC
arguments). Numbers are written as rac writes them (Rust's shortest round-trip formatting).

What cannot be matched (see the header of benches/sb3_learning.sh): the random streams (SB3 uses
NumPy/PyTorch generators, rac ChaCha8 and Burn's), so the same seeds give other initial states,
warm-up actions, minibatches and network weights; SB3's actor step uses the critics after this
update's critic step (rac's uses them from before it, as crates/rac-agent/src/learner/rac.rs says SAC's
reference code does); SB3's squashed log-density adds 1e-6 inside log(1 - tanh(u)^2); SB3's
critic loss is half of rac's (the same Adam step up to eps; metrics.csv's train/critic_loss is
SB3's value times 2, rac's definition).

    .venv-sb3/bin/python benches/sb3_learning.py --env Hopper --lambda 0.1 --seed 0 \
        --total-steps 100000 --out results/sb3-hopper-100k
"""

import argparse
import json
import math
import os
import platform
import sys
import time

# Stated before NumPy and PyTorch start their thread pools.
os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("MKL_NUM_THREADS", "1")

import gymnasium as gym  # noqa: E402
from rac_rundir import (  # noqa: E402
    EVAL_MAX_STEPS,
    EVAL_SEED_OFFSET,
    mean_std,
    prepare_run_dir,
    rust_float,
    toml_float,
    write_finished,
)
import numpy as np  # noqa: E402
import torch  # noqa: E402
from stable_baselines3 import SAC  # noqa: E402
from stable_baselines3.common.callbacks import BaseCallback  # noqa: E402

# rac's short names (crates/rac-envs/src/registry.rs) and the Gymnasium ids they resolve to.
RAC_ENVS = {
    "hopper": "Hopper-v5",
    "walker2d": "Walker2d-v5",
    "halfcheetah": "HalfCheetah-v5",
    "ant": "Ant-v5",
    "pendulum": "Pendulum-v1",
    "mountaincarcontinuous": "MountainCarContinuous-v0",
}
# Files this script writes into a run directory (and removes first with --overwrite).
RUN_FILES = ("config.json", "eval.csv", "metrics.csv", "finished.json", "train.log", "sb3.json")
REG = "sb3-sac"


def gym_id(name):
    """A rac short name (Hopper, case-insensitive) to its Gymnasium id; an id passes through."""
    if "-v" in name:
        return name
    try:
        return RAC_ENVS[name.lower()]
    except KeyError:
        known = ", ".join(f"{k} ({v})" for k, v in RAC_ENVS.items())
        sys.exit(f"sb3_learning: unknown env '{name}': pass a Gymnasium id or one of {known}")


class EpisodeReturns(gym.Wrapper):
    """rac's RecordEpisodeStatistics: the episode's f64 return and length in the last step's
    info (SB3's Monitor rounds the return to 6 decimals)."""

    def reset(self, **kwargs):
        self.ret, self.length = 0.0, 0
        return self.env.reset(**kwargs)

    def step(self, action):
        obs, reward, terminated, truncated, info = self.env.step(action)
        self.ret += float(reward)
        self.length += 1
        if terminated or truncated:
            info = dict(info, rac_episode=(self.ret, self.length))
        return obs, reward, terminated, truncated, info


class Diverged(Exception):
    pass


class RacProtocol(BaseCallback):
    """rac's loop around SB3's: logs as rac logs and evaluates where rac evaluates.

    SB3 calls `on_step` right after env step t, before storing the transition and before the
    update of step t; rac logs the episode there too, but evaluates after the update. The update
    of step t runs between `collect_rollouts` calls, so the rest of step t (train rows, perf/sps,
    evaluation) runs at the start of the next rollout, or at the end of training for the last.
    """

    def __init__(self, a, run_dir, eval_env, log):
        super().__init__()
        self.a = a
        self.run_dir = run_dir
        self.eval_env = eval_env
        self.log = log
        self.metrics = open(os.path.join(run_dir, "metrics.csv"), "w")
        self.metrics.write("step,tag,value\n")
        self.eval_csv = open(os.path.join(run_dir, "eval.csv"), "w")
        self.eval_csv.write("step,mean_return,std_return\n")
        self.eval_csv.flush()
        self.done_step = 0
        self.start = None
        self.learn_start = None  # (time, eval seconds so far) after step learning_starts
        self.eval_seconds = 0.0

    def scalar(self, tag, step, value):
        self.metrics.write(f"{step},{tag},{rust_float(value)}\n")

    def _on_training_start(self):
        self.start = time.perf_counter()

    def _on_step(self):
        t = self.num_timesteps
        for info in self.locals["infos"]:
            if "rac_episode" in info:
                ret, length = info["rac_episode"]
                self.scalar("rollout/ep_return", t, ret)
                self.scalar("rollout/ep_length", t, length)
        return True

    def _on_rollout_start(self):
        if self.num_timesteps > self.done_step:
            self.after_update(self.num_timesteps)

    def _on_training_end(self):
        if self.num_timesteps > self.done_step:
            self.after_update(self.num_timesteps)

    def after_update(self, t):
        a = self.a
        self.done_step = t
        # The protocol's premise: SB3 has made exactly rac's number of updates by step t.
        updates = self.model._n_updates
        assert updates == max(0, t - a.learning_starts), f"step {t}: {updates} updates"
        if t > a.learning_starts:
            values = self.model.logger.name_to_value
            critic = 2.0 * float(values["train/critic_loss"])  # rac's sum of the two MSEs
            actor = float(values["train/actor_loss"])
            if not (math.isfinite(critic) and math.isfinite(actor)):
                self.diverge(t)
        if t > a.learning_starts and t % 1000 == 0:
            self.scalar("train/critic_loss", t, critic)
            self.scalar("train/actor_loss", t, actor)
            self.scalar("train/lambda", t, a.lam)  # SB3 uses it as float32, as rac does
        elapsed = time.perf_counter() - self.start
        sps = t / elapsed
        if t % 1000 == 0:
            self.scalar("perf/sps", t, sps)
        if t == a.learning_starts:
            self.learn_start = (time.perf_counter(), self.eval_seconds)
        if t % a.eval_every == 0 or t == a.total_steps:
            e0 = time.perf_counter()
            returns = evaluate(self.model, self.eval_env, a.eval_episodes, a.seed + EVAL_SEED_OFFSET)
            self.eval_seconds += time.perf_counter() - e0
            mean, std = mean_std(returns)
            if not math.isfinite(mean):
                self.diverge(t)
            self.eval_csv.write(f"{t},{rust_float(mean)},{rust_float(std)}\n")
            self.eval_csv.flush()
            self.scalar("eval/return", t, mean)
            self.metrics.flush()
            self.log(
                f"step {t:>8}: eval return {mean:10.2f} +- {std:8.2f}  ({sps:.0f} steps/s, "
                f"{self.model.replay_buffer.size()} transitions stored)"
            )

    def diverge(self, t):
        """rac stops a run whose loss is not finite and records the last good step."""
        self.metrics.flush()
        write_finished(self.run_dir, t - 1, "non_finite")
        raise Diverged(f"step {t}: a loss or the evaluation return is not finite; stopped "
                       f"(finished.json: non_finite after step {t - 1})")

    def close(self):
        self.metrics.close()
        self.eval_csv.close()


def evaluate(model, env, episodes, seed):
    """rac's `evaluate`: episode k resets with seed + k; greedy actions; raw return."""
    returns = []
    for k in range(episodes):
        obs, _ = env.reset(seed=seed + k)
        ret = 0.0
        for _ in range(EVAL_MAX_STEPS):
            action, _ = model.predict(obs, deterministic=True)
            obs, reward, terminated, truncated, _ = env.step(action)
            ret += float(reward)
            if terminated or truncated:
                break
        returns.append(ret)
    return returns


def run_config(a, env_name, run_dir):
    """RunConfig's keys (crates/rac-train/src/train/settings/config.rs) in its order, those that SB3's
    run has: `rac-train plot` reads env, reg, lambda, seed and eval_every; RunConfig defaults
    the missing ones and rejects unknown keys, so SB3's own facts go into sb3.json."""
    return {
        "env": env_name,
        "reg": REG,
        "lambda": a.lam,
        "total_steps": a.total_steps,
        "seed": a.seed,
        "run_dir": run_dir,
        "eval_every": a.eval_every,
        "eval_episodes": a.eval_episodes,
        "learning_starts": a.learning_starts,
        "batch_size": a.batch_size,
        "buffer_size": a.buffer_size,
        "gamma": a.gamma,
        "tau": a.tau,
        "lr": a.lr,
        "hidden": a.hidden,
        "adam_eps": 1e-8,
        "target_update_interval": 1,
        "train_freq": 1,
        "gradient_steps": 1,
    }


def mujoco_version():
    try:
        import mujoco

        return mujoco.__version__
    except ImportError:
        return None


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--env", default="Hopper", help="rac short name (Hopper) or a Gymnasium id")
    p.add_argument("--lambda", dest="lam", type=float, default=0.1, help="SAC's fixed alpha")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--total-steps", type=int, default=100_000)
    p.add_argument("--eval-every", type=int, default=5000)
    p.add_argument("--eval-episodes", type=int, default=10)
    p.add_argument("--learning-starts", type=int, default=5000)
    p.add_argument("--buffer-size", type=int, default=1_000_000)
    p.add_argument("--out", default="results/sb3-hopper-100k", help="runs go to OUT/<env>/...")
    p.add_argument("--threads", type=int, default=1, help="torch threads")
    p.add_argument("--overwrite", action="store_true", help="replace an existing sb3-sac run")
    a = p.parse_args()
    a.batch_size, a.gamma, a.tau, a.lr, a.hidden = 256, 0.99, 0.005, 3e-4, [256, 256]
    for name in ("total_steps", "eval_every", "eval_episodes", "buffer_size", "threads"):
        if getattr(a, name) < 1:
            p.error(f"--{name.replace('_', '-')} must be at least 1")
    if not (a.lam > 0 and math.isfinite(a.lam)):
        p.error("--lambda must be > 0")

    env_id = gym_id(a.env)
    run_dir = os.path.join(a.out, a.env, f"{REG}-l{toml_float(a.lam)}-s{a.seed}")
    prepare_run_dir(run_dir, a.overwrite, REG, RUN_FILES, "sb3_learning")
    log_file = open(os.path.join(run_dir, "train.log"), "w")

    def log(line):
        print(line, file=sys.stderr, flush=True)
        log_file.write(line + "\n")
        log_file.flush()

    torch.set_num_threads(a.threads)
    env = EpisodeReturns(gym.make(env_id))
    if not isinstance(env.action_space, gym.spaces.Box):
        sys.exit(f"sb3_learning: {env_id} has {env.action_space} actions; SAC needs a Box")
    eval_env = gym.make(env_id)
    kwargs = dict(
        learning_rate=a.lr,
        buffer_size=min(a.buffer_size, a.total_steps),  # rac's capacity
        learning_starts=a.learning_starts,
        batch_size=a.batch_size,
        tau=a.tau,
        gamma=a.gamma,
        train_freq=1,
        gradient_steps=1,
        ent_coef=a.lam,
        target_update_interval=1,
        policy_kwargs={"net_arch": a.hidden},
        seed=a.seed,
        device="cpu",
        verbose=0,
    )
    recorded = json.loads(json.dumps(kwargs))  # SAC adds keys to policy_kwargs
    model = SAC("MlpPolicy", env, **kwargs)
    adam_eps = {o.defaults["eps"] for o in (model.actor.optimizer, model.critic.optimizer)}
    assert adam_eps == {1e-8}, f"Adam eps {adam_eps}, want 1e-8 as rac"

    with open(os.path.join(run_dir, "config.json"), "w") as f:
        f.write(json.dumps(run_config(a, a.env, run_dir), indent=2))
    versions = {
        "python": platform.python_version(),
        "stable_baselines3": __import__("stable_baselines3").__version__,
        "torch": torch.__version__,
        "gymnasium": gym.__version__,
        "mujoco": mujoco_version(),
        "numpy": np.__version__,
    }
    with open(os.path.join(run_dir, "sb3.json"), "w") as f:
        info = {
            "gym_id": env_id,
            "sac_kwargs": recorded,
            "adam_eps": 1e-8,
            "torch_threads": torch.get_num_threads(),
            "eval": {"seed": a.seed + EVAL_SEED_OFFSET, "episodes": a.eval_episodes,
                     "every": a.eval_every, "max_steps": EVAL_MAX_STEPS,
                     "action": "model.predict(obs, deterministic=True)"},
            "metrics_notes": "train/critic_loss = 2 x SB3's (rac's sum of the two MSEs); no q_mean",
            "versions": versions,
            "machine": f"{os.cpu_count()} cores, {platform.processor() or platform.machine()}",
        }
        f.write(json.dumps(info, indent=2) + "\n")

    log(
        f"training {env_id} with SB3 SAC (ent_coef {a.lam}) on cpu, {torch.get_num_threads()} "
        f"torch thread(s), for {a.total_steps} steps -> {run_dir} (SB3 {versions['stable_baselines3']}, "
        f"torch {versions['torch']})"
    )
    cb = RacProtocol(a, run_dir, eval_env, log)
    try:
        model.learn(total_timesteps=a.total_steps, callback=cb, log_interval=None)
    except Diverged as e:
        cb.close()
        log(str(e))
        sys.exit(1)
    end = time.perf_counter()
    cb.close()
    write_finished(run_dir, a.total_steps, "total_steps")
    summary = {"impl": "sb3", "run_dir": run_dir, "steps": a.total_steps,
               "seconds": end - cb.start, "eval_seconds": cb.eval_seconds,
               "threads": torch.get_num_threads()}
    if cb.learn_start is not None and a.total_steps > a.learning_starts:
        t0, e0 = cb.learn_start
        n = a.total_steps - a.learning_starts
        wall = end - t0
        summary["learning_steps"] = n
        summary["learning_sps"] = n / wall
        summary["learning_sps_without_eval"] = n / (wall - (cb.eval_seconds - e0))
    log(json.dumps(summary))


if __name__ == "__main__":
    main()
