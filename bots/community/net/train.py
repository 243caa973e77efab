"""Train net's Q-network by Q-learning (replay buffer, target network) against the standard bots.

    tournament train net --battles 240 --rounds 5 --seed 1
    python -m robozoo.bots.community.train net --help

Battle i is fought against opponent i mod len(--opponents) with battle seed seed*100000+i.
Every decision stores a transition in a replay buffer and, once --learning-starts transitions are
in, takes --updates-per-decision SGD steps on minibatches of --batch-size (targets from a copy of
the network synchronised every --target-sync steps). Epsilon decays linearly over the battles.
Writes the weights to --out (npz) and the learning curve to <curve-dir>/net-curve.{csv,png}.
"""
from __future__ import annotations

import argparse

import numpy as np

from robozoo.bots.battle import run_battle
from robozoo.bots.community.net.bot import N_STATE, PARAMS_FILE, Net, QNet, load_net
from robozoo.bots.community.training import (Curve, add_common_flags, check_positive, parse_opponents,
                                     progress, run_trainer, score_share)

FIELDS = ("battle", "opponent", "rounds", "round_wins", "score", "score_share", "epsilon", "updates", "loss")


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="tournament train net", description=__doc__.split("\n\n")[0],
                                formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    g = p.add_argument_group("network and Q-learning")
    g.add_argument("--battles", type=int, default=240, help="training battles")
    g.add_argument("--rounds", type=int, default=5, help="rounds per training battle")
    g.add_argument("--hidden", type=int, default=16, help="hidden units (one tanh layer)")
    g.add_argument("--lr", type=float, default=0.01, help="SGD learning rate")
    g.add_argument("--gamma", type=float, default=0.9, help="discount per decision")
    g.add_argument("--epsilon-start", type=float, default=0.3, help="exploration at the first battle")
    g.add_argument("--epsilon-end", type=float, default=0.02, help="exploration at the last battle")
    g.add_argument("--buffer-size", type=int, default=20000, help="replay buffer capacity")
    g.add_argument("--batch-size", type=int, default=32, help="minibatch size")
    g.add_argument("--learning-starts", type=int, default=200, help="transitions before the first update")
    g.add_argument("--updates-per-decision", type=int, default=1, help="SGD steps per stored transition")
    g.add_argument("--target-sync", type=int, default=500, help="SGD steps between target-network copies")
    g.add_argument("--decision-ticks", type=int, default=8, help="ticks each macro action is held")
    add_common_flags(p, "net", PARAMS_FILE)
    return p


class Learner:
    """Replay buffer + minibatch Q-learning on a ``QNet``; called with every transition."""

    def __init__(self, net: QNet, a: argparse.Namespace, rng: np.random.Generator):
        self.net, self.target, self.a, self.rng = net, net.copy(), a, rng
        n = a.buffer_size
        self.s = np.zeros((n, N_STATE))
        self.s2 = np.zeros((n, N_STATE))
        self.act = np.zeros(n, dtype=np.int64)
        self.r = np.zeros(n)
        self.done = np.zeros(n)
        self.size = self.pos = self.updates = 0
        self.losses: list[float] = []

    def __call__(self, s, a, reward, s2, done) -> None:
        i = self.pos
        self.s[i], self.act[i], self.r[i], self.done[i] = s, a, reward, float(done)
        self.s2[i] = s if s2 is None else s2
        self.pos = (i + 1) % len(self.r)
        self.size = min(self.size + 1, len(self.r))
        if self.size < self.a.learning_starts:
            return
        for _ in range(self.a.updates_per_decision):
            idx = self.rng.integers(0, self.size, self.a.batch_size)
            q_next = self.target.q_values(self.s2[idx]).max(axis=1)
            targets = self.r[idx] + self.a.gamma * (1 - self.done[idx]) * q_next
            self.losses.append(self.net.sgd_step(self.s[idx], self.act[idx], targets, self.a.lr))
            self.updates += 1
            if self.updates % self.a.target_sync == 0:
                self.target = self.net.copy()


def train(a: argparse.Namespace) -> QNet:
    """Run the training battles; returns the trained network (also written to ``a.out``)."""
    check_positive(battles=a.battles, rounds=a.rounds, hidden=a.hidden, lr=a.lr, buffer_size=a.buffer_size,
                   batch_size=a.batch_size, target_sync=a.target_sync, decision_ticks=a.decision_ticks)
    opponents = parse_opponents(a.opponents)
    rng = np.random.default_rng(a.seed)
    net = load_net(a.out).copy() if a.resume else QNet.random(a.hidden, rng)
    learner = Learner(net, a, rng)
    bot = type("net", (Net,), {"model": net, "learner": learner, "decision_ticks": a.decision_ticks})
    curve = Curve(a.curve_dir, "net", FIELDS)
    with progress(a.no_progress) as bar:
        task = bar.add_task("net", total=a.battles, info="")
        for i in range(a.battles):
            bot.epsilon = a.epsilon_start + (a.epsilon_end - a.epsilon_start) * i / max(1, a.battles - 1)
            opp = opponents[i % len(opponents)]
            learner.losses.clear()
            result = run_battle([bot, opp], rounds=a.rounds, seed=a.seed * 100000 + i)
            share, score, wins = score_share(result, "net")
            loss = float(np.mean(learner.losses)) if learner.losses else float("nan")
            curve.add(battle=i + 1, opponent=opp, rounds=a.rounds, round_wins=wins, score=score,
                      score_share=share, epsilon=bot.epsilon, updates=learner.updates, loss=loss)
            bar.update(task, advance=1, info=f"vs {opp:12s} share {share:.2f} loss {loss:.3f}")
    a.out.parent.mkdir(parents=True, exist_ok=True)
    net.save(a.out, trained_battles=a.battles, rounds=a.rounds, seed=a.seed, updates=learner.updates)
    curve.plot("battle", ["score_share"], "net: Q-learning against the standard bots",
               smooth=min(len(opponents), a.battles), ylabel="share of the battle score")
    return net


def main(argv: list[str] | None = None) -> int:
    """``tournament train net [flags]``; returns the exit code."""
    return run_trainer("net", build_parser, train, argv)


if __name__ == "__main__":
    raise SystemExit(main())
