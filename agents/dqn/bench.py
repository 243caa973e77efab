"""Bare torch benchmark: DQN updates/s of the paper's network on random minibatches.

    python -m agents.dqn.bench [--batch-size 32] [--threads 2] [--seconds 10]

This is the ceiling the training loop is measured against: the same network, batch, loss and
optimizer as ``agents.dqn.learner.Learner``, without replay sampling or battles.
"""
from __future__ import annotations

import argparse
import time

import torch
import torch.nn.functional as F

from agents.dqn.network import N_ACTIONS, QNetwork


def bare_update_rate(batch_size: int = 32, seconds: float = 5.0, dueling: bool = False,
                     double: bool = False, lr: float = 1e-4, n_actions: int = N_ACTIONS,
                     warmup: int = 5) -> float:
    """Updates per second of a plain DQN update loop on random uint8 inputs."""
    q = QNetwork(n_actions, dueling=dueling)
    target = QNetwork(n_actions, dueling=dueling)
    target.load_state_dict(q.state_dict())
    opt = torch.optim.Adam(q.parameters(), lr=lr)
    obs = torch.randint(0, 256, (batch_size, 4, 80, 80), dtype=torch.uint8)
    nxt = torch.randint(0, 256, (batch_size, 4, 80, 80), dtype=torch.uint8)
    act = torch.randint(0, n_actions, (batch_size,))
    rew = torch.randn(batch_size)

    def step() -> None:
        with torch.no_grad():
            if double:
                a = q(nxt).argmax(1, keepdim=True)
                nq = target(nxt).gather(1, a).squeeze(1)
            else:
                nq = target(nxt).max(1).values
            y = rew + 0.99 * nq
        pred = q(obs).gather(1, act.unsqueeze(1)).squeeze(1)
        loss = F.smooth_l1_loss(pred, y)
        opt.zero_grad(set_to_none=True)
        loss.backward()
        opt.step()

    for _ in range(warmup):
        step()
    n, t0 = 0, time.perf_counter()
    while time.perf_counter() - t0 < seconds:
        step()
        n += 1
    return n / (time.perf_counter() - t0)


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--batch-size", type=int, default=32)
    p.add_argument("--threads", type=int, default=2, help="torch intra-op threads")
    p.add_argument("--seconds", type=float, default=10.0)
    p.add_argument("--dueling", action="store_true")
    p.add_argument("--double", action="store_true")
    a = p.parse_args(argv)
    torch.set_num_threads(a.threads)
    rate = bare_update_rate(a.batch_size, a.seconds, a.dueling, a.double)
    print(f"bare torch DQN update: {rate:.1f} updates/s (batch {a.batch_size}, "
          f"{a.threads} threads, {1000.0 / rate:.2f} ms/update)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
