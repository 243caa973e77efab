"""A CleanRL-style single-file DQN on the DQN agent's 80x80 knowledge frames.

    python examples/cleanrl_dqn_frames.py                                   # short run
    python examples/cleanrl_dqn_frames.py --total-timesteps 500000 --opponent corners --plot curve.png

Everything is in this file, as in CleanRL's ``dqn_atari.py``: the env (``robozoo/Arena-v0`` with
the paper's five actions, wrapped in ``robozoo.agents.dqn.gym_frames.KnowledgeFrames``: 4 stacked 80x80
frames drawn from what the robot knows), the paper's network (16@8x8/4, 32@4x4/2, fc 256), a
uniform replay buffer, a linear epsilon schedule, a target network and the TD(0) update. The
learning curve printed is the mean episodic return and the share of rounds won, per block of
episodes.
"""
from __future__ import annotations

import argparse
import random
import time
from dataclasses import dataclass

import gymnasium as gym
import numpy as np
import torch
import torch.nn as nn
import torch.nn.functional as F

import robozoo  # noqa: F401  (registers robozoo/Arena-v0)
from robozoo.agents.dqn.gym_frames import KnowledgeFrames


@dataclass
class Args:
    seed: int = 1
    opponent: str = "sittingduck"
    total_timesteps: int = 50_000
    learning_rate: float = 2.5e-4
    buffer_size: int = 20_000
    gamma: float = 0.99
    tau: float = 1.0
    target_network_frequency: int = 500
    batch_size: int = 32
    start_e: float = 1.0
    end_e: float = 0.05
    exploration_fraction: float = 0.5
    learning_starts: int = 2_000
    train_frequency: int = 4
    max_cycles: int = 300
    field: int = 400
    gun_cooling_rate: float = 0.7
    log_every: int = 10          # episodes per learning-curve row
    plot: str | None = None


def make_env(args: Args) -> gym.Env:
    env = gym.make("robozoo/Arena-v0", opponent=args.opponent, action_type="discrete", actions="paper",
                   max_cycles=args.max_cycles, width=args.field, height=args.field,
                   gun_cooling_rate=args.gun_cooling_rate, reward="energy")
    return KnowledgeFrames(env)


class QNetwork(nn.Module):
    """The paper's CNN: 4x80x80 frames in, one Q-value per action out."""

    def __init__(self, n_actions: int):
        super().__init__()
        self.network = nn.Sequential(
            nn.Conv2d(4, 16, 8, stride=4), nn.ReLU(),
            nn.Conv2d(16, 32, 4, stride=2), nn.ReLU(),
            nn.Flatten(), nn.Linear(32 * 8 * 8, 256), nn.ReLU(),
            nn.Linear(256, n_actions),
        )

    def forward(self, x):
        return self.network(x / 255.0)


def linear_schedule(start_e: float, end_e: float, duration: int, t: int) -> float:
    slope = (end_e - start_e) / duration
    return max(slope * t + start_e, end_e)


class ReplayBuffer:
    def __init__(self, size: int, obs_shape, rng: np.random.Generator):
        self.obs = np.zeros((size, *obs_shape), dtype=np.uint8)
        self.next_obs = np.zeros((size, *obs_shape), dtype=np.uint8)
        self.actions = np.zeros(size, dtype=np.int64)
        self.rewards = np.zeros(size, dtype=np.float32)
        self.dones = np.zeros(size, dtype=np.float32)
        self.size, self.pos, self.full, self.rng = size, 0, False, rng

    def add(self, obs, next_obs, action, reward, done) -> None:
        i = self.pos
        self.obs[i], self.next_obs[i], self.actions[i], self.rewards[i], self.dones[i] = obs, next_obs, action, reward, done
        self.pos = (i + 1) % self.size
        self.full = self.full or self.pos == 0

    def sample(self, n: int):
        idx = self.rng.integers(0, self.size if self.full else self.pos, n)
        t = torch.from_numpy
        return (t(self.obs[idx]).float(), t(self.actions[idx]), t(self.rewards[idx]),
                t(self.next_obs[idx]).float(), t(self.dones[idx]))


def main(argv: list[str] | None = None) -> dict:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    for field, default in vars(Args()).items():
        kind = type(default) if default is not None else str
        parser.add_argument("--" + field.replace("_", "-"), type=kind, default=default)
    args = Args(**vars(parser.parse_args(argv)))

    random.seed(args.seed)
    np.random.seed(args.seed)
    torch.manual_seed(args.seed)
    torch.set_num_threads(1)
    env = make_env(args)
    n_actions = env.action_space.n
    q_network = QNetwork(n_actions)
    optimizer = torch.optim.Adam(q_network.parameters(), lr=args.learning_rate)
    target_network = QNetwork(n_actions)
    target_network.load_state_dict(q_network.state_dict())
    rb = ReplayBuffer(args.buffer_size, env.observation_space.shape, np.random.default_rng(args.seed))
    env.action_space.seed(args.seed)

    start_time = time.time()
    curve: list[tuple[int, float, float]] = []
    returns, wins = [], []
    episode_return = 0.0
    print(f"CleanRL-style DQN on frames vs {args.opponent}: {args.total_timesteps} steps")
    print(f"{'steps':>8} {'episodes':>8} {'return':>8} {'won':>5} {'time':>6}")
    obs, _ = env.reset(seed=args.seed)
    for global_step in range(args.total_timesteps):
        epsilon = linear_schedule(args.start_e, args.end_e, int(args.exploration_fraction * args.total_timesteps),
                                  global_step)
        if random.random() < epsilon:
            action = env.action_space.sample()
        else:
            with torch.no_grad():
                action = int(q_network(torch.from_numpy(obs[None]).float()).argmax(dim=1).item())
        next_obs, reward, terminated, truncated, info = env.step(action)
        episode_return += reward
        rb.add(obs, next_obs, action, reward, float(terminated))
        obs = next_obs
        if terminated or truncated:
            returns.append(episode_return)
            wins.append(info["won"])
            episode_return = 0.0
            if len(returns) % args.log_every == 0:
                block_r, block_w = returns[-args.log_every:], wins[-args.log_every:]
                curve.append((global_step + 1, float(np.mean(block_r)), 100.0 * float(np.mean(block_w))))
                print(f"{global_step + 1:>8} {len(returns):>8} {curve[-1][1]:>8.1f} {curve[-1][2]:>4.0f}% "
                      f"{time.time() - start_time:>5.0f}s")
            obs, _ = env.reset()

        if global_step > args.learning_starts and global_step % args.train_frequency == 0:
            s, a, r, s2, d = rb.sample(args.batch_size)
            with torch.no_grad():
                target_max, _ = target_network(s2).max(dim=1)
                td_target = r + args.gamma * target_max * (1 - d)
            old_val = q_network(s).gather(1, a[:, None]).squeeze(1)
            loss = F.mse_loss(td_target, old_val)
            optimizer.zero_grad()
            loss.backward()
            optimizer.step()
        if global_step % args.target_network_frequency == 0:
            for tp, qp in zip(target_network.parameters(), q_network.parameters()):
                tp.data.copy_(args.tau * qp.data + (1.0 - args.tau) * tp.data)
    env.close()
    if args.plot:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, ax = plt.subplots(figsize=(5, 3))
        ax.plot([c[0] for c in curve], [c[1] for c in curve])
        ax.set_xlabel("training steps")
        ax.set_ylabel("mean episodic return")
        ax.set_title(f"CleanRL DQN on frames vs {args.opponent}")
        fig.tight_layout()
        fig.savefig(args.plot)
        print(f"learning curve: {args.plot}")
    return {"curve": curve, "episodes": len(returns), "returns": returns, "wins": wins}


if __name__ == "__main__":
    main()
