"""A CleanRL-style single-file PPO on the batched vector env: raw (normalized) controls, the Box(33) vector.

    python examples/ppo_vector.py                                        # Walls-v0, a short run
    python examples/ppo_vector.py --env-id robozoo/Duck-v0 --total-timesteps 2000000
    python examples/ppo_vector.py --total-timesteps 20000000 --out runs/ppo-walls --plot
    python examples/ppo_vector.py --opponent spinbot --init runs/ppo-walls/agent.pt --out runs/ppo-spinbot --plot

Everything is in this file, as in CleanRL's ``ppo_continuous_action.py``: ``num_envs`` battles of
``gymnasium.make_vec(env_id, vectorization_mode="vector_entry_point")`` (robozoo's batched env,
``SAME_STEP`` autoreset), a tanh MLP actor-critic with a state-independent Gaussian, GAE, the
clipped surrogate and value losses, a running return normaliser for the reward. The typed
``Args`` below are the flags (``tyro``). At the end the deterministic policy (the Gaussian's
mean) plays ``eval_episodes`` held-out battles, whose seeds (from 2**31 on) no training battle can
draw, and the same battles are played by the two references: uniformly random actions, and the
best of a grid of constant actions. ``--out`` gets ``curve.csv`` (the learning curve), ``result.json``
and, with ``--plot``, ``curve.png``.
"""
from __future__ import annotations

import itertools
import json
import time
from dataclasses import asdict, dataclass
from pathlib import Path

import gymnasium as gym
import numpy as np
import torch
import torch.nn as nn
import tyro
from rich.progress import Progress

import robozoo  # noqa: F401  (registers robozoo/Arena-v0 and its presets)

HELD_OUT = 2 ** 31          # training battles draw seeds below this; held-out battles start here


@dataclass
class Args:
    env_id: str = "robozoo/Walls-v0"
    """a robozoo env id (robozoo/Duck-v0, robozoo/Walls-v0, robozoo/Melee-v0, robozoo/Arena-v0)"""
    opponent: str | None = None
    """an opponent in place of the preset's (a bot name, e.g. spinbot)"""
    max_cycles: int | None = None
    """steps per episode in place of the preset's"""
    init: str | None = None
    """start from these weights (an agent.pt of an earlier run: Walls, then SpinBot)"""
    seed: int = 1
    total_timesteps: int = 200_000
    num_envs: int = 64
    num_workers: int = 1
    """processes that step the battles (2 on a 2-core machine leaves no core to the learner)"""
    num_steps: int = 128
    """steps per env per rollout"""
    learning_rate: float = 3e-4
    anneal_lr: bool = True
    gamma: float = 0.99
    gae_lambda: float = 0.95
    num_minibatches: int = 8
    update_epochs: int = 4
    clip_coef: float = 0.2
    ent_coef: float = 0.0
    vf_coef: float = 0.5
    max_grad_norm: float = 0.5
    hidden: int = 64
    torch_threads: int = 1
    eval_episodes: int = 100
    """held-out battles for PPO, random and the best constant"""
    screen_episodes: int = 20
    """held-out battles for each of the 36 constant actions, to find the best"""
    out: str = "runs/ppo"
    plot: bool = False


def make_envs(args: Args, n: int) -> gym.vector.VectorEnv:
    extra = {} if args.opponent is None else {"opponent": args.opponent, "opponents": None}
    if args.max_cycles is not None:
        extra["max_cycles"] = args.max_cycles
    return gym.make_vec(args.env_id, num_envs=n, vectorization_mode="vector_entry_point",
                        action_type="normalized", autoreset_mode="SameStep", num_workers=args.num_workers, **extra)


def layer(i: int, o: int, std: float = np.sqrt(2)) -> nn.Linear:
    lin = nn.Linear(i, o)
    nn.init.orthogonal_(lin.weight, std)
    nn.init.constant_(lin.bias, 0.0)
    return lin


class Agent(nn.Module):
    def __init__(self, obs_dim: int, act_dim: int, hidden: int):
        super().__init__()
        self.critic = nn.Sequential(layer(obs_dim, hidden), nn.Tanh(), layer(hidden, hidden), nn.Tanh(),
                                    layer(hidden, 1, 1.0))
        self.actor_mean = nn.Sequential(layer(obs_dim, hidden), nn.Tanh(), layer(hidden, hidden), nn.Tanh(),
                                        layer(hidden, act_dim, 0.01))
        self.actor_logstd = nn.Parameter(torch.zeros(1, act_dim))

    def value(self, x):
        return self.critic(x)

    def act(self, x, action=None):
        mean = self.actor_mean(x)
        dist = torch.distributions.Normal(mean, self.actor_logstd.expand_as(mean).exp())
        if action is None:
            action = dist.sample()
        return action, dist.log_prob(action).sum(1), dist.entropy().sum(1), self.critic(x)


class ReturnNormalizer:
    """Scales rewards by the running std of the discounted return (Gymnasium's NormalizeReward)."""

    def __init__(self, n: int, gamma: float):
        self.ret, self.gamma = np.zeros(n), gamma
        self.count, self.mean, self.var = 1e-4, 0.0, 1.0

    def __call__(self, reward: np.ndarray, done: np.ndarray) -> np.ndarray:
        self.ret = self.ret * self.gamma + reward
        b_mean, b_var, b_n = self.ret.mean(), self.ret.var(), len(reward)
        delta, total = b_mean - self.mean, self.count + b_n
        self.mean += delta * b_n / total
        self.var = (self.var * self.count + b_var * b_n + delta ** 2 * self.count * b_n / total) / total
        self.count = total
        self.ret[done] = 0.0
        return reward / np.sqrt(self.var + 1e-8)


def evaluate(args: Args, policy, episodes: int) -> dict:
    """Win rate and mean return of ``policy(obs) -> actions`` over held-out battles (one round each)."""
    n = min(episodes, 50)
    envs = make_envs(args, n)
    obs, _ = envs.reset(seed=HELD_OUT)
    wins, returns, todo = [], [], np.full(n, episodes // n) + (np.arange(n) < episodes % n)
    while todo.sum() > 0:
        obs, _, _, _, info = envs.step(policy(obs))
        for i in np.flatnonzero(info.get("_episode", ())):
            if todo[i] > 0:
                todo[i] -= 1
                wins.append(bool(info["episode"]["won"][i]))
                returns.append(float(info["episode"]["r"][i]))
    envs.close()
    return {"win_rate": float(np.mean(wins)), "mean_return": float(np.mean(returns)), "episodes": len(wins)}


CONSTANTS = [np.array(c, dtype=np.float32) for c in itertools.product(
    (-1.0, 0.0, 1.0), (-1.0, 0.0, 1.0), (0.0, 1.0), (1.0,), (-1.0, 1.0), (1.0,))]   # 36 constant actions


def main(args: Args) -> dict:
    torch.manual_seed(args.seed)
    np.random.seed(args.seed)
    torch.set_num_threads(args.torch_threads)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    envs = make_envs(args, args.num_envs)
    obs_dim, act_dim = envs.single_observation_space.shape[0], envs.single_action_space.shape[0]
    agent = Agent(obs_dim, act_dim, args.hidden)
    if args.init is not None:
        agent.load_state_dict(torch.load(args.init, weights_only=True))
    optimizer = torch.optim.Adam(agent.parameters(), lr=args.learning_rate, eps=1e-5)
    batch = args.num_envs * args.num_steps
    minibatch = batch // args.num_minibatches
    iterations = max(1, args.total_timesteps // batch)
    obs_buf = torch.zeros((args.num_steps, args.num_envs, obs_dim))
    act_buf = torch.zeros((args.num_steps, args.num_envs, act_dim))
    logp_buf, rew_buf, done_buf, val_buf = (torch.zeros((args.num_steps, args.num_envs)) for _ in range(4))
    normalize = ReturnNormalizer(args.num_envs, args.gamma)
    next_obs = torch.tensor(envs.reset(seed=args.seed)[0])
    next_done = torch.zeros(args.num_envs)
    curve, recent_wins, recent_returns = [], [], []
    start = time.time()
    with Progress() as progress:
        task = progress.add_task(f"PPO on {args.env_id}", total=iterations)
        for it in range(1, iterations + 1):
            if args.anneal_lr:
                optimizer.param_groups[0]["lr"] = (1.0 - (it - 1.0) / iterations) * args.learning_rate
            for step in range(args.num_steps):
                obs_buf[step], done_buf[step] = next_obs, next_done
                with torch.no_grad():
                    action, logp, _, value = agent.act(next_obs)
                act_buf[step], logp_buf[step], val_buf[step] = action, logp, value.flatten()
                o, r, term, trunc, info = envs.step(action.numpy())
                done = term | trunc
                rew_buf[step] = torch.tensor(normalize(r, done), dtype=torch.float32)
                next_obs, next_done = torch.tensor(o), torch.tensor(done, dtype=torch.float32)
                for i in np.flatnonzero(info.get("_episode", ())):
                    recent_wins.append(bool(info["episode"]["won"][i]))
                    recent_returns.append(float(info["episode"]["r"][i]))
            with torch.no_grad():                                     # GAE
                next_value = agent.value(next_obs).flatten()
                adv = torch.zeros_like(rew_buf)
                last = 0.0
                for t in reversed(range(args.num_steps)):
                    nonterminal = 1.0 - (next_done if t == args.num_steps - 1 else done_buf[t + 1])
                    nv = next_value if t == args.num_steps - 1 else val_buf[t + 1]
                    delta = rew_buf[t] + args.gamma * nv * nonterminal - val_buf[t]
                    adv[t] = last = delta + args.gamma * args.gae_lambda * nonterminal * last
                returns = adv + val_buf
            b_obs, b_act = obs_buf.reshape(-1, obs_dim), act_buf.reshape(-1, act_dim)
            b_logp, b_adv, b_ret = logp_buf.reshape(-1), adv.reshape(-1), returns.reshape(-1)
            for _ in range(args.update_epochs):
                for mb in torch.randperm(batch).split(minibatch):
                    _, logp, entropy, value = agent.act(b_obs[mb], b_act[mb])
                    ratio = (logp - b_logp[mb]).exp()
                    a = b_adv[mb]
                    a = (a - a.mean()) / (a.std() + 1e-8)
                    pg = torch.max(-a * ratio, -a * ratio.clamp(1 - args.clip_coef, 1 + args.clip_coef)).mean()
                    v = 0.5 * ((value.flatten() - b_ret[mb]) ** 2).mean()
                    loss = pg - args.ent_coef * entropy.mean() + args.vf_coef * v
                    optimizer.zero_grad()
                    loss.backward()
                    nn.utils.clip_grad_norm_(agent.parameters(), args.max_grad_norm)
                    optimizer.step()
            if recent_wins:
                row = {"step": it * batch, "seconds": round(time.time() - start, 1),
                       "win_rate": float(np.mean(recent_wins)), "mean_return": float(np.mean(recent_returns)),
                       "episodes": len(recent_wins)}
                curve.append(row)
                recent_wins, recent_returns = [], []
                progress.update(task, description=f"PPO on {args.env_id}: {row['win_rate']:.0%} won")
            progress.advance(task)
    envs.close()
    train_seconds = time.time() - start

    def ppo(o):
        with torch.no_grad():
            return agent.actor_mean(torch.tensor(o)).numpy()

    result = {"args": asdict(args), "train_seconds": round(train_seconds, 1), "ppo": evaluate(args, ppo, args.eval_episodes)}
    space = gym.spaces.Box(-1.0, 1.0, (act_dim,), np.float32, seed=args.seed)
    result["random"] = evaluate(args, lambda o: np.stack([space.sample() for _ in o]), args.eval_episodes)
    consts = [(c, evaluate(args, lambda o, c=c: np.tile(c, (len(o), 1)), args.screen_episodes)) for c in CONSTANTS]
    best, _ = max(consts, key=lambda ce: (ce[1]["win_rate"], ce[1]["mean_return"]))
    result["best_constant"] = {"action": best.tolist(), **evaluate(args, lambda o: np.tile(best, (len(o), 1)),
                                                                   args.eval_episodes)}
    torch.save(agent.state_dict(), out / "agent.pt")
    with open(out / "curve.csv", "w") as f:
        f.write("step,seconds,win_rate,mean_return,episodes\n")
        for r in curve:
            f.write(f"{r['step']},{r['seconds']},{r['win_rate']:.4f},{r['mean_return']:.3f},{r['episodes']}\n")
    (out / "result.json").write_text(json.dumps(result, indent=2))
    if args.plot:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, ax = plt.subplots(figsize=(6, 3.5))
        ax.plot([r["step"] for r in curve], [r["win_rate"] for r in curve], label="PPO (training rounds)")
        for key, style in (("random", ":"), ("best_constant", "--")):
            ax.axhline(result[key]["win_rate"], linestyle=style, color="gray", label=f"{key.replace('_', ' ')} (held out)")
        ax.scatter([curve[-1]["step"] if curve else 0], [result["ppo"]["win_rate"]], color="C0", zorder=3,
                   label="PPO (held out)")
        ax.set(xlabel="agent steps", ylabel="rounds won", ylim=(-0.02, 1.02), title=args.env_id)
        ax.legend(fontsize=7)
        fig.tight_layout()
        fig.savefig(out / "curve.png", dpi=120)
    print(json.dumps({k: result[k] for k in ("train_seconds", "ppo", "random", "best_constant")}))
    return result


if __name__ == "__main__":
    main(tyro.cli(Args))
