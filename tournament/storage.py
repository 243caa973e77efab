"""SQLite storage: every finished battle (spec, seed, per-round score components) as it finishes.

A battle is written in one transaction, so a run killed at any moment (even ``kill -9``) leaves
only whole battles behind; running the same tournament again plays just the missing ones.
"""
from __future__ import annotations

import json
import os
import sqlite3
import time
from pathlib import Path

from robozoo.arena.results import BattleResult
from robozoo.arena.scoring import PLACE_FIELDS, SCORE_FIELDS
from robozoo.tournament.schedule import BattleSpec

SCHEMA = f"""
CREATE TABLE IF NOT EXISTS tournaments (
    id TEXT PRIMARY KEY,
    mode TEXT NOT NULL,
    config TEXT NOT NULL,        -- JSON: mode, seed, entrants, settings
    schedule TEXT NOT NULL,      -- JSON: the list of battle specs
    command TEXT,
    created REAL NOT NULL,
    updated REAL NOT NULL
);
CREATE TABLE IF NOT EXISTS battles (
    tournament TEXT NOT NULL REFERENCES tournaments(id),
    idx INTEGER NOT NULL,
    spec TEXT NOT NULL,          -- JSON BattleSpec
    seed INTEGER NOT NULL,
    status TEXT NOT NULL,        -- 'done' or 'failed' (its worker died every try)
    result TEXT,                 -- JSON BattleResult (names are tournament labels)
    attempts INTEGER NOT NULL,
    wall_s REAL,
    error TEXT,
    finished REAL NOT NULL,
    PRIMARY KEY (tournament, idx)
);
CREATE TABLE IF NOT EXISTS round_scores (
    tournament TEXT NOT NULL,
    idx INTEGER NOT NULL,
    round INTEGER NOT NULL,
    robot TEXT NOT NULL,
    {", ".join(f"{f} REAL NOT NULL" for f in SCORE_FIELDS)},
    {", ".join(f"{f} INTEGER NOT NULL" for f in PLACE_FIELDS)},
    total REAL NOT NULL,
    ticks INTEGER NOT NULL,
    survived INTEGER NOT NULL,
    PRIMARY KEY (tournament, idx, round, robot)
);
CREATE TABLE IF NOT EXISTS replays (
    tournament TEXT NOT NULL,
    idx INTEGER NOT NULL,
    created REAL NOT NULL,
    data BLOB NOT NULL,          -- an robozoo.arena.replay file (tournament run --record; tournament replay)
    PRIMARY KEY (tournament, idx)
);
CREATE TABLE IF NOT EXISTS battle_faults (
    tournament TEXT NOT NULL,
    idx INTEGER NOT NULL,
    robot TEXT NOT NULL,
    crashes INTEGER NOT NULL,
    skipped_turns INTEGER NOT NULL,
    PRIMARY KEY (tournament, idx, robot)
);
"""


class StorageError(RuntimeError):
    """A database that cannot be opened or read; the message is one line."""


def _guarded(method):
    """Any failure of a damaged file (SQLite errors, a row that does not decode) becomes one
    StorageError line; nothing is deleted or rewritten, so what is stored stays as it was."""
    import functools

    @functools.wraps(method)
    def call(self, *args, **kwargs):
        try:
            return method(self, *args, **kwargs)
        except StorageError:
            raise
        except sqlite3.Error as exc:
            raise StorageError(f"{self.path} is damaged or not a tournament database ({exc}); "
                               f"its stored results are left as they are: repair it or give another --db") from None
        except (ValueError, KeyError, TypeError, IndexError, AttributeError) as exc:
            raise StorageError(f"{self.path} holds a row that does not decode ({type(exc).__name__}: "
                               f"{str(exc)[:120]}); the stored results are left as they are: repair it "
                               f"or give another --db") from None
    return call


class Store:
    """One SQLite file holding any number of tournaments."""

    def __init__(self, path: str | Path):
        self.path = Path(path)
        try:
            if self.path.parent and not self.path.parent.exists():
                self.path.parent.mkdir(mode=0o700, parents=True, exist_ok=True)
            if self.path.is_dir():
                raise StorageError(f"--db {self.path} is a folder: give a file path, e.g. {self.path / 'tournaments.sqlite'}")
            if not self.path.exists():        # private: readable and writable by its owner only
                os.close(os.open(self.path, os.O_CREAT | os.O_WRONLY, 0o600))
            self.db = sqlite3.connect(str(self.path), timeout=30)
            tables = {r[0] for r in self.db.execute("SELECT name FROM sqlite_master WHERE type = 'table'")}
            if tables and "tournaments" not in tables:
                self.db.close()
                raise StorageError(f"{self.path} is an SQLite file of something else (tables: "
                                   f"{', '.join(sorted(tables)[:5])}); it is left untouched: give another --db")
            old_mask = os.umask(0o077)        # the -wal and -shm files SQLite makes next to it, too
            try:
                self.db.execute("PRAGMA journal_mode=WAL")
            finally:
                os.umask(old_mask)
            self.db.execute("PRAGMA synchronous=NORMAL")
            self.db.executescript(SCHEMA)
            self.db.execute("SELECT id, mode, config, schedule, command, created, updated FROM tournaments LIMIT 0")
            self.db.execute("SELECT tournament, idx, spec, seed, status, result, attempts, wall_s, error, finished "
                            "FROM battles LIMIT 0")
        except (sqlite3.Error, OSError) as exc:
            raise StorageError(f"cannot open tournament database {self.path}: {exc}; its contents are "
                               f"left as they are") from None

    def close(self) -> None:
        self.db.close()

    def __enter__(self) -> "Store":
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    # -- tournaments ------------------------------------------------------------------------
    @_guarded
    def register(self, tid: str, mode: str, config: dict, battles: list[BattleSpec],
                 command: str | None = None) -> None:
        """Record a tournament (once; a rerun of the same one keeps its first row)."""
        now = time.time()
        with self.db:
            self.db.execute(
                "INSERT OR IGNORE INTO tournaments VALUES (?,?,?,?,?,?,?)",
                (tid, mode, json.dumps(config), json.dumps([b.as_dict() for b in battles]),
                 command, now, now))

    @_guarded
    def tournament(self, tid: str | None = None) -> dict:
        """A stored tournament's row (the most recently updated one when ``tid`` is None)."""
        try:
            if tid is None:
                row = self.db.execute("SELECT id, mode, config, schedule, command FROM tournaments "
                                      "ORDER BY updated DESC LIMIT 1").fetchone()
            else:
                row = self.db.execute("SELECT id, mode, config, schedule, command FROM tournaments "
                                      "WHERE id = ? OR id LIKE ?", (tid, tid + "%")).fetchone()
        except sqlite3.Error as exc:
            raise StorageError(f"cannot read {self.path}: {exc}") from None
        if row is None:
            which = f"tournament '{tid}'" if tid else "any tournament"
            raise StorageError(f"{self.path} holds no {which}; run `tournament run ... --db {self.path}` first")
        cfg = json.loads(row[2])
        for key in ("mode", "seed", "entrants", "settings", "battles_per_pairing"):
            cfg[key]   # a config without them cannot make tables (KeyError: one line, see _guarded)
        return {"id": row[0], "mode": row[1], "config": cfg,
                "schedule": [BattleSpec.from_dict(d) for d in json.loads(row[3])], "command": row[4]}

    @_guarded
    def list_tournaments(self) -> list[dict]:
        """Every stored tournament, the latest first: its ``id``, ``mode``, ``seed``, ``bots`` (labels),
        ``created`` and ``updated`` (Unix times), ``done`` and ``total`` battles."""
        rows = self.db.execute(
            "SELECT t.id, t.mode, t.config, t.schedule, t.created, t.updated, "
            "(SELECT COUNT(*) FROM battles b WHERE b.tournament = t.id AND b.status = 'done') "
            "FROM tournaments t ORDER BY t.updated DESC").fetchall()
        out = []
        for tid, mode, config, sched, created, updated, done in rows:
            cfg = json.loads(config)
            out.append({"id": tid, "mode": mode, "seed": cfg.get("seed"),
                        "bots": [e[0] if isinstance(e, list) else e for e in cfg.get("entrants", [])],
                        "created": created, "updated": updated, "done": done, "total": len(json.loads(sched))})
        return out

    # -- battles ----------------------------------------------------------------------------
    @_guarded
    def done(self, tid: str) -> set[int]:
        """Indices of battles finished for a tournament (failed ones are tried again on a rerun)."""
        return {r[0] for r in self.db.execute(
            "SELECT idx FROM battles WHERE tournament = ? AND status = 'done'", (tid,))}

    @_guarded
    def save(self, tid: str, spec: BattleSpec, result: BattleResult, attempts: int = 1,
             wall_s: float | None = None, replay: bytes | None = None) -> None:
        """Store one finished battle with its per-round components (and its replay), atomically."""
        now = time.time()
        with self.db:
            self.db.execute("INSERT OR REPLACE INTO battles VALUES (?,?,?,?,?,?,?,?,?,?)",
                            (tid, spec.index, json.dumps(spec.as_dict()), spec.seed, "done",
                             json.dumps(result.as_dict()), attempts, wall_s, None, now))
            rows = []
            for r_i, rnd in enumerate(result.rounds):
                for name, s in rnd.scores.items():
                    rows.append((tid, spec.index, r_i, name,
                                 *(getattr(s, f) for f in SCORE_FIELDS),
                                 *(getattr(s, f) for f in PLACE_FIELDS),
                                 s.total, rnd.ticks, int(name in rnd.survivors)))
            marks = ",".join("?" * (4 + len(SCORE_FIELDS) + len(PLACE_FIELDS) + 3))
            self.db.executemany(f"INSERT OR REPLACE INTO round_scores VALUES ({marks})", rows)
            self.db.executemany(
                "INSERT OR REPLACE INTO battle_faults VALUES (?,?,?,?,?)",
                [(tid, spec.index, n, int(result.crashes.get(n, 0)), int(result.skipped_turns.get(n, 0)))
                 for n in result.names])
            if replay is not None:
                self.db.execute("INSERT OR REPLACE INTO replays VALUES (?,?,?,?)",
                                (tid, spec.index, now, sqlite3.Binary(replay)))
            self.db.execute("UPDATE tournaments SET updated = ? WHERE id = ?", (now, tid))

    @_guarded
    def save_failed(self, tid: str, spec: BattleSpec, attempts: int, error: str) -> None:
        """Record a battle given up on (its worker died on every try), so the tables can say so."""
        now = time.time()
        with self.db:
            self.db.execute("INSERT OR REPLACE INTO battles VALUES (?,?,?,?,?,?,?,?,?,?)",
                            (tid, spec.index, json.dumps(spec.as_dict()), spec.seed, "failed",
                             None, attempts, None, error, now))
            self.db.execute("UPDATE tournaments SET updated = ? WHERE id = ?", (now, tid))

    @_guarded
    def results(self, tid: str) -> tuple[list[tuple[BattleSpec, BattleResult]], list[tuple[BattleSpec, str]]]:
        """Finished battles in schedule order, and the failed ones with their error."""
        done, failed = [], []
        for spec, status, result, error in self.db.execute(
                "SELECT spec, status, result, error FROM battles WHERE tournament = ? ORDER BY idx", (tid,)):
            s = BattleSpec.from_dict(json.loads(spec))
            if status == "done":
                done.append((s, BattleResult.from_dict(json.loads(result))))
            else:
                failed.append((s, error or "failed"))
        return done, failed

    @_guarded
    def attempts(self, tid: str) -> int:
        """Total battle attempts beyond the first (worker deaths that forced a re-run)."""
        row = self.db.execute("SELECT COALESCE(SUM(attempts - 1), 0) FROM battles WHERE tournament = ?",
                              (tid,)).fetchone()
        return int(row[0])
