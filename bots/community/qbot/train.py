"""Train qbot's Q-table by online Q-learning in real battles against the standard bots.

    tournament train qbot --battles 240 --rounds 5 --seed 1
    python -m robozoo.bots.community.train qbot --help

Battle i is fought against opponent i mod len(--opponents) with battle seed seed*100000+i; one
table is shared by all battles and updated after every decision. Epsilon decays linearly from
--epsilon-start to --epsilon-end. Writes the table to --out and the learning curve (score share
and round wins per battle) to <curve-dir>/qbot-curve.{csv,png}.
"""
from __future__ import annotations

import argparse

from robozoo.bots.battle import run_battle
from robozoo.bots.community.qbot.bot import PARAMS_FILE, QBot, QTable, load_table
from robozoo.bots.community.training import (Curve, add_common_flags, check_positive, parse_opponents,
                                     progress, run_trainer, score_share)

FIELDS = ("battle", "opponent", "rounds", "round_wins", "score", "score_share", "epsilon", "cells_visited")


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="tournament train qbot", description=__doc__.split("\n\n")[0],
                                formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    g = p.add_argument_group("Q-learning")
    g.add_argument("--battles", type=int, default=240, help="training battles")
    g.add_argument("--rounds", type=int, default=5, help="rounds per training battle")
    g.add_argument("--alpha", type=float, default=0.1, help="learning rate")
    g.add_argument("--gamma", type=float, default=0.9, help="discount per decision")
    g.add_argument("--epsilon-start", type=float, default=0.3, help="exploration at the first battle")
    g.add_argument("--epsilon-end", type=float, default=0.02, help="exploration at the last battle")
    g.add_argument("--decision-ticks", type=int, default=8, help="ticks each macro action is held")
    add_common_flags(p, "qbot", PARAMS_FILE)
    return p


def train(a: argparse.Namespace) -> QTable:
    """Run the training battles; returns the trained table (also written to ``a.out``)."""
    check_positive(battles=a.battles, rounds=a.rounds, alpha=a.alpha, decision_ticks=a.decision_ticks)
    opponents = parse_opponents(a.opponents)
    table = load_table(a.out) if a.resume else QTable()
    bot = type("qbot", (QBot,), {"table": table, "alpha": a.alpha, "gamma": a.gamma,
                                 "decision_ticks": a.decision_ticks})
    curve = Curve(a.curve_dir, "qbot", FIELDS)
    with progress(a.no_progress) as bar:
        task = bar.add_task("qbot", total=a.battles, info="")
        for i in range(a.battles):
            frac = i / max(1, a.battles - 1)
            bot.epsilon = a.epsilon_start + (a.epsilon_end - a.epsilon_start) * frac
            opp = opponents[i % len(opponents)]
            result = run_battle([bot, opp], rounds=a.rounds, seed=a.seed * 100000 + i)
            share, score, wins = score_share(result, "qbot")
            visited = sum(1 for row in table.visits if any(row))
            curve.add(battle=i + 1, opponent=opp, rounds=a.rounds, round_wins=wins, score=score,
                      score_share=share, epsilon=bot.epsilon, cells_visited=visited)
            bar.update(task, advance=1, info=f"vs {opp:12s} share {share:.2f} eps {bot.epsilon:.2f}")
    a.out.parent.mkdir(parents=True, exist_ok=True)
    a.out.write_text(table.to_json(trained_battles=a.battles, rounds=a.rounds, seed=a.seed,
                                   opponents=opponents) + "\n")
    curve.plot("battle", ["score_share"], "qbot: Q-learning against the standard bots",
               smooth=min(len(opponents), a.battles), ylabel="share of the battle score")
    return table


def main(argv: list[str] | None = None) -> int:
    """``tournament train qbot [flags]``; returns the exit code."""
    return run_trainer("qbot", build_parser, train, argv)


if __name__ == "__main__":
    raise SystemExit(main())
