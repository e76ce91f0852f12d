"""A reference discrete SAC in PyTorch, written as a rac run, to calibrate rac's discrete agent.

Not part of rac: a small, independent implementation in the style of CleanRL's
`sac_atari.py` (Christodoulou, 2019: soft Q with the exact expectation over actions), on the
same envs, network sizes and evaluation protocol as a `rac-train --reg shannon` run, so that
`rac-train plot --baseline ref-sac-discrete OUT` compares the two (benches/ref_discrete.sh runs
the seeds). Every setting is a flag named as rac's (crates/rac-train/src/train/settings/config.rs):

- actor: logits from an MLP (`--hidden`, ReLU) or, for MinAtar, MinAtar's CNN (3x3 conv, 16
  channels, ReLU, then `--hidden`); pi = softmax(logits), log pi = log_softmax(logits) (rac's
  shannon head is the same softmax).
- twin critics with |A| outputs, target critics moved by Polyak `--tau` every
  `--target-update-interval` updates (tau 1 is CleanRL's hard copy).
- the critic target y = r + gamma (1 - terminated) sum_a' pi(a'|s') (min_i Qbar_i(s', a') -
  alpha log pi(a'|s')); L_Q = MSE(Q_1(s, a), y) + MSE(Q_2(s, a), y) (rac's sum; CleanRL's too).
- the actor loss E_s[sum_a pi(a|s) (alpha log pi(a|s) - min_i Q_i(s, a))], on the critics after
  this update's critic step (CleanRL's order).
- alpha fixed (`--lambda X`) or learned (`--lambda auto`): CleanRL's loss
  E_s[sum_a pi (-alpha (log pi + target))] on log alpha, target = `--target-kappa` * ln|A|
  (CleanRL's target_entropy_scale 0.89; rac's discrete target is the same kappa * phi(1/|A|)).
- Adam for the three (`--lr`, `--adam-eps`), `--batch-size`, one update every `--train-freq`
  env steps after `--learning-starts` uniform-random steps, replay capacity
  min(`--buffer-size`, total steps).
- rac's evaluation: after the update of every step t with t % eval_every == 0 and at the last
  step, eval_episodes greedy (argmax) episodes on a separate env, episode k reset with seed
  seed + 1000000 + k, at most 27000 steps; eval.csv gets mean and population std.

With `--algo dqn` it is CleanRL's DQN (`dqn.py`, `dqn_atari.py`: Mnih et al. 2015) on the same
envs, buffer, network and evaluation, recorded as reg `ref-dqn`: one Q network (`Network`, |A|
outputs) and its target copy (Polyak `--tau` every `--target-update-interval` updates; CleanRL
copies, tau 1, every 500 updates on CartPole and 1000 on Atari), the loss
MSE(Q(s, a), r + gamma (1 - terminated) max_a' Qbar(s', a')), Adam, and epsilon-greedy acting
after the `--learning-starts` uniform-random steps, epsilon falling linearly from `--start-e` to
`--end-e` over `--exploration-fraction` of the total steps (CleanRL: 1 to 0.05 over 0.5 on
CartPole, to 0.01 over 0.1 on Atari), greedy (argmax Q) in evaluation. `--lambda` does nothing
for DQN; it is recorded so that `plot --baseline ref-dqn` pairs the runs with rac's at that
lambda.

Envs: `CartPole` (Gymnasium's CartPole-v1) and `MinAtar/<Game>` or `MinAtar/<Game>-v1` (rac's
names, recorded as given so that `plot` groups them with rac's runs; the `minatar` package's
Environment with its defaults: sticky actions 0.1, difficulty ramping, the minimal action set;
no time limit, so a transition is terminal only where the game ends). The random streams are
PyTorch's and NumPy's, so seeds pair with rac's by number only.

    .venv-sb3/bin/python benches/ref_sac_discrete.py --env CartPole --lambda 0.05 --seed 0 \\
        --hidden 64,64 --lr 1e-4 --total-steps 50000 --learning-starts 1000 --eval-every 2500 \\
        --out results/discrete-cartpole
"""

import argparse
import json
import math
import os
import platform
import sys
import time

os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("MKL_NUM_THREADS", "1")

import numpy as np  # noqa: E402
import torch  # noqa: E402
import torch.nn as nn  # noqa: E402
import torch.nn.functional as F  # noqa: E402
from rac_rundir import (  # noqa: E402
    EVAL_MAX_STEPS,
    EVAL_SEED_OFFSET,
    mean_std,
    prepare_run_dir,
    rust_float,
    toml_float,
    write_finished,
)

REGS = {"sac": "ref-sac-discrete", "dqn": "ref-dqn"}
RUN_FILES = ("config.json", "eval.csv", "metrics.csv", "finished.json", "train.log", "ref.json")
MINATAR_GAMES = {"breakout", "seaquest", "asterix", "space_invaders", "freeway"}


class GymEnv:
    """A Gymnasium env with a discrete action space, as (obs, reward, terminated, truncated)."""

    def __init__(self, gym_id):
        import gymnasium as gym

        self.env = gym.make(gym_id)
        self.obs_shape = self.env.observation_space.shape
        self.n_actions = int(self.env.action_space.n)

    def reset(self, seed=None):
        obs, _ = self.env.reset(seed=seed)
        return np.asarray(obs, dtype=np.float32)

    def step(self, action):
        obs, reward, terminated, truncated, _ = self.env.step(int(action))
        return np.asarray(obs, dtype=np.float32), float(reward), bool(terminated), bool(truncated)


class MinAtarEnv:
    """The `minatar` package's Environment with its defaults and the minimal action set."""

    def __init__(self, game):
        from minatar import Environment

        self.env = Environment(game)
        self.actions = list(self.env.minimal_action_set())
        self.obs_shape = tuple(self.env.state_shape())
        self.n_actions = len(self.actions)

    def reset(self, seed=None):
        if seed is not None:
            self.env.seed(seed)
        self.env.reset()
        return self.env.state().astype(np.float32)

    def step(self, action):
        reward, terminal = self.env.act(self.actions[int(action)])
        return self.env.state().astype(np.float32), float(reward), bool(terminal), False


def make_env(name):
    """`CartPole` or `MinAtar/<Game>-v1` (rac's names), or a Gymnasium id."""
    if name.startswith("MinAtar/"):
        game, _, version = name.split("/", 1)[1].partition("-v")
        key = "".join("_" + c.lower() if c.isupper() else c for c in game).lstrip("_")
        if key not in MINATAR_GAMES or version not in ("", "1"):
            sys.exit(f"ref_sac_discrete: unknown MinAtar env '{name}': use MinAtar/<Game> (rac's "
                     f"name, the minimal action set) or MinAtar/<Game>-v1, Game one of Breakout, "
                     f"Seaquest, Asterix, SpaceInvaders, Freeway")
        return MinAtarEnv(key)
    return GymEnv({"cartpole": "CartPole-v1"}.get(name.lower(), name))


class Network(nn.Module):
    """rac's `Network` (crates/rac-agent/src/nets/encoder.rs): an MLP for vectors; for H x W x C grids
    one 3x3 convolution (16 channels, stride 1, no padding, ReLU) first."""

    def __init__(self, obs_shape, hidden, out):
        super().__init__()
        self.grid = len(obs_shape) == 3
        if self.grid:
            h, w, c = obs_shape
            self.conv = nn.Conv2d(c, 16, 3)
            width = 16 * (h - 2) * (w - 2)
        else:
            width = int(np.prod(obs_shape))
        layers = []
        for size in hidden:
            layers += [nn.Linear(width, size), nn.ReLU()]
            width = size
        layers.append(nn.Linear(width, out))
        self.mlp = nn.Sequential(*layers)

    def forward(self, x):
        if self.grid:
            x = F.relu(self.conv(x.permute(0, 3, 1, 2))).flatten(1)
        return self.mlp(x)


class Replay:
    """A ring buffer of (s, a, r, s', terminated) with uniform sampling."""

    def __init__(self, capacity, obs_shape, rng):
        self.obs = np.zeros((capacity, *obs_shape), np.float32)
        self.next_obs = np.zeros((capacity, *obs_shape), np.float32)
        self.action = np.zeros(capacity, np.int64)
        self.reward = np.zeros(capacity, np.float32)
        self.terminated = np.zeros(capacity, np.float32)
        self.capacity, self.size, self.pos, self.rng = capacity, 0, 0, rng

    def push(self, s, a, r, s2, term):
        i = self.pos
        self.obs[i], self.action[i], self.reward[i], self.next_obs[i] = s, a, r, s2
        self.terminated[i] = float(term)
        self.pos = (i + 1) % self.capacity
        self.size = min(self.size + 1, self.capacity)

    def sample(self, n):
        idx = self.rng.integers(0, self.size, n)
        t = torch.from_numpy
        return (t(self.obs[idx]), t(self.action[idx]), t(self.reward[idx]),
                t(self.next_obs[idx]), t(self.terminated[idx]))


class Learner:
    """Discrete SAC's update, top to bottom (see the module doc for the equations)."""

    def __init__(self, a, obs_shape, n):
        self.a, self.n = a, n
        self.actor = Network(obs_shape, a.hidden, n)
        self.q1, self.q2 = Network(obs_shape, a.hidden, n), Network(obs_shape, a.hidden, n)
        self.q1_t, self.q2_t = Network(obs_shape, a.hidden, n), Network(obs_shape, a.hidden, n)
        self.q1_t.load_state_dict(self.q1.state_dict())
        self.q2_t.load_state_dict(self.q2.state_dict())
        self.q_opt = torch.optim.Adam([*self.q1.parameters(), *self.q2.parameters()],
                                      lr=a.lr, eps=a.adam_eps)
        self.pi_opt = torch.optim.Adam(self.actor.parameters(), lr=a.lr, eps=a.adam_eps)
        self.auto = a.lam == "auto"
        if self.auto:
            self.target_entropy = a.target_kappa * math.log(n)
            self.log_alpha = torch.tensor(math.log(a.lambda_init), requires_grad=True)
            self.alpha_opt = torch.optim.Adam([self.log_alpha], lr=a.lr, eps=a.adam_eps)
            self.alpha = a.lambda_init
        else:
            self.alpha = float(a.lam)
        self.updates = 0

    def policy(self, obs):
        logits = self.actor(obs)
        return F.softmax(logits, 1), F.log_softmax(logits, 1)

    def update(self, batch):
        a = self.a
        s, act, r, s2, term = batch
        with torch.no_grad():
            p2, logp2 = self.policy(s2)
            q_next = torch.min(self.q1_t(s2), self.q2_t(s2))
            v_next = (p2 * (q_next - self.alpha * logp2)).sum(1)
            y = r + a.gamma * (1.0 - term) * v_next
        q1 = self.q1(s).gather(1, act[:, None]).squeeze(1)
        q2 = self.q2(s).gather(1, act[:, None]).squeeze(1)
        q_loss = F.mse_loss(q1, y) + F.mse_loss(q2, y)
        self.q_opt.zero_grad()
        q_loss.backward()
        self.q_opt.step()

        p, logp = self.policy(s)
        with torch.no_grad():
            q_min = torch.min(self.q1(s), self.q2(s))
        pi_loss = (p * (self.alpha * logp - q_min)).sum(1).mean()
        self.pi_opt.zero_grad()
        pi_loss.backward()
        self.pi_opt.step()

        if self.auto:
            alpha_loss = (p.detach() * (-self.log_alpha.exp()
                                         * (logp.detach() + self.target_entropy))).sum(1).mean()
            self.alpha_opt.zero_grad()
            alpha_loss.backward()
            self.alpha_opt.step()
            self.alpha = float(self.log_alpha.exp())

        self.updates += 1
        if self.updates % a.target_update_interval == 0:
            with torch.no_grad():
                for net, tgt in ((self.q1, self.q1_t), (self.q2, self.q2_t)):
                    for w, wt in zip(net.parameters(), tgt.parameters()):
                        wt.mul_(1.0 - a.tau).add_(a.tau * w)
        return q_loss.item(), pi_loss.item(), 0.5 * (q1.mean() + q2.mean()).item()

    def act(self, obs, rng, greedy):
        if greedy:
            return int(self.greedy(obs[None])[0])
        with torch.no_grad():
            p, _ = self.policy(torch.from_numpy(obs[None]))
        p = p[0].double().numpy()
        return int(rng.choice(self.n, p=p / p.sum()))

    def greedy(self, obs):
        """The argmax of pi(.|s) for each row of `obs` (a batch of observations)."""
        with torch.no_grad():
            p, _ = self.policy(torch.from_numpy(obs))
        return np.argmax(p.double().numpy(), axis=1)


class DqnLearner:
    """CleanRL's DQN update, top to bottom (see the module doc)."""

    def __init__(self, a, obs_shape, n):
        self.a, self.n = a, n
        self.q = Network(obs_shape, a.hidden, n)
        self.q_t = Network(obs_shape, a.hidden, n)
        self.q_t.load_state_dict(self.q.state_dict())
        self.opt = torch.optim.Adam(self.q.parameters(), lr=a.lr, eps=a.adam_eps)
        self.alpha = float("nan") if a.lam == "auto" else float(a.lam)
        self.updates, self.epsilon = 0, a.start_e

    def set_step(self, t):
        """epsilon at env step t: linear from start_e to end_e over exploration_fraction."""
        a = self.a
        span = max(1.0, a.exploration_fraction * a.total_steps)
        self.epsilon = max(a.end_e, a.start_e + (a.end_e - a.start_e) * t / span)

    def update(self, batch):
        a = self.a
        s, act, r, s2, term = batch
        with torch.no_grad():
            y = r + a.gamma * (1.0 - term) * self.q_t(s2).max(1).values
        q = self.q(s).gather(1, act[:, None]).squeeze(1)
        loss = F.mse_loss(q, y)
        self.opt.zero_grad()
        loss.backward()
        self.opt.step()
        self.updates += 1
        if self.updates % a.target_update_interval == 0:
            with torch.no_grad():
                for w, wt in zip(self.q.parameters(), self.q_t.parameters()):
                    wt.mul_(1.0 - a.tau).add_(a.tau * w)
        return loss.item(), 0.0, q.mean().item()

    def act(self, obs, rng, greedy):
        if not greedy and rng.random() < self.epsilon:
            return int(rng.integers(self.n))
        return int(self.greedy(obs[None])[0])

    def greedy(self, obs):
        """The argmax of Q(s, .) for each row of `obs` (a batch of observations)."""
        with torch.no_grad():
            return self.q(torch.from_numpy(obs)).argmax(1).numpy()


def collect(env, learner, buffer, obs, t, a, rng):
    """Env step t of the loop: a uniform-random action for the first `a.learning_starts` steps,
    then a sample of the policy; the transition stored. Returns what the env returned."""
    if t <= a.learning_starts:
        action = int(rng.integers(env.n_actions))
    else:
        action = learner.act(obs, rng, greedy=False)
    next_obs, reward, terminated, truncated = env.step(action)
    buffer.push(obs, action, reward, next_obs, terminated)
    return next_obs, reward, terminated, truncated


def evaluate(learner, envs, seed):
    """rac's evaluation: greedy episode k on envs[k], reset with seed + k, at most EVAL_MAX_STEPS
    steps; their returns. The episodes run side by side, one batched greedy forward pass per step
    over those still running (each env has its own random stream, and greedy acting draws
    nothing, so this is the episodes one after another; a greedy Seaquest policy that never dies
    plays all 27000 steps, and there this took the run of docs/results.md from 99.6 s to 65.3 s)."""
    obs = [env.reset(seed=seed + k) for k, env in enumerate(envs)]
    returns = [0.0] * len(envs)
    running = list(range(len(envs)))
    for _ in range(EVAL_MAX_STEPS):
        if not running:
            break
        actions = learner.greedy(np.stack([obs[k] for k in running]))
        still = []
        for k, action in zip(running, actions):
            obs[k], reward, terminated, truncated = envs[k].step(int(action))
            returns[k] += reward
            if not (terminated or truncated):
                still.append(k)
        running = still
    return returns


def parse_args():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--algo", choices=sorted(REGS), default="sac",
                   help="sac: discrete SAC (reg ref-sac-discrete); dqn: CleanRL's DQN (ref-dqn)")
    p.add_argument("--env", default="CartPole", help="CartPole, MinAtar/<Game>-v1 or a Gymnasium id")
    p.add_argument("--lambda", dest="lam", default="0.05", help="alpha: a number or 'auto'")
    p.add_argument("--lambda-init", type=float, default=1.0)
    p.add_argument("--target-kappa", type=float, default=0.89)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--total-steps", type=int, default=50_000)
    p.add_argument("--eval-every", type=int, default=2500)
    p.add_argument("--eval-episodes", type=int, default=10)
    p.add_argument("--learning-starts", type=int, default=1000)
    p.add_argument("--buffer-size", type=int, default=1_000_000)
    p.add_argument("--batch-size", type=int, default=256)
    p.add_argument("--hidden", default="64,64")
    p.add_argument("--lr", type=float, default=1e-4)
    p.add_argument("--adam-eps", type=float, default=1e-8)
    p.add_argument("--gamma", type=float, default=0.99)
    p.add_argument("--tau", type=float, default=0.005)
    p.add_argument("--target-update-interval", type=int, default=1)
    p.add_argument("--train-freq", type=int, default=1)
    p.add_argument("--start-e", type=float, default=1.0, help="DQN: epsilon at step 0")
    p.add_argument("--end-e", type=float, default=0.05, help="DQN: the final epsilon")
    p.add_argument("--exploration-fraction", type=float, default=0.5,
                   help="DQN: the fraction of the steps over which epsilon falls")
    p.add_argument("--out", default="results/discrete-cartpole", help="runs go to OUT/<env>/...")
    p.add_argument("--threads", type=int, default=1, help="torch threads")
    p.add_argument("--overwrite", action="store_true", help="replace an existing run of this script")
    a = p.parse_args()
    a.hidden = [int(h) for h in a.hidden.split(",") if h]
    for name in ("total_steps", "eval_every", "eval_episodes", "buffer_size", "batch_size",
                 "target_update_interval", "train_freq", "threads"):
        if getattr(a, name) < 1:
            p.error(f"--{name.replace('_', '-')} must be at least 1")
    if a.lam != "auto":
        try:
            a.lam = float(a.lam)
        except ValueError:
            p.error(f"--lambda must be a number > 0 or 'auto' (got {a.lam!r})")
        if not (a.lam > 0 and math.isfinite(a.lam)):
            p.error("--lambda must be > 0")
    if not (0 < a.tau <= 1):
        p.error("--tau must be in (0, 1]")
    if not (0 <= a.end_e <= a.start_e <= 1 and 0 < a.exploration_fraction <= 1):
        p.error("want 0 <= --end-e <= --start-e <= 1 and 0 < --exploration-fraction <= 1")
    return a


def main():
    a = parse_args()
    torch.manual_seed(a.seed)
    torch.set_num_threads(a.threads)
    rng = np.random.default_rng(a.seed)
    env, eval_envs = make_env(a.env), [make_env(a.env) for _ in range(a.eval_episodes)]
    reg = REGS[a.algo]
    lam_name = "auto" if a.lam == "auto" else toml_float(a.lam)
    # rac's sweeps name the env folder with '/' replaced by '_' (MinAtar_Breakout).
    run_dir = os.path.join(a.out, a.env.replace("/", "_"), f"{reg}-l{lam_name}-s{a.seed}")
    prepare_run_dir(run_dir, a.overwrite, reg, RUN_FILES, "ref_sac_discrete")
    log_file = open(os.path.join(run_dir, "train.log"), "w")

    def log(line):
        print(line, file=sys.stderr, flush=True)
        log_file.write(line + "\n")
        log_file.flush()

    config = {
        "env": a.env, "reg": reg, "lambda": a.lam, "total_steps": a.total_steps, "seed": a.seed,
        "run_dir": run_dir, "eval_every": a.eval_every, "eval_episodes": a.eval_episodes,
        "learning_starts": a.learning_starts, "batch_size": a.batch_size,
        "buffer_size": a.buffer_size, "gamma": a.gamma, "tau": a.tau, "lr": a.lr,
        "hidden": a.hidden, "adam_eps": a.adam_eps,
        "target_update_interval": a.target_update_interval, "train_freq": a.train_freq,
        "gradient_steps": 1, "lambda_init": a.lambda_init, "target_kappa": a.target_kappa,
    }
    if a.algo == "dqn":
        config.update({"start_e": a.start_e, "end_e": a.end_e,
                       "exploration_fraction": a.exploration_fraction})
    with open(os.path.join(run_dir, "config.json"), "w") as f:
        f.write(json.dumps(config, indent=2))
    with open(os.path.join(run_dir, "ref.json"), "w") as f:
        f.write(json.dumps({
            "impl": {"sac": "benches/ref_sac_discrete.py (CleanRL sac_atari.py style)",
                     "dqn": "benches/ref_sac_discrete.py --algo dqn (CleanRL dqn.py style)"}[a.algo],
            "versions": {"python": platform.python_version(), "torch": torch.__version__,
                         "numpy": np.__version__},
            "torch_threads": torch.get_num_threads(),
        }, indent=2) + "\n")
    learner = (DqnLearner if a.algo == "dqn" else Learner)(a, env.obs_shape, env.n_actions)
    buffer = Replay(min(a.buffer_size, a.total_steps), env.obs_shape, rng)
    metrics = open(os.path.join(run_dir, "metrics.csv"), "w")
    metrics.write("step,tag,value\n")
    eval_csv = open(os.path.join(run_dir, "eval.csv"), "w")
    eval_csv.write("step,mean_return,std_return\n")

    def scalar(tag, t, v):
        metrics.write(f"{t},{tag},{rust_float(v)}\n")

    what = {"sac": f"the reference discrete SAC (alpha {a.lam})", "dqn": "the reference DQN"}
    log(f"training {a.env} with {what[a.algo]} for {a.total_steps} "
        f"steps -> {run_dir} (torch {torch.__version__})")
    start = time.perf_counter()
    obs = env.reset(seed=a.seed)
    ep_ret, ep_len = 0.0, 0
    for t in range(1, a.total_steps + 1):
        if a.algo == "dqn":
            learner.set_step(t)
        next_obs, reward, terminated, truncated = collect(env, learner, buffer, obs, t, a, rng)
        ep_ret, ep_len = ep_ret + reward, ep_len + 1
        if terminated or truncated:
            scalar("rollout/ep_return", t, ep_ret)
            scalar("rollout/ep_length", t, ep_len)
            obs, ep_ret, ep_len = env.reset(), 0.0, 0
        else:
            obs = next_obs
        if t > a.learning_starts and t % a.train_freq == 0:
            q_loss, pi_loss, q_mean = learner.update(buffer.sample(a.batch_size))
            if not (math.isfinite(q_loss) and math.isfinite(pi_loss)):
                metrics.flush()
                write_finished(run_dir, t - 1, "non_finite")
                log(f"step {t}: a loss is not finite; stopped")
                sys.exit(1)
            if t % 1000 < a.train_freq:
                scalar("train/critic_loss", t, q_loss)
                scalar("train/q_mean", t, q_mean)
                if a.algo == "sac":
                    scalar("train/actor_loss", t, pi_loss)
                    scalar("train/lambda", t, learner.alpha)
        if t % a.eval_every == 0 or t == a.total_steps:
            returns = evaluate(learner, eval_envs, a.seed + EVAL_SEED_OFFSET)
            mean, std = mean_std(returns)
            eval_csv.write(f"{t},{rust_float(mean)},{rust_float(std)}\n")
            eval_csv.flush()
            scalar("eval/return", t, mean)
            metrics.flush()
            sps = t / (time.perf_counter() - start)
            log(f"step {t:>8}: eval return {mean:10.2f} +- {std:8.2f}  ({sps:.0f} steps/s)")
    metrics.close()
    eval_csv.close()
    write_finished(run_dir, a.total_steps, "total_steps")
    log(json.dumps({"impl": reg, "run_dir": run_dir, "steps": a.total_steps,
                    "seconds": time.perf_counter() - start}))


if __name__ == "__main__":
    main()
