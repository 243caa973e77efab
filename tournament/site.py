"""A static web leaderboard, LiteRumble-style: ``tournament site DB --out DIR``.

``DB`` is a rumble file (``tournament rumble``) or a tournament database (``tournament run``; its
latest tournament, or ``--id``). The site is plain HTML and one stylesheet, no scripts and nothing
fetched from elsewhere:

* ``index.html``: the ranking table (APS, PWIN, survival, ANPP, vote, rating), each bot a link;
* ``bot/NAME.html``: one page a bot: its per-opponent APS and survival, its problem bots (the
  opponents it scores worst against) and its version history (fingerprints);
* ``pairing/A--B.html``: one page a pairing: its battles (seed, rounds, both scores, the winner),
  each linking to the HTML replay player (``robozoo.arena.replay_html``) where it was recorded
  (``tournament run --record``).

Every bot-made string (names, versions) is HTML-escaped.
"""
from __future__ import annotations

import html
import json
import re
import sqlite3
import time
from pathlib import Path

from robozoo.arena.results import share
from robozoo.tournament import tables

STYLE = """body{font-family:system-ui,sans-serif;margin:2em;color:#222}table{border-collapse:collapse}
th,td{border:1px solid #bbb;padding:.25em .6em}th{background:#eee}td.n{text-align:right}
a{color:#1a5fb4}h1{font-size:1.4em}"""


class SiteError(Exception):
    """Bad input for the site (one line)."""


def _slug(name: str) -> str:
    return re.sub(r"[^A-Za-z0-9_.-]+", "_", name) or "_"


def _page(title: str, body: str, depth: int = 0) -> str:
    up = "../" * depth
    return (f"<!doctype html><html><head><meta charset='utf-8'><title>{html.escape(title)}</title>"
            f"<link rel='stylesheet' href='{up}style.css'></head><body>"
            f"<p><a href='{up}index.html'>rankings</a></p><h1>{html.escape(title)}</h1>{body}</body></html>")


def _table(header: list[str], rows: list[list[str]], numeric_from: int = 2) -> str:
    head = "".join(f"<th>{html.escape(h)}</th>" for h in header)
    body = "".join("<tr>" + "".join(f"<td class='n'>{c}</td>" if i >= numeric_from else f"<td>{c}</td>"
                                    for i, c in enumerate(r)) + "</tr>" for r in rows)
    return f"<table><thead><tr>{head}</tr></thead><tbody>{body}</tbody></table>"


def load(db: str | Path, tid: str | None = None):
    """(title, leaderboard, [(spec, result)], versions {name: [rows]}, replays {battle index: bytes})."""
    path = Path(db)
    if not path.is_file():
        raise SiteError(f"no database at {path}: give a `tournament rumble --db` file or a `tournament run --db` file")
    names = {r[0] for r in sqlite3.connect(path).execute("SELECT name FROM sqlite_master WHERE type = 'table'")}
    if "rumble_bots" in names:
        from robozoo.tournament import rumble
        with rumble.Rumble(path) as r:
            cfg = {k: json.loads(v) for k, v in r.db.execute("SELECT key, value FROM rumble_settings")}
            per = max([1] + [int(k.rsplit("#", 1)[1]) + 1 for k in r.stored_keys()])
            wanted = r.wanted(cfg.get("seed", 0), per)
            results = r.results(wanted)
            participants = r.participant_rows()
            mode = "melee" if r.mode == "melee" else "round-robin"
        bots = [p["name"] for p in participants]
        lb = tables.build(mode, cfg.get("rounds", 0), cfg.get("seed", 0), bots, results)
        versions = {p["name"]: [p] for p in participants}
        return f"rumble {path.name}", lb, results, versions, {}
    if "tournaments" in names:
        from robozoo.tournament import session
        from robozoo.tournament.storage import Store
        with Store(path) as store:
            lb = session.leaderboard(store, tid)
            row = store.tournament(tid)
            results, _ = store.results(row["id"])
            replays = {i: blob for i, blob in store.db.execute(
                "SELECT idx, data FROM replays WHERE tournament = ?", (row["id"],))}
            created = store.db.execute("SELECT created FROM tournaments WHERE id = ?", (row["id"],)).fetchone()[0]
            versions = {e[0]: [{"spec": e[1], "fingerprint": e[2] if len(e) > 2 else "", "version": "",
                                "added": created, "updated": created}] for e in row["config"]["entrants"]}
        return f"tournament {row['id'][:12]} ({row['mode']})", lb, results, versions, replays
    raise SiteError(f"{path} holds neither a rumble nor tournaments (tables: {', '.join(sorted(names)[:5])})")


def write(db: str | Path, out: str | Path, tid: str | None = None) -> Path:
    """Write the site for ``db`` into ``out``; returns the path of its ``index.html``."""
    title, lb, results, versions, replays = load(db, tid)
    out = Path(out)
    (out / "bot").mkdir(parents=True, exist_ok=True)
    (out / "pairing").mkdir(exist_ok=True)
    (out / "style.css").write_text(STYLE)
    esc = html.escape
    bot_link = lambda n, depth=0: f"<a href='{'../' * depth}bot/{_slug(n)}.html'>{esc(n)}</a>"  # noqa: E731

    rows = sorted(lb.rows, key=lambda r: (-r.metrics.get("aps", 0.0), r.name))
    index_rows = [[str(i), bot_link(r.name), f"{r.metrics['aps']:.2f}", f"{r.metrics['pwin']:.2f}",
                   f"{r.metrics['survival_pct']:.2f}", f"{r.metrics['anpp']:.2f}", f"{r.metrics['vote']:.2f}",
                   f"{r.rating:.0f} ± {2 * r.rating_rd:.0f}", str(r.battles)] for i, r in enumerate(rows, 1)]
    pair_links = "".join(
        f"<li><a href='pairing/{_slug(a)}--{_slug(b)}.html'>{esc(a)} vs {esc(b)}</a> ({p.battles} battles)</li>"
        for p in lb.pairings for a, b in [p.bots])
    (out / "index.html").write_text(_page(title, _table(
        ["Rank", "Bot", "APS", "PWIN", "Survival %", "ANPP", "Vote", "Rating ± 2 RD", "Battles"], index_rows)
        + f"<h2>Pairings</h2><ul>{pair_links}</ul>"
        + f"<p>{len(results)} battles; written {time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}</p>"))

    by_pair: dict[tuple[str, str], list[tuple]] = {}
    for spec, res in sorted(results, key=lambda sr: sr[0].index):
        by_pair.setdefault(tuple(spec.pairing), []).append((spec, res))
    for p in lb.pairings:
        a, b = p.bots
        battle_rows = []
        for spec, res in by_pair.get((a, b), []) + by_pair.get((b, a), []):
            t = res.total_scores()
            winner = max(t, key=t.get) if len(set(t.values())) > 1 else "tie"
            link = "-"
            if spec.index in replays:
                from robozoo.arena import replay_html
                from robozoo.arena.replay import Replay
                name = f"replay-{spec.index}.html"
                replay_html.write_html(out / "pairing" / name, [Replay.from_bytes(replays[spec.index])])
                link = f"<a href='{name}'>replay</a>"
            battle_rows.append([str(spec.index), esc(" vs ".join(spec.labels)), str(spec.seed), str(len(res.rounds)),
                                f"{t.get(a, 0):.0f}", f"{t.get(b, 0):.0f}", esc(winner), link])
        body = _table(["Battle", "Start order", "Seed", "Rounds", f"{a} score", f"{b} score", "Winner", "Replay"],
                      battle_rows, numeric_from=2)
        (out / "pairing" / f"{_slug(a)}--{_slug(b)}.html").write_text(
            _page(f"{a} vs {b}", f"<p>{bot_link(a, 1)} against {bot_link(b, 1)}</p>" + body, depth=1))

    for r in lb.rows:
        me = r.name
        opp_rows = []
        for p in lb.pairings:
            if me not in p.bots:
                continue
            other = p.bots[1] if p.bots[0] == me else p.bots[0]
            aps = 100.0 * share(p.score[me].total, p.score[other].total)
            surv = 100.0 * p.score[me].firsts / max(1, p.rounds)
            link = f"<a href='../pairing/{_slug(p.bots[0])}--{_slug(p.bots[1])}.html'>{p.battles}</a>"
            opp_rows.append((aps, [bot_link(other, 1), f"{aps:.2f}", f"{surv:.2f}", link]))
        opp_rows.sort(key=lambda x: x[0])
        problems = (", ".join(row[0] for aps, row in opp_rows[:3] if aps < 50.0)
                    or "none (at least 50 APS against every bot)")
        hist = [[esc(v.get("spec", "")), esc(v.get("fingerprint", "") or "-"), esc(v.get("version", "") or "-"),
                 time.strftime("%Y-%m-%d %H:%M", time.gmtime(v.get("updated", 0)))] for v in versions.get(me, [])]
        body = (f"<p>APS {r.metrics['aps']:.2f}, rating {r.rating:.0f} ± {2 * r.rating_rd:.0f}, {r.battles} battles</p>"
                + "<h2>Against each opponent</h2>"
                + _table(["Opponent", "APS", "Survival %", "Battles"], [row for _, row in opp_rows], numeric_from=1)
                + f"<h2>Problem bots</h2><p class='problems'>{problems}</p>"
                + "<h2>Versions</h2>" + _table(["Spec", "Fingerprint", "Version", "Since"], hist, numeric_from=9))
        (out / "bot" / f"{_slug(me)}.html").write_text(_page(me, body, depth=1))
    return out / "index.html"

