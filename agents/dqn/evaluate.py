"""Evaluate a DQN checkpoint the way the paper's results are read: 1v1 battles against each bot.

    python -m agents.dqn.evaluate --checkpoint agents/dqn/checkpoints/dqn.pt \
        --opponents sittingduck,corners,walls,tracker,spinbot,ramfire --seeds 1,2,3 --rounds 35

For each opponent and seed: one battle of ``--rounds`` rounds; reported are the share of rounds
won, the share of battles won (higher total score, Robocode's ranking), and the score share
(dqn score / both scores), as mean and 95% interval over the seeds, plus a one-sample t-test of
the per-battle score shares against 0.5. Writes a Markdown table and a JSON file.
"""
from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np


class FaceFirePolicy:
    """Scripted reference on the aim action set: face the last scanned rival, fire, repeat."""

    def __init__(self) -> None:
        from agents.dqn.bot import AIM_ACTIONS
        self.actions = AIM_ACTIONS
        self.n = 0

    def begin_round(self, seed: int) -> None:
        self.n = 0

    def observe(self, frame, reward) -> int:
        self.n += 1
        return self.actions.index("face_enemy" if self.n % 2 else "fire_1")

    def finish(self, reward, done, won) -> None:
        pass


def evaluate(checkpoint: str, opponents: list[str], seeds: list[int], rounds: int,
             epsilon: float = 0.02, log=print, policy=None) -> dict:
    """Run the battles; returns {opponent: {per_battle: [...], summary...}}.

    ``checkpoint`` may be ``scripted:face-fire`` for the scripted reference policy; a ``policy``
    object, when given, plays instead of any checkpoint."""
    import torch
    from scipy import stats

    from agents.dqn.bot import DQNRobot, default_policy
    from bots.battle import run_battle

    torch.set_num_threads(1)
    if policy is None and checkpoint == "scripted:face-fire":
        policy = FaceFirePolicy()
    elif policy is None and checkpoint.startswith("tactics:"):
        from agents.dqn.tactics import FixedTactics
        policy = FixedTactics(checkpoint.split(":", 1)[1])
    elif policy is None:
        policy = default_policy(checkpoint)
        policy.epsilon = epsilon
    bot = type("dqn", (DQNRobot,), {"policy": policy})
    out: dict = {}
    for opp in opponents:
        rows = []
        for seed in seeds:
            t0 = time.perf_counter()
            res = run_battle([bot, opp], rounds=rounds, seed=seed)
            me, other = res.names
            tot = res.totals
            s, o = tot[me].total, tot[other].total
            wins = sum(1 for r in res.rounds if r.survivors == [me])
            losses = sum(1 for r in res.rounds if r.survivors == [other])
            rows.append({"seed": seed, "score": s, "opponent_score": o, "round_wins": wins,
                         "round_losses": losses, "rounds": len(res.rounds),
                         "battle_won": int(s > o), "score_share": s / (s + o) if s + o > 0 else 0.5,
                         "seconds": round(time.perf_counter() - t0, 1)})
            log(f"{opp} seed {seed}: dqn {s:.0f} - {o:.0f}, rounds won {wins}/{len(res.rounds)}")
        share = np.array([r["score_share"] for r in rows])
        winr = np.array([r["round_wins"] / r["rounds"] for r in rows])
        if len(share) > 1 and share.std() > 0:
            t = stats.ttest_1samp(share, 0.5, alternative="greater")
            p = float(t.pvalue)
        else:
            p = float("nan")
        # rounds are the units of the win-rate test: binomial test of rounds won vs 50%
        k = int(sum(r["round_wins"] for r in rows))
        n = int(sum(r["rounds"] for r in rows))
        p_rounds = float(stats.binomtest(k, n, 0.5, alternative="greater").pvalue)
        out[opp] = {"battles": rows, "round_win_rate": float(winr.mean()),
                    "battle_win_rate": float(np.mean([r["battle_won"] for r in rows])),
                    "score_share": float(share.mean()), "score_share_std": float(share.std(ddof=1)) if len(share) > 1 else 0.0,
                    "p_score_share_gt_half": p, "rounds_won": k, "rounds": n, "p_rounds_gt_half": p_rounds}
    return out


def markdown(results: dict, checkpoint: str, rounds: int, seeds: list[int]) -> str:
    lines = [f"Checkpoint `{checkpoint}`, {rounds}-round 1v1 battles, seeds {','.join(map(str, seeds))}.",
             "",
             "| opponent | rounds won | round win rate | battles won | score share (mean ± sd) | "
             "p (share > 0.5, t-test) | p (round wins > 50%, binomial) |",
             "| --- | --- | --- | --- | --- | --- | --- |"]
    for opp, r in results.items():
        lines.append(f"| {opp} | {r['rounds_won']}/{r['rounds']} | {100 * r['round_win_rate']:.1f}% | "
                     f"{sum(b['battle_won'] for b in r['battles'])}/{len(r['battles'])} | "
                     f"{r['score_share']:.3f} ± {r['score_share_std']:.3f} | "
                     f"{r['p_score_share_gt_half']:.2g} | {r['p_rounds_gt_half']:.2g} |")
    return "\n".join(lines) + "\n"


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description="Evaluate a DQN checkpoint in 1v1 battles.")
    p.add_argument("--checkpoint", default=None, help="default: the shipped agents/dqn/checkpoints/dqn.pt; "
                   "'scripted:face-fire' evaluates the scripted reference policy of the aim action set; "
                   "'tactics:random' or 'tactics:ACTION' a no-network reference on the tactics set")
    p.add_argument("--opponents", default="sittingduck,corners,walls,tracker,spinbot,ramfire")
    p.add_argument("--seeds", default="1,2,3")
    p.add_argument("--rounds", type=int, default=35)
    p.add_argument("--epsilon", type=float, default=0.02, help="the bot's exploration while evaluated")
    p.add_argument("--out", default=None, help="write results here (.md and .json)")
    a = p.parse_args(argv)
    from agents.dqn.bot import DEFAULT_CHECKPOINT
    from agents.dqn.learner import CheckpointError
    ckpt = a.checkpoint or str(DEFAULT_CHECKPOINT)
    seeds = [int(s) for s in a.seeds.split(",") if s.strip()]
    opps = [o.strip() for o in a.opponents.split(",") if o.strip()]
    try:
        res = evaluate(ckpt, opps, seeds, a.rounds, a.epsilon)
    except CheckpointError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    write_report(res, ckpt, a.rounds, seeds, a.out)
    return 0


def write_report(results: dict, label: str, rounds: int, seeds: list[int], out: str | None) -> None:
    """Print the Markdown table; with ``out``, also write OUT.md and OUT.json."""
    md = markdown(results, label, rounds, seeds)
    print(md)
    if out:
        path = Path(out)
        path.parent.mkdir(parents=True, exist_ok=True)
        path.with_suffix(".md").write_text(md)
        path.with_suffix(".json").write_text(json.dumps(results, indent=1))


if __name__ == "__main__":
    raise SystemExit(main())
