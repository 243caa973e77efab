"""A persistent rumble, RoboRumble-style: bots join over time, and each call plays only the
battles the rumble lacks. Two presets, as RoboRumble's: 1v1 (the default) and melee.

    tournament rumble --db runs/rumble.sqlite --bots corners,walls --rounds 35
    tournament rumble --db runs/rumble.sqlite --bots tracker          # plays tracker's pairings only
    tournament rumble --db runs/melee.sqlite --preset melee --bots corners,walls,spinbot,tracker

1v1: every pairing of two bots, ``--battles-per-pairing`` battles each (start order alternating).
Melee (``--preset melee``: battles of up to ``MELEE_BOTS`` = 10 bots on a 1000x1000 field, as
RoboRumble's melee rumble): every bot should be in ``--battles-per-pairing`` current battles; a
bot short of them gets a battle with the bots that have the fewest (ties drawn from the rumble's
seed and the bot's identity), so a new bot plays only battles of its own, and every pair of bots
in a melee battle counts as a pairing in the tables, as in LiteRumble.

The rumble's file holds its settings (rounds, field, seed: fixed by the first call), its
participants (name, spec, fingerprint, version, when added and updated) and every battle, each
stored the moment it ends, so killing a call at any point loses at most the battles then running.
A battle's identity is the sorted identities of its two bots (canonical name plus fingerprint of
the bot's code or weights) and its repetition: its seed and its start order come from that
identity and the rumble's seed alone, so the order of ``--bots``, the case of a name or an alias
(``sample.Walls``) never change a battle. A bot whose fingerprint changed (a new version) gets
its pairings played again; its old battles stay in the file, out of the rankings (in a melee rumble,
a battle is current while all of its bots are).
``--battles-per-pairing N`` tops every pairing up to N battles. The rankings are the tables of
every current battle: APS, PWIN, survival, ANPP, vote and Glicko-2 with intervals.
"""
from __future__ import annotations

import json
import os
import random
import sqlite3
import time
from collections import Counter
from dataclasses import dataclass
from itertools import combinations
from pathlib import Path

from robozoo.arena.results import BattleResult
from robozoo.tournament import tables
from robozoo.tournament.runner import Outcome, Runner
from robozoo.tournament.schedule import BattleSpec, Settings, _spec_path, derive_seed

SCHEMA = """
CREATE TABLE IF NOT EXISTS rumble_settings (key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE IF NOT EXISTS rumble_bots (
    name TEXT PRIMARY KEY,       -- canonical name (lower case): the bot's label in the tables
    spec TEXT NOT NULL,          -- what the registry resolves (the latest given)
    fingerprint TEXT NOT NULL,   -- hash of its plugin code or weights ("" for a sample bot)
    version TEXT NOT NULL,       -- its class's version attribute, or ""
    added REAL NOT NULL,
    updated REAL NOT NULL
);
CREATE TABLE IF NOT EXISTS rumble_battles (
    key TEXT PRIMARY KEY,        -- sorted bot identities and the repetition
    bots TEXT NOT NULL,          -- JSON: the two identities, sorted
    seed INTEGER NOT NULL,
    result TEXT NOT NULL,        -- JSON BattleResult, labelled with the bots' names
    finished REAL NOT NULL
);
"""


RUMBLE_MODES = ("1v1", "melee")
MELEE_BOTS = 10                 # bots in a melee battle (RoboRumble's melee rumble)
MELEE_FIELD = (1000, 1000)      # its battlefield


class RumbleError(Exception):
    """Bad input for a rumble (one line: the problem and the fix); nothing stored is lost."""


@dataclass(frozen=True)
class Participant:
    name: str
    spec: str
    fingerprint: str
    version: str = ""

    @property
    def identity(self) -> str:
        return f"{self.name}@{self.fingerprint}"


def canonical_name(spec: str) -> str:
    """A bot's rumble name: the registry's canonical name (``sample.Walls`` -> ``walls``), lower case."""
    from robozoo.bots.registry import bot_name
    return bot_name(spec).lower()


class Rumble:
    """One rumble file (see the module docstring)."""

    def __init__(self, path: str | Path):
        self.path = Path(path)
        if self.path.is_dir():
            raise RumbleError(f"--db {self.path} is a folder: give a file path, e.g. {self.path / 'rumble.sqlite'}")
        self.path.parent.mkdir(mode=0o700, parents=True, exist_ok=True)
        if not self.path.exists():
            os.close(os.open(self.path, os.O_CREAT | os.O_WRONLY, 0o600))
        try:
            self.db = sqlite3.connect(str(self.path), timeout=30)
            names = {r[0] for r in self.db.execute("SELECT name FROM sqlite_master WHERE type = 'table'")}
        except sqlite3.DatabaseError as exc:
            raise RumbleError(f"{self.path} is not an SQLite file ({exc}); it is left untouched: give another --db") from None
        if names and "rumble_bots" not in names:
            self.db.close()
            raise RumbleError(f"{self.path} is not a rumble file (tables: {', '.join(sorted(names)[:5])}); "
                              f"it is left untouched: give another --db")
        with self.db:
            self.db.executescript(SCHEMA)

    def close(self) -> None:
        self.db.close()

    def __enter__(self) -> "Rumble":
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    # -- settings ---------------------------------------------------------------------------------
    def settings(self, given: dict, defaults: dict) -> dict:
        """The rumble's settings: fixed by its first call (``given``, else ``defaults``); a later call that
        gives another value is refused."""
        stored = {k: json.loads(v) for k, v in self.db.execute("SELECT key, value FROM rumble_settings")}
        if stored:
            stored.setdefault("mode", "1v1")     # a rumble file from before the melee preset
        else:
            first = {k: given[k] if given.get(k) is not None else defaults[k] for k in defaults}
            with self.db:
                self.db.executemany("INSERT INTO rumble_settings VALUES (?, ?)",
                                    [(k, json.dumps(v)) for k, v in first.items()])
            return first
        for k, v in given.items():
            if v is not None and k in stored and stored[k] != v:
                raise RumbleError(f"this rumble plays {k}={stored[k]!r}, not {v!r} (fixed by its first call): "
                                  f"leave the flag out, or start another rumble with another --db")
        return stored

    @property
    def mode(self) -> str:
        """``1v1`` or ``melee`` (fixed by the first call)."""
        row = self.db.execute("SELECT value FROM rumble_settings WHERE key = 'mode'").fetchone()
        return json.loads(row[0]) if row else "1v1"

    # -- participants -------------------------------------------------------------------------------
    def join(self, participants: list[Participant]) -> list[str]:
        """Add or update participants; returns the names whose fingerprint changed (new versions)."""
        now, changed = time.time(), []
        with self.db:
            for p in participants:
                row = self.db.execute("SELECT fingerprint FROM rumble_bots WHERE name = ?", (p.name,)).fetchone()
                if row is None:
                    self.db.execute("INSERT INTO rumble_bots VALUES (?,?,?,?,?,?)",
                                    (p.name, p.spec, p.fingerprint, p.version, now, now))
                elif row[0] != p.fingerprint:
                    changed.append(p.name)
                    self.db.execute("UPDATE rumble_bots SET spec=?, fingerprint=?, version=?, updated=? WHERE name=?",
                                    (p.spec, p.fingerprint, p.version, now, p.name))
                else:
                    self.db.execute("UPDATE rumble_bots SET spec=? WHERE name=?", (p.spec, p.name))
        return changed

    def participants(self) -> list[Participant]:
        return [Participant(*r) for r in self.db.execute(
            "SELECT name, spec, fingerprint, version FROM rumble_bots ORDER BY name")]

    def participant_rows(self) -> list[dict]:
        return [{"name": r[0], "spec": r[1], "fingerprint": r[2], "version": r[3], "added": r[4], "updated": r[5]}
                for r in self.db.execute("SELECT name, spec, fingerprint, version, added, updated FROM rumble_bots "
                                         "ORDER BY added, name")]

    # -- battles ---------------------------------------------------------------------------------------
    def wanted(self, seed: int, per_pairing: int) -> list[BattleSpec]:
        """Every battle the current participants should have (``per_pairing`` a pairing, or in a
        melee rumble a bot), in a stable order."""
        if self.mode == "melee":
            current, todo = self._melee(seed, per_pairing)
            return current + todo
        specs = []
        for a, b in combinations(sorted(self.participants(), key=lambda p: p.identity), 2):
            ident = f"{a.identity}|{b.identity}"
            for rep in range(per_pairing):
                first, second = (a, b) if rep % 2 == 0 else (b, a)
                specs.append(BattleSpec(index=len(specs), pairing=(a.name, b.name), group=ident,
                                        labels=(first.name, second.name),
                                        bots=(_spec_path(first.spec), _spec_path(second.spec)), rep=rep,
                                        seed=derive_seed(seed, "rumble", ident, rep)))
        return specs

    def _melee(self, seed: int, per_bot: int) -> tuple[list[BattleSpec], list[BattleSpec]]:
        """A melee rumble's current stored battles, and the battles to play so that every bot is in
        ``per_bot`` current ones: a bot short of them joins the bots with the fewest (ties drawn
        from the rumble's seed and its identity) in a battle of up to ``MELEE_BOTS``."""
        bots = {p.identity: p for p in self.participants()}
        size = min(MELEE_BOTS, len(bots))
        current: list[BattleSpec] = []
        count: Counter = Counter()
        reps: Counter = Counter()
        for key, idents, bseed in self.db.execute("SELECT key, bots, seed FROM rumble_battles ORDER BY key"):
            members = json.loads(idents)
            reps["|".join(members)] += 1
            if all(i in bots for i in members):
                current.append(self._melee_spec(len(current), [bots[i] for i in members],
                                                int(key.rsplit("#", 1)[1]), bseed))
                count.update(members)
        todo: list[BattleSpec] = []
        for ident in sorted(bots):
            while count[ident] < per_bot:
                rng = random.Random(derive_seed(seed, "melee", ident, count[ident]))
                ties = {i: rng.random() for i in sorted(bots) if i != ident}
                others = sorted(ties, key=lambda i: (count[i], ties[i]))[:size - 1]
                members = sorted([ident, *others])
                group = "|".join(members)
                rep = reps[group]
                reps[group] += 1
                todo.append(self._melee_spec(len(current) + len(todo), [bots[i] for i in members], rep,
                                             derive_seed(seed, "rumble", group, rep)))
                count.update(members)
        return current, todo

    @staticmethod
    def _melee_spec(index: int, members: list[Participant], rep: int, seed: int) -> BattleSpec:
        names = tuple(p.name for p in members)
        return BattleSpec(index=index, pairing=names, group="|".join(p.identity for p in members),
                          labels=names, bots=tuple(_spec_path(p.spec) for p in members), rep=rep, seed=seed)

    def missing(self, seed: int, per_pairing: int) -> list[BattleSpec]:
        """The wanted battles the rumble does not hold yet."""
        have = self.stored_keys()
        return [s for s in self.wanted(seed, per_pairing) if self.key(s) not in have]

    @staticmethod
    def key(spec: BattleSpec) -> str:
        return f"{spec.group}#{spec.rep}"

    def stored_keys(self) -> set[str]:
        return {r[0] for r in self.db.execute("SELECT key FROM rumble_battles")}

    def save(self, spec: BattleSpec, result: BattleResult) -> None:
        with self.db:
            self.db.execute("INSERT OR REPLACE INTO rumble_battles VALUES (?,?,?,?,?)",
                            (self.key(spec), json.dumps(spec.group.split("|")), spec.seed,
                             json.dumps(result.as_dict()), time.time()))

    def results(self, specs: list[BattleSpec]) -> list[tuple[BattleSpec, BattleResult]]:
        rows = {k: r for k, r in self.db.execute("SELECT key, result FROM rumble_battles")}
        return [(s, BattleResult.from_dict(json.loads(rows[self.key(s)]))) for s in specs if self.key(s) in rows]


def play(rumble: Rumble, runner: Runner, settings: Settings, seed: int, per_pairing: int,
         live=None) -> tuple[tables.Leaderboard, int]:
    """Play the battles the rumble lacks (each stored as it ends); the rankings and how many were played."""
    todo = rumble.missing(seed, per_pairing)
    played = 0

    def on_outcome(o: Outcome) -> None:
        nonlocal played
        if o.result is not None:
            rumble.save(o.spec, o.result)
            played += 1
        if live is not None:
            live(o)

    if todo:
        runner.run(todo, settings, on_outcome)
    names = [p.name for p in rumble.participants()]
    wanted = rumble.wanted(seed, per_pairing)
    results = rumble.results(wanted)
    lb = tables.build("melee" if rumble.mode == "melee" else "round-robin", settings.rounds, seed, names, results)
    lb.extra = {"rumble": str(rumble.path), "rumble_mode": rumble.mode, "played": played, "battles": len(results),
                "battles_wanted": len(wanted), "battles_per_pairing": per_pairing,
                "participants": rumble.participant_rows()}
    return lb, played
