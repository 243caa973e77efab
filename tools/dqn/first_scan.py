"""When does the agent first see its rival, and how do its shots and turns go wrong?

    python -m tools.dqn.first_scan CHECKPOINT [--opponent sittingduck] [--rounds 16] [--epsilon 0.05] [--repeat]
    python -m tools.dqn.first_scan CHECKPOINT --battle-rounds 35 --rounds 1 --seed 202 --epsilon 0.2 --repeat

Plays battles of the ``dqn`` robot on ``CHECKPOINT`` (one round each, or ``--battle-rounds``, so
that it replays the very rounds of a ``compare`` battle) and prints, per round: whether it won, its decisions, the decision at which the rival was first scanned (the frames show a rival
only after its first scan), its shots, the shots fired before that first scan, the mean
distance of the other shots, how many of them were off target (the line of fire passes more
than 18 px, half a robot, from the rival's last known centre), and the share of decisions with
the rival behind (more than 90 degrees off the gun). With the paper's actions the radar turns
only with the body, so an agent that does not turn never sees its rival (``diagnosis.md``
sections 8 and 8.2).
"""
from __future__ import annotations

import argparse
import math

import numpy as np

from robozoo.agents.dqn.bot import DQNRobot, GreedyPolicy, default_policy
from robozoo.arena.rules import HALF_ROBOT   # a line of fire farther than this from the rival's centre misses it



class _Watched(GreedyPolicy):
    """The checkpoint's policy, logging (action, rival distance or None, gun heat, the rival's
    bearing from the gun in degrees or None) per decision."""

    robot: DQNRobot | None = None

    logs: list[list[tuple]]      # one log per round of the battle (first_scans starts each battle's)

    def begin_round(self, seed: int) -> None:
        super().begin_round(seed)
        self.log: list[tuple[int, float | None, float, float | None]] = []
        self.logs.append(self.log)

    def observe(self, frame, reward: float) -> int:
        a = super().observe(frame, reward)
        bot = self.robot
        seen = [e for e in bot.knowledge.enemies.values() if e.seen]
        dist = bearing = None
        if seen:
            dx, dy = seen[0].x - bot.x, seen[0].y - bot.y
            dist = math.hypot(dx, dy)
            bearing = (math.degrees(math.atan2(dx, dy)) - bot.gun_heading + 180.0) % 360.0 - 180.0
        self.log.append((a, dist, bot.gun_heat, bearing))
        return a


def first_scans(checkpoint: str, opponent: str = "sittingduck", rounds: int = 16, epsilon: float = 0.05,
                seed: int = 500, repeat: bool = False, battle_rounds: int = 1) -> list[dict]:
    """One record per round: ``rounds`` battles of ``battle_rounds`` rounds each, on battle seeds
    ``seed`` .. ``seed + rounds - 1``."""
    from robozoo.bots.battle import run_battle
    base = default_policy(checkpoint)
    # seed None: the draws follow each round's start position, so a round is the very round that
    # compare and tournaments play with the same battle seed and epsilon
    policy = _Watched(base.net, base.actions, epsilon=epsilon, obs=base.obs, seed=None,
                      opening_scan=base.opening_scan, repeat=repeat)
    fire = policy.actions.index("fire_1") if "fire_1" in policy.actions else None

    class Watched(DQNRobot):
        def run(self):
            policy.robot = self
            yield from super().run()

    Watched.policy = policy
    out = []
    for s in range(seed, seed + rounds):
        policy.logs = []
        r = run_battle([Watched, opponent], rounds=battle_rounds, seed=s, hang_timeout_s=0)
        for k, (log, result) in enumerate(zip(policy.logs, r.rounds), start=1):
            me = r.names[0]
            out.append({"seed": s, "round": k, "won": result.survivors == [me],
                        "ticks": result.ticks, **_round_record(log, fire)})
    return out


def _round_record(log: list[tuple], fire: int | None) -> dict:
    first = next((i for i, (_, d, _, _) in enumerate(log) if d is not None), None)
    shots = [(d, b) for a, d, heat, b in log if a == fire and heat == 0]
    aimed = [(d, b) for d, b in shots if d is not None]
    seen = [b for *_, b in log if b is not None]
    return {"decisions": len(log), "first_seen": first,
            "shots": len(shots), "blind_shots": len(shots) - len(aimed),
            "mean_shot_distance": float(np.mean([d for d, _ in aimed])) if aimed else None,
            "off_target_shots": sum(abs(b) >= 90 or d * math.sin(math.radians(abs(b))) > HALF_ROBOT
                                    for d, b in aimed),
            "behind_share": sum(abs(b) > 90 for b in seen) / len(seen) if seen else None}


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m tools.dqn.first_scan", description=__doc__.split("\n\n")[0],
                                formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    p.add_argument("checkpoint", help="a DQN checkpoint (dqn.pt) on the paper's actions")
    p.add_argument("--opponent", default="sittingduck", help="the rival (registry name)")
    p.add_argument("--rounds", type=int, default=16, help="battles to play")
    p.add_argument("--battle-rounds", type=int, default=1,
                   help="rounds per battle (35 replays the rounds of a 35-round compare battle)")
    p.add_argument("--lost-only", action="store_true", help="print only the rounds it lost")
    p.add_argument("--epsilon", type=float, default=0.05, help="random-action probability while playing")
    p.add_argument("--seed", type=int, default=500, help="battle seed of the first battle")
    p.add_argument("--repeat", action="store_true", help="hold each random action for a Zeta(2)-long run (the bot's --eval-repeat)")
    a = p.parse_args(argv)
    from robozoo.agents.dqn.learner import CheckpointError
    try:
        rows = first_scans(a.checkpoint, a.opponent, a.rounds, a.epsilon, a.seed, a.repeat, a.battle_rounds)
    except CheckpointError as exc:
        p.exit(2, f"error: {exc}\n")
    print("| battle seed | round | won | decisions | rival first seen at decision | shots | shots before it | "
          "mean distance of the others | off target | rival behind |")
    print("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |")
    for r in rows:
        if a.lost_only and r["won"]:
            continue
        dist = f"{r['mean_shot_distance']:.0f} px" if r["mean_shot_distance"] is not None else "-"
        seen = r["first_seen"] if r["first_seen"] is not None else "never"
        behind = f"{r['behind_share']:.0%}" if r["behind_share"] is not None else "-"
        print(f"| {r['seed']} | {r['round']} | {'yes' if r['won'] else 'no'} | {r['decisions']} | {seen} | {r['shots']} | "
              f"{r['blind_shots']} | {dist} | {r['off_target_shots']} | {behind} |")
    late = sum(1 for r in rows if r["first_seen"] is None or r["first_seen"] > 600)
    print(f"\nwon {sum(r['won'] for r in rows)} of {len(rows)} rounds; rival first seen after decision 600 or never in "
          f"{late}; {sum(r['blind_shots'] for r in rows)} of {sum(r['shots'] for r in rows)} shots fired blind")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
