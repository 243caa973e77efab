"""When does the agent first see its rival, and how many of its shots are fired blind?

    python -m agents.dqn.first_scan CHECKPOINT [--opponent sittingduck] [--rounds 16] [--epsilon 0.05]

Plays one-round battles of the ``dqn`` robot on ``CHECKPOINT`` and prints, per round: whether it
won, its decisions, the decision at which the rival was first scanned (the frames show a rival
only after its first scan), its shots, the shots fired before that first scan, and the mean
distance of the other shots. With the paper's actions the radar turns only with the body, so an
agent that does not turn never sees its rival (``diagnosis.md`` section 8).
"""
from __future__ import annotations

import argparse
import math

import numpy as np

from agents.dqn.bot import DQNRobot, GreedyPolicy, default_policy


class _Watched(GreedyPolicy):
    """The checkpoint's policy, logging (action, rival distance or None, gun heat) per decision."""

    robot: DQNRobot | None = None

    def begin_round(self, seed: int) -> None:
        super().begin_round(seed)
        self.log: list[tuple[int, float | None, float]] = []

    def observe(self, frame, reward: float) -> int:
        a = super().observe(frame, reward)
        bot = self.robot
        seen = [e for e in bot.knowledge.enemies.values() if e.seen]
        dist = math.hypot(seen[0].x - bot.x, seen[0].y - bot.y) if seen else None
        self.log.append((a, dist, bot.gun_heat))
        return a


def first_scans(checkpoint: str, opponent: str = "sittingduck", rounds: int = 16, epsilon: float = 0.05,
                seed: int = 500) -> list[dict]:
    """One record per one-round battle (battle seeds ``seed`` .. ``seed + rounds - 1``)."""
    from bots.battle import run_battle
    base = default_policy(checkpoint)
    policy = _Watched(base.net, base.actions, epsilon=epsilon, obs=base.obs, seed=0,
                      opening_scan=base.opening_scan)
    fire = policy.actions.index("fire_1") if "fire_1" in policy.actions else None

    class Watched(DQNRobot):
        def run(self):
            policy.robot = self
            yield from super().run()

    Watched.policy = policy
    out = []
    for s in range(seed, seed + rounds):
        r = run_battle([Watched, opponent], rounds=1, seed=s, hang_timeout_s=0)
        log = policy.log
        first = next((i for i, (_, d, _) in enumerate(log) if d is not None), None)
        shots = [d for a, d, heat in log if a == fire and heat == 0]
        aimed = [d for d in shots if d is not None]
        out.append({"seed": s, "won": bool(r.round_wins(r.names[0])), "decisions": len(log), "first_seen": first,
                    "shots": len(shots), "blind_shots": len(shots) - len(aimed),
                    "mean_shot_distance": float(np.mean(aimed)) if aimed else None})
    return out


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m agents.dqn.first_scan", description=__doc__.split("\n\n")[0],
                                formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    p.add_argument("checkpoint", help="a DQN checkpoint (dqn.pt) on the paper's actions")
    p.add_argument("--opponent", default="sittingduck", help="the rival (registry name)")
    p.add_argument("--rounds", type=int, default=16, help="one-round battles to play")
    p.add_argument("--epsilon", type=float, default=0.05, help="random-action probability while playing")
    p.add_argument("--seed", type=int, default=500, help="battle seed of the first round")
    a = p.parse_args(argv)
    from agents.dqn.learner import CheckpointError
    try:
        rows = first_scans(a.checkpoint, a.opponent, a.rounds, a.epsilon, a.seed)
    except CheckpointError as exc:
        p.exit(2, f"error: {exc}\n")
    print("| battle seed | won | decisions | rival first seen at decision | shots | shots before it | mean distance of the others |")
    print("| --- | --- | --- | --- | --- | --- | --- |")
    for r in rows:
        dist = f"{r['mean_shot_distance']:.0f} px" if r["mean_shot_distance"] is not None else "-"
        seen = r["first_seen"] if r["first_seen"] is not None else "never"
        print(f"| {r['seed']} | {'yes' if r['won'] else 'no'} | {r['decisions']} | {seen} | {r['shots']} | "
              f"{r['blind_shots']} | {dist} |")
    late = sum(1 for r in rows if r["first_seen"] is None or r["first_seen"] > 600)
    print(f"\nwon {sum(r['won'] for r in rows)} of {len(rows)}; rival first seen after decision 600 or never in "
          f"{late}; {sum(r['blind_shots'] for r in rows)} of {sum(r['shots'] for r in rows)} shots fired blind")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
