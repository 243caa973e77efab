"""Ratings from maintained libraries: Glicko-2 (``glicko2``) for 1v1, OpenSkill Plackett-Luce for melee.

Battles are rated in schedule order, never in completion order, so a resumed or parallel run gets
the same ratings as a serial one.

* Glicko-2: one rating period per repetition of the schedule (every pairing plays once per
  period); a battle's outcome for a bot is its score share (own / (own + opponent's) total),
  which Glicko-2 accepts as a fractional result.
* OpenSkill: each melee battle is one match, ranked by total score.
"""
from __future__ import annotations

from collections import defaultdict

from robozoo.arena.results import BattleResult, share as score_share
from robozoo.tournament.schedule import BattleSpec

GLICKO2 = "glicko2"
OPENSKILL = "openskill-plackett-luce"


def rate(mode: str, names: list[str],
         results: list[tuple[BattleSpec, BattleResult]]) -> tuple[str, dict[str, tuple[float, float]]]:
    """``(system, {name: (rating, deviation)})`` for the given battles."""
    if mode == "melee":
        return OPENSKILL, openskill_ratings(names, results)
    return GLICKO2, glicko2_ratings(names, results)


def glicko2_ratings(names: list[str],
                    results: list[tuple[BattleSpec, BattleResult]]) -> dict[str, tuple[float, float]]:
    import glicko2

    players = {n: glicko2.Player() for n in names}
    periods: dict[int, list[tuple[str, str, float]]] = defaultdict(list)
    for spec, res in sorted(results, key=lambda sr: sr[0].index):
        t = res.totals
        a, b = res.names[0], res.names[1]
        sa, sb = t[a].total, t[b].total
        share = score_share(sa, sb)
        periods[spec.rep].append((a, b, share))
    for rep in sorted(periods):
        games: dict[str, tuple[list, list, list]] = {n: ([], [], []) for n in names}
        before = {n: (p.rating, p.rd) for n, p in players.items()}
        for a, b, share in periods[rep]:
            for me, other, out in ((a, b, share), (b, a, 1.0 - share)):
                games[me][0].append(before[other][0])
                games[me][1].append(before[other][1])
                games[me][2].append(out)
        for n, (r, rd, out) in games.items():
            if out:
                players[n].update_player(r, rd, out)
            else:
                players[n].did_not_compete()
    return {n: (float(p.rating), float(p.rd)) for n, p in players.items()}


def openskill_ratings(names: list[str],
                      results: list[tuple[BattleSpec, BattleResult]]) -> dict[str, tuple[float, float]]:
    from openskill.models import PlackettLuce

    model = PlackettLuce()
    current = {n: model.rating(name=n) for n in names}
    for spec, res in sorted(results, key=lambda sr: sr[0].index):
        t = res.totals
        order = list(res.names)
        teams = [[current[n]] for n in order]
        new = model.rate(teams, scores=[t[n].total for n in order])
        for n, team in zip(order, new):
            current[n] = team[0]
    return {n: (float(r.mu), float(r.sigma)) for n, r in current.items()}
