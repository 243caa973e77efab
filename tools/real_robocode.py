"""The report ``leaderboards/real-robocode.md``: robozoo bots in real Robocode and in the arena.

``python -m tools.real_robocode --real runs/rr/paper.json [--real more.json ...] [--seeds 1,2]``
reads ``tournament robocode --json`` documents (the real-engine side: the bot through the bridge
against Robocode's own sample bots), plays the same pairings in the arena (same rounds; arena seeds
``--seeds``) and writes the side-by-side table: score share, round wins and bullet damage, with the
bridge's round trip per turn and skipped turns. A battle against a robot from a jar or a class
folder has no arena counterpart and is left out, with a note.
"""
from __future__ import annotations

import argparse
import json
import shlex
import statistics
import sys
from pathlib import Path
from typing import Sequence

from robozoo.arena.results import share
from robozoo.tournament.robocode.robots import SAMPLE_CLASSES
from tools.paths import curated

DEFAULT_REPORT = curated("real-robocode.md")


def real_rows(doc: dict) -> list[dict]:
    rows = []
    for p, extra in zip(doc["pairings"], doc["robocode"]):
        me, other = p["bots"]
        rows.append({"bot": me, "opponent": other.replace(" (sample)", ""), "rounds": p["rounds"],
                     "share": p["share"][me] / 100.0, "wins": p["firsts"][me], "opp_wins": p["firsts"][other],
                     "bullet": p["bullet_damage"][me], "opp_bullet": p["bullet_damage"][other],
                     "bridge": extra["bridge"], "wall_s": extra["wall_s"], "command": doc.get("command", "")})
    return rows


def arena_row(bot: str, opponent: str, rounds: int, seeds: Sequence[int]) -> dict:
    from robozoo.bots.battle import run_battle
    shares, wins, bullets, opp_bullets = [], [], [], []
    for s in seeds:
        res = run_battle([bot, opponent], rounds=rounds, seed=s)
        me, other = res.names
        t = res.totals
        shares.append(share(t[me].total, t[other].total))
        wins.append(t[me].firsts)
        bullets.append(t[me].bullet_damage)
        opp_bullets.append(t[other].bullet_damage)
    return {"share": statistics.mean(shares), "shares": shares, "wins": statistics.mean(wins),
            "bullet": statistics.mean(bullets), "opp_bullet": statistics.mean(opp_bullets)}


def render(rows: list[dict], arena: dict, seeds: Sequence[int], command: str) -> str:
    lines = ["# Robozoo bots in real Robocode and in the arena", "",
             f"Made with `{command}` from the real-engine documents of:", ""]
    for c in dict.fromkeys(r["command"] for r in rows):
        lines.append(f"    {c}")
    lines += ["", "Real Robocode: Debian's robocode 1.9.3.9 (OpenJDK 17), headless, `-DNOSECURITY=true`, "
              "`robocode.cpu.constant` pinned to 1 s, one battle per opponent (`-DRANDOMSEED` as in the "
              "command), the bot played through the Java bridge robot and the bot protocol "
              "(`tournament robocode`). Arena: `robozoo.bots.battle.run_battle`, seeds " + ",".join(map(str, seeds))
              + " (figures are means over those seeds). Shares are the bot's share of the pair's total "
              "score; wins are rounds won (1sts); bullet damage is the bot's (and the opponent's) over the battle. "
              "Robocode's results file rounds every component to an integer.", "",
              "| bot | opponent | rounds | share real | share arena | diff | wins real | wins arena | "
              "bullet dmg real (opp) | bullet dmg arena (opp) | round trip mean / p99 / max (us) | "
              "bot's own time (us) | skipped turns | real wall (s) |",
              "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        a = arena[_key(r)]
        b = r["bridge"]
        lines.append(f"| {r['bot']} | {r['opponent']} | {r['rounds']} | {r['share']:.3f} | {a['share']:.3f} | "
                     f"{r['share'] - a['share']:+.3f} | {r['wins']} | {a['wins']:.1f} | "
                     f"{r['bullet']:.0f} ({r['opp_bullet']:.0f}) | {a['bullet']:.0f} ({a['opp_bullet']:.0f}) | "
                     f"{b['rtt_us_mean']} / {b['rtt_us_p99']} / {b['rtt_us_max']} | {b['decide_us_mean']} | "
                     f"{b['skipped_turns']} | {r['wall_s']} |")
    lines.append("")
    for bot in dict.fromkeys(r["bot"] for r in rows):
        mine = [r for r in rows if r["bot"] == bot]
        diffs = [abs(r["share"] - arena[_key(r)]["share"]) for r in mine]
        lines.append(f"`{bot}`: mean |share diff| {statistics.mean(diffs):.3f} over {len(mine)} battles; "
                     f"{sum(r['bridge']['turns'] for r in mine)} bridged turns, "
                     f"{sum(r['bridge']['skipped_turns'] for r in mine)} skipped.")
    lines.append("")
    return "\n".join(lines)


def _key(row: dict) -> tuple[str, str, int]:
    return row["bot"], row["opponent"], row["rounds"]


def main(argv: Sequence[str] | None = None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    p = argparse.ArgumentParser(prog="python -m tools.real_robocode", description=__doc__.splitlines()[0])
    p.add_argument("--real", action="append", required=True, metavar="JSON",
                   help="a `tournament robocode --json` document (repeatable)")
    p.add_argument("--seeds", default="1", help="arena seeds, comma-separated (default 1)")
    p.add_argument("--out", default=str(DEFAULT_REPORT), help=f"report path (default {DEFAULT_REPORT})")
    p.add_argument("--notes", default=None, metavar="MD", help="a Markdown file appended to the report")
    a = p.parse_args(argv)
    seeds = [int(s) for s in a.seeds.split(",") if s.strip()]
    rows = [r for path in a.real for r in real_rows(json.loads(Path(path).read_text()))]
    for r in rows:
        if r["opponent"] not in SAMPLE_CLASSES:
            print(f"left out {r['bot']} vs {r['opponent']}: no sample bot, so no arena battle", file=sys.stderr)
    rows = [r for r in rows if r["opponent"] in SAMPLE_CLASSES]
    arena = {}
    for r in rows:
        if _key(r) not in arena:
            print(f"arena: {r['bot']} vs {r['opponent']} ...", file=sys.stderr)
            arena[_key(r)] = arena_row(r["bot"], r["opponent"], r["rounds"], seeds)
    text = render(rows, arena, seeds, "python -m tools.real_robocode " + " ".join(shlex.quote(x) for x in argv))
    if a.notes:
        text += "\n" + Path(a.notes).read_text()
    Path(a.out).write_text(text)
    print(f"wrote {a.out}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
