"""The leaderboards: Robocode's results table and the RoboRumble view, from stored battles.

Robocode table: every score component summed over all of a bot's battles, ranked by total score.
RoboRumble view (computed per pairing of two bots; a melee battle counts for every pair in it):

* APS: a battle's percentage score is 100 * own / (own + opponent's) total; averaged within a
  pairing, then across the bot's pairings.
* PWIN: percentage of pairings won (pairing APS above 50; exactly 50 counts half).
* Survival %: 100 * rounds won (1sts) / rounds, per battle, averaged like APS.
* ANPP: per opponent, the bot's pairing APS normalised to the range of all bots' APS against
  that opponent (0 = worst, 100 = best, 50 when all are equal), averaged over opponents.
* Vote: each bot votes for the bot that scored the best APS against it (ties split the vote);
  Vote is the percentage of all votes a bot received.

95% confidence intervals come from a percentile bootstrap over battles (battles resampled within
each pairing), seeded by the tournament seed so tables are reproducible.
"""
from __future__ import annotations

import csv
import io
from collections import Counter, defaultdict
from dataclasses import dataclass, field
from itertools import combinations

import numpy as np

from robozoo.arena.results import BattleResult, share
from robozoo.arena.scoring import Score
from robozoo.tournament import ratings, robocode_files
from robozoo.tournament.schedule import BattleSpec

RUMBLE_METRICS = ("aps", "pwin", "survival_pct", "anpp", "vote")
BOOTSTRAP_SAMPLES = 400


@dataclass
class BotRow:
    name: str
    score: Score = field(default_factory=Score)
    battles: int = 0
    rounds: int = 0
    crashes: int = 0
    skipped_turns: int = 0
    rank: int = 0
    total_pct: float = 0.0
    metrics: dict[str, float] = field(default_factory=dict)
    ci95: dict[str, tuple[float, float]] = field(default_factory=dict)
    rating: float = 0.0
    rating_rd: float = 0.0


@dataclass
class PairingRow:
    bots: tuple[str, str]
    battles: int = 0
    rounds: int = 0
    score: dict[str, Score] = field(default_factory=dict)
    shares: dict[str, list[float]] = field(default_factory=dict)     # per battle, percent
    survival: dict[str, list[float]] = field(default_factory=dict)   # per battle, percent
    crashes: dict[str, int] = field(default_factory=dict)
    skipped_turns: dict[str, int] = field(default_factory=dict)

    def share(self, name: str) -> float:
        return float(np.mean(self.shares[name])) if self.shares[name] else 0.0


@dataclass
class Leaderboard:
    mode: str
    rounds: int
    seed: int
    rows: list[BotRow]
    pairings: list[PairingRow]
    rating_system: str
    failed_battles: list[dict] = field(default_factory=list)
    worker_retries: int = 0
    engine: str = "python"     # the engine that played the battles ("native" or "python"; "mixed" if both did)
    extra: dict = field(default_factory=dict)
    # bot -> [{"battle": index, "errors": [one line per crash], "log": its console}] for every battle
    # where the bot printed, warned or crashed (robozoo.bots.console; bounded per battle)
    consoles: dict = field(default_factory=dict)


def _pct(own: float, other: float) -> float:
    return 100.0 * share(own, other)


def build_pairings(results: list[tuple[BattleSpec, BattleResult]]) -> list[PairingRow]:
    """Group battles by pair of bots (every pair of a melee battle), in schedule order."""
    pairs: dict[tuple[str, str], PairingRow] = {}
    for spec, res in results:
        totals = res.totals
        order = list(spec.pairing)
        for a, b in combinations(order, 2):
            p = pairs.get((a, b))
            if p is None:
                p = pairs[(a, b)] = PairingRow(bots=(a, b), score={a: Score(), b: Score()},
                                               shares={a: [], b: []}, survival={a: [], b: []},
                                               crashes={a: 0, b: 0}, skipped_turns={a: 0, b: 0})
            p.battles += 1
            p.rounds += len(res.rounds)
            for me, other in ((a, b), (b, a)):
                p.score[me] += totals[me]
                p.shares[me].append(_pct(totals[me].total, totals[other].total))
                p.survival[me].append(100.0 * totals[me].firsts / max(1, len(res.rounds)))
                p.crashes[me] += int(res.crashes.get(me, 0))
                p.skipped_turns[me] += int(res.skipped_turns.get(me, 0))
    return list(pairs.values())


def rumble_metrics(names: list[str], pair_aps: dict[tuple[str, str], float],
                   pair_surv: dict[tuple[str, str], float]) -> dict[str, dict[str, float]]:
    """APS, PWIN, Survival %, ANPP and Vote from per-(bot, opponent) APS and survival."""
    opponents: dict[str, list[str]] = defaultdict(list)
    for (me, other) in pair_aps:
        opponents[me].append(other)
    faced_by: dict[str, list[str]] = defaultdict(list)   # opponent -> bots that met it
    for (me, other) in pair_aps:
        faced_by[other].append(me)
    votes = {n: 0.0 for n in names}
    for j, bots in faced_by.items():
        best = max(pair_aps[(k, j)] for k in bots)
        winners = [k for k in bots if pair_aps[(k, j)] == best]
        for k in winners:
            votes[k] += 1.0 / len(winners)
    voters = max(1, len(faced_by))
    out = {}
    for n in names:
        opp = opponents.get(n, [])
        if not opp:
            out[n] = {m: 0.0 for m in RUMBLE_METRICS}
            continue
        aps = [pair_aps[(n, j)] for j in opp]
        npp = []
        for j in opp:
            vals = [pair_aps[(k, j)] for k in faced_by[j]]
            lo, hi = min(vals), max(vals)
            npp.append(50.0 if hi == lo else 100.0 * (pair_aps[(n, j)] - lo) / (hi - lo))
        out[n] = {
            "aps": float(np.mean(aps)),
            "pwin": float(np.mean([1.0 if a > 50 else 0.5 if a == 50 else 0.0 for a in aps]) * 100),
            "survival_pct": float(np.mean([pair_surv[(n, j)] for j in opp])),
            "anpp": float(np.mean(npp)),
            "vote": 100.0 * votes[n] / voters,
        }
    return out


def _metrics_from_pairings(names, pairings, pick=None):
    pair_aps, pair_surv = {}, {}
    for i, p in enumerate(pairings):
        idx = None if pick is None else pick[i]
        for me, other in (p.bots, p.bots[::-1]):
            s = np.asarray(p.shares[me]); v = np.asarray(p.survival[me])
            if idx is not None:
                s, v = s[idx], v[idx]
            pair_aps[(me, other)] = float(s.mean())
            pair_surv[(me, other)] = float(v.mean())
    return rumble_metrics(names, pair_aps, pair_surv)


def build(mode: str, rounds: int, seed: int, names: list[str],
          results: list[tuple[BattleSpec, BattleResult]], failed: list[tuple[BattleSpec, str]] = (),
          worker_retries: int = 0, bootstrap: int = BOOTSTRAP_SAMPLES) -> Leaderboard:
    """Compute both tables, the ratings and the confidence intervals for a set of battles."""
    rows = {n: BotRow(name=n) for n in names}
    for spec, res in results:
        totals = res.totals
        for n in res.names:
            r = rows[n]
            r.score += totals[n]
            r.battles += 1
            r.rounds += len(res.rounds)
            r.crashes += int(res.crashes.get(n, 0))
            r.skipped_turns += int(res.skipped_turns.get(n, 0))
    grand = sum(r.score.total for r in rows.values())
    for r in rows.values():
        r.total_pct = 100.0 * r.score.total / grand if grand > 0 else 0.0

    pairings = build_pairings(results)
    point = _metrics_from_pairings(names, pairings)
    rng = np.random.default_rng(seed)
    samples: dict[str, dict[str, list[float]]] = {n: {m: [] for m in RUMBLE_METRICS} for n in names}
    if pairings:
        for _ in range(bootstrap):
            pick = [rng.integers(0, p.battles, p.battles) for p in pairings]
            m = _metrics_from_pairings(names, pairings, pick)
            for n in names:
                for k in RUMBLE_METRICS:
                    samples[n][k].append(m[n][k])
    for n, r in rows.items():
        r.metrics = point[n]
        r.ci95 = {k: ((float(np.percentile(v, 2.5)), float(np.percentile(v, 97.5))) if v else
                      (point[n][k], point[n][k])) for k, v in samples[n].items()}

    system, rated = ratings.rate(mode, names, results)
    for n, (rating, rd) in rated.items():
        rows[n].rating, rows[n].rating_rd = rating, rd

    ordered = sorted(rows.values(), key=lambda r: (-r.score.total, names.index(r.name)))
    for i, r in enumerate(ordered):
        place = i + 1   # Robocode gives tied robots the lower place
        while place < len(ordered) and ordered[place].score.total == r.score.total:
            place += 1
        r.rank = place
    return Leaderboard(mode=mode, rounds=rounds, seed=seed, rows=ordered, pairings=pairings,
                       rating_system=system,
                       failed_battles=[{"index": s.index, "bots": list(s.labels), "error": e}
                                       for s, e in failed],
                       worker_retries=worker_retries, engine=played_by(r for _, r in results),
                       consoles=consoles(results))


def consoles(results: list[tuple[BattleSpec, BattleResult]]) -> dict:
    """Each bot's console entries, battle by battle (see ``Leaderboard.consoles``)."""
    out: dict[str, list[dict]] = {}
    for spec, res in sorted(results, key=lambda sr: sr[0].index):
        for n in res.names:
            errors, log = res.errors.get(n, []), res.console.get(n, "")
            if errors or log:
                out.setdefault(n, []).append({"battle": spec.index, "errors": list(errors), "log": log})
    return out


def crash_summary(lb: Leaderboard) -> list[str]:
    """One line per bot that crashed: ``mybot crashed in 2 of 6 battles: ValueError: bad (at mybot.py:42)``."""
    lines = []
    battles = {r.name: r.battles for r in lb.rows}
    for name, entries in lb.consoles.items():
        crashed = [e for e in entries if e["errors"]]
        if not crashed:
            continue
        first = Counter(err for e in crashed for err in e["errors"]).most_common(1)[0][0]
        lines.append(f"{name} crashed in {len(crashed)} of {battles.get(name, len(crashed))} battles: {first}"
                     f" (`tournament show --bot {name} --log` shows its console)")
    return lines


def played_by(results) -> str:
    """The engine of a set of battles: "native" or "python", or "mixed" where both played."""
    engines = {res.engine for res in results}
    if len(engines) == 1:
        return engines.pop()
    if not engines:
        from robozoo.arena.engines import ENGINE
        return ENGINE
    return "mixed"


_rounded = robocode_files.rounded          # Robocode's integer display: x + 0.5 truncated
placement = robocode_files.placement       # 1st, 2nd, 3rd, 4th, ... 11th, 21st


# -- plain tables (header + rows of strings), shared by Markdown, CSV and the rich view ----------
ROBOCODE_HEADER = ["Rank", "Robot", "Total Score", "Survival", "Surv Bonus", "Bullet Dmg",
                   "Bullet Bonus", "Ram Dmg*2", "Ram Bonus", "1sts", "2nds", "3rds",
                   "crashes", "skipped_turns"]
RUMBLE_HEADER = ["Rank", "Robot", "APS [95% CI]", "PWIN [95% CI]", "Survival % [95% CI]",
                 "ANPP [95% CI]", "Vote [95% CI]", "Rating ± 2 RD", "Pairings"]


def robocode_rows(lb: Leaderboard) -> list[list[str]]:
    out = []
    for r in lb.rows:
        s = r.score
        out.append([placement(r.rank), r.name, f"{_rounded(s.total)} ({round(r.total_pct):d}%)",
                    str(_rounded(s.survival)), str(_rounded(s.last_survivor_bonus)),
                    str(_rounded(s.bullet_damage)), str(_rounded(s.bullet_kill_bonus)),
                    str(_rounded(s.ram_damage)), str(_rounded(s.ram_kill_bonus)),
                    str(s.firsts), str(s.seconds), str(s.thirds), str(r.crashes), str(r.skipped_turns)])
    return out


def rumble_rows(lb: Leaderboard) -> list[list[str]]:
    rows = sorted(lb.rows, key=lambda r: (-r.metrics.get("aps", 0.0), r.name))
    with_ci = has_intervals(lb)
    out = []
    for i, r in enumerate(rows, 1):
        cells = [str(i), r.name]
        for k in RUMBLE_METRICS:
            lo, hi = r.ci95[k]
            cells.append(f"{r.metrics[k]:.2f} [{lo:.2f}, {hi:.2f}]" if with_ci else f"{r.metrics[k]:.2f}")
        cells.append(f"{r.rating:.0f} ± {2 * r.rating_rd:.0f}" if lb.rating_system == "glicko2"
                     else f"{r.rating:.2f} ± {2 * r.rating_rd:.2f}")
        cells.append(str(sum(1 for p in lb.pairings if r.name in p.bots)))
        out.append(cells)
    return out


def has_intervals(lb: Leaderboard) -> bool:
    """Intervals over battles need two battles in every pairing (--battles 2 or more)."""
    return bool(lb.pairings) and min(p.battles for p in lb.pairings) >= 2


def rumble_header(lb: Leaderboard) -> list[str]:
    if has_intervals(lb):
        return RUMBLE_HEADER
    return [h.replace(" [95% CI]", "") for h in RUMBLE_HEADER]


def rumble_title(lb: Leaderboard) -> str:
    ci = "95% CI over battles" if has_intervals(lb) else "no CIs: use --battles 2 or more"
    return f"RoboRumble view ({ci}; rating: {lb.rating_system})"


def markdown(header: list[str], rows: list[list[str]]) -> str:
    """A GitHub-flavoured Markdown table."""
    esc = [[c.replace("|", "\\|") for c in row] for row in rows]
    lines = ["| " + " | ".join(header) + " |", "|" + "|".join("---" for _ in header) + "|"]
    lines += ["| " + " | ".join(row) + " |" for row in esc]
    return "\n".join(lines) + "\n"


def to_csv(header: list[str], rows: list[list[str]]) -> str:
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(header)
    w.writerows(rows)
    return buf.getvalue()


def robocode_csv(lb: Leaderboard) -> str:
    """The Robocode table as CSV with full-precision numbers (the Markdown one is rounded)."""
    header = ["rank", "robot", "total_score", "total_score_pct", "survival", "survival_bonus",
              "bullet_damage", "bullet_bonus", "ram_damage", "ram_bonus", "firsts", "seconds",
              "thirds", "crashes", "skipped_turns", "battles", "rounds"]
    rows = [[r.rank, r.name, f"{r.score.total:.4f}", f"{r.total_pct:.4f}", f"{r.score.survival:.4f}",
             f"{r.score.last_survivor_bonus:.4f}", f"{r.score.bullet_damage:.4f}",
             f"{r.score.bullet_kill_bonus:.4f}", f"{r.score.ram_damage:.4f}",
             f"{r.score.ram_kill_bonus:.4f}", r.score.firsts, r.score.seconds, r.score.thirds,
             r.crashes, r.skipped_turns, r.battles, r.rounds] for r in lb.rows]
    return to_csv(header, [[str(c) for c in row] for row in rows])


def rumble_csv(lb: Leaderboard) -> str:
    header = ["robot"]
    for k in RUMBLE_METRICS:
        header += [k, f"{k}_ci_low", f"{k}_ci_high"]
    header += ["rating", "rating_rd", "rating_system"]
    rows = []
    for r in sorted(lb.rows, key=lambda r: (-r.metrics.get("aps", 0.0), r.name)):
        row = [r.name]
        for k in RUMBLE_METRICS:
            row += [f"{r.metrics[k]:.4f}", f"{r.ci95[k][0]:.4f}", f"{r.ci95[k][1]:.4f}"]
        row += [f"{r.rating:.4f}", f"{r.rating_rd:.4f}", lb.rating_system]
        rows.append(row)
    return to_csv(header, rows)


def to_json(lb: Leaderboard) -> dict:
    """The ``--json`` document (schema in the README)."""
    bots = []
    for r in lb.rows:
        s = r.score
        bots.append({
            "name": r.name, "rank": r.rank,
            "total_score": s.total, "total_score_pct": r.total_pct,
            "survival": s.survival, "survival_bonus": s.last_survivor_bonus,
            "bullet_damage": s.bullet_damage, "bullet_bonus": s.bullet_kill_bonus,
            "ram_damage": s.ram_damage, "ram_bonus": s.ram_kill_bonus,
            "firsts": s.firsts, "seconds": s.seconds, "thirds": s.thirds,
            "aps": r.metrics["aps"], "pwin": r.metrics["pwin"],
            "survival_pct": r.metrics["survival_pct"], "anpp": r.metrics["anpp"],
            "vote": r.metrics["vote"],
            "ci95": {k: list(v) for k, v in r.ci95.items()},
            "rating": r.rating, "rating_rd": r.rating_rd,
            "crashes": r.crashes, "skipped_turns": r.skipped_turns,
            "battles": r.battles, "rounds": r.rounds,
        })
    pairings = []
    for p in lb.pairings:
        pairings.append({
            "bots": list(p.bots), "battles": p.battles, "rounds": p.rounds,
            "total_score": {n: p.score[n].total for n in p.bots},
            "firsts": {n: p.score[n].firsts for n in p.bots},
            "bullet_damage": {n: p.score[n].bullet_damage for n in p.bots},
            "ram_damage": {n: p.score[n].ram_damage for n in p.bots},
            "share": {n: p.share(n) for n in p.bots},
            "survival_pct": {n: float(np.mean(p.survival[n])) for n in p.bots},
            "crashes": dict(p.crashes), "skipped_turns": dict(p.skipped_turns),
        })
    doc = {"mode": lb.mode, "engine": lb.engine, "rounds": lb.rounds, "seed": lb.seed,
           "rating_system": lb.rating_system,
           "bots": bots, "pairings": pairings, "failed_battles": lb.failed_battles,
           "worker_retries": lb.worker_retries, "console": lb.consoles}
    doc.update(lb.extra)
    return doc


def results_file(lb_rows: list[BotRow], rounds: int) -> str:
    """Robocode's ``-results`` file format for one set of rows (one battle, or a summed set), with
    Robocode's robot names for the sample bots (``sample.Walls``, ``sample.Walls (2)``)."""
    return robocode_files.results_text([(robocode_label(r.name), r.score) for r in lb_rows], rounds)


def robocode_label(label: str) -> str:
    """A tournament label as Robocode names the robot: a sample bot by its class name."""
    from robozoo.bots.table import BY_NAME
    name, sep, rest = label.partition(" (")
    row = BY_NAME.get(name.lower())
    return (row.robocode + sep + rest) if row is not None and row.robocode else label


def battle_rows(res: BattleResult) -> list[BotRow]:
    """Rows for a single battle (for its Robocode results block)."""
    totals = res.totals
    return [BotRow(name=n, score=totals[n]) for n in res.names]


def from_json(doc: dict) -> Leaderboard:
    """Rebuild a Leaderboard from a ``--json`` document (for ``tournament show --json``)."""
    rows = []
    for b in doc["bots"]:
        s = Score(survival=b["survival"], last_survivor_bonus=b["survival_bonus"],
                  bullet_damage=b["bullet_damage"], bullet_kill_bonus=b["bullet_bonus"],
                  ram_damage=b["ram_damage"], ram_kill_bonus=b["ram_bonus"],
                  firsts=b["firsts"], seconds=b["seconds"], thirds=b["thirds"])
        rows.append(BotRow(name=b["name"], score=s, battles=b.get("battles", 0), rounds=b.get("rounds", 0),
                           crashes=b.get("crashes", 0), skipped_turns=b.get("skipped_turns", 0),
                           rank=b.get("rank", 0), total_pct=b.get("total_score_pct", 0.0),
                           metrics={k: b.get(k, 0.0) for k in RUMBLE_METRICS},
                           ci95={k: tuple(v) for k, v in b.get("ci95", {}).items()} or
                           {k: (b.get(k, 0.0), b.get(k, 0.0)) for k in RUMBLE_METRICS},
                           rating=b.get("rating", 0.0), rating_rd=b.get("rating_rd", 0.0)))
    pairings = []
    for p in doc.get("pairings", []):
        a, b = p["bots"]
        pr = PairingRow(bots=(a, b), battles=p["battles"], rounds=p["rounds"],
                        score={n: Score(bullet_damage=p["bullet_damage"][n], ram_damage=p["ram_damage"][n],
                                        firsts=p["firsts"][n]) for n in (a, b)},
                        shares={n: [p["share"][n]] for n in (a, b)})
        pairings.append(pr)
    return Leaderboard(mode=doc["mode"], rounds=doc["rounds"], seed=doc["seed"], rows=rows,
                       pairings=pairings, rating_system=doc.get("rating_system", ""),
                       failed_battles=doc.get("failed_battles", []),
                       worker_retries=doc.get("worker_retries", 0), engine=doc.get("engine", "python"),
                       consoles=doc.get("console", {}))
