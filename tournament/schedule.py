"""What a tournament plays: its settings, its entrants and the list of battles with their seeds.

Battle seeds derive from the tournament seed and the battle's pairing and repetition only, so the
same arguments always give the same battles (and a resumed run finds the ones it already played).
"""
from __future__ import annotations

import hashlib
import json
from dataclasses import asdict, dataclass, field, fields
from itertools import combinations
from pathlib import Path

from robozoo.arena.rules import MAX_SKIPPED_TURNS
from robozoo.arena.settings import BOT_TIME_PER_ROUND_S, BattleSettings, check_positions

MODES = ("round-robin", "melee", "series")


class ScheduleError(ValueError):
    """A tournament that cannot be scheduled (too few bots, a bad mode); the message is one line."""


@dataclass(frozen=True)
class Settings(BattleSettings):
    """A tournament's settings: the battle settings (``robozoo.arena.settings``) every battle shares,
    plus its budgets (the per-tick budget, skipped turns, a bot's thinking time a round)."""

    turn_budget_ms: float | None = None
    max_skipped_turns: int = MAX_SKIPPED_TURNS
    bot_time_per_round_s: float | None = BOT_TIME_PER_ROUND_S
    # a .battle file's initialPositions: (x, y, heading) per start slot, None for its '?' (drawn once a battle)
    start_positions: tuple[tuple[float | None, float | None, float | None], ...] | None = None

    def __post_init__(self) -> None:
        super().__post_init__()         # the engine's limits (ValueError with the allowed range)
        if self.start_positions is not None:
            object.__setattr__(self, "start_positions", check_positions(self.start_positions, self.width, self.height))
        t = self.bot_time_per_round_s
        if t is not None and not (isinstance(t, (int, float)) and t == t and 0 < t < float("inf")):
            raise ValueError(f"--bot-time-per-round must be a positive number of seconds, got {t!r}")

    def battle_settings(self) -> BattleSettings:
        return BattleSettings(**{f.name: getattr(self, f.name) for f in fields(BattleSettings)})

    def battle_kwargs(self) -> dict:
        """Keyword arguments for ``robozoo.bots.battle.run_battle``."""
        return asdict(self)


@dataclass(frozen=True)
class Entrant:
    """One bot in a tournament: ``label`` names it in every table, ``spec`` is what the registry
    resolves, ``fingerprint`` a hash of its plugin code or learned weights (part of the id)."""

    label: str
    spec: str
    fingerprint: str = ""


@dataclass(frozen=True)
class BattleSpec:
    """One battle to play: which bots (in start order), under which labels, with which seed."""

    index: int                 # position in the schedule; tables always read battles in this order
    pairing: tuple[str, ...]   # labels of the pairing (in entry order), the key the tables group by
    group: str                 # the set of battles this one belongs to (pairing + variant)
    labels: tuple[str, ...]    # labels in start order for this battle
    bots: tuple[str, ...]      # registry specs in the same order
    rep: int                   # repetition of this pairing, 0-based
    seed: int

    def as_dict(self) -> dict:
        return {"index": self.index, "pairing": list(self.pairing), "group": self.group,
                "labels": list(self.labels),
                "bots": list(self.bots), "rep": self.rep, "seed": self.seed}

    @classmethod
    def from_dict(cls, d: dict) -> "BattleSpec":
        return cls(index=d["index"], pairing=tuple(d["pairing"]), group=d["group"],
                   labels=tuple(d["labels"]),
                   bots=tuple(d["bots"]), rep=d["rep"], seed=d["seed"])


@dataclass(frozen=True)
class Tournament:
    """A whole tournament: mode, entrants, settings, seed, and its battles."""

    mode: str
    entrants: tuple[Entrant, ...]
    settings: Settings
    seed: int
    battles_per_pairing: int
    battles: tuple[BattleSpec, ...] = field(default=())

    @property
    def labels(self) -> list[str]:
        return [e.label for e in self.entrants]

    def config(self) -> dict:
        """Everything that determines the results; its hash is the tournament's identity."""
        fps = {e.label: e.fingerprint for e in self.entrants if e.fingerprint}
        return {"mode": self.mode, "seed": self.seed, "battles_per_pairing": self.battles_per_pairing,
                "entrants": [[e.label, e.spec] for e in self.entrants],
                # plugin code and learned weights: a changed bot is a new tournament
                **({"fingerprints": fps} if fps else {}),
                "settings": _settings_identity(self.settings),
                "battles": hashlib.sha256(json.dumps([b.as_dict() for b in self.battles])
                                          .encode()).hexdigest()}

    @property
    def id(self) -> str:
        blob = json.dumps(self.config(), sort_keys=True).encode()
        return hashlib.sha256(blob).hexdigest()[:16]

    @property
    def total_rounds(self) -> int:
        return len(self.battles) * self.settings.rounds


def _settings_identity(settings: Settings) -> dict:
    """The settings as the tournament's id hashes them (no initial positions: the key is left out, so
    tournaments without them keep the ids they had before positions were a setting)."""
    d = asdict(settings)
    if d["start_positions"] is None:
        del d["start_positions"]
    return d


def derive_seed(seed: int, *parts: object) -> int:
    """A 31-bit battle seed from the tournament seed and a battle's identity (stable across runs)."""
    text = ":".join(["robozoo", str(seed), *map(str, parts)])
    return int.from_bytes(hashlib.sha256(text.encode()).digest()[:4], "big") & 0x7FFFFFFF


def label_for(spec: str) -> str:
    """The name a bot goes by in tables: a registry name as is, ``path/file.py:Class`` as ``Class``,
    ``exec:path/to/bot.py`` as ``bot``, ``wheel:PATH.whl[:NAME]`` as its bot's name."""
    from robozoo.bots import wheels
    if wheels.is_wheel_spec(spec):
        return wheels.bot_name(spec)
    if spec.startswith("exec:"):
        return Path(spec[5:].strip()).stem or spec
    if ":" in spec:
        return spec.rsplit(":", 1)[1]
    return spec


def _is_plugin_spec(spec: str) -> bool:
    return ":" in spec


def make_entrants(specs: list[str], fingerprints: dict[str, str] | None = None,
                  names: dict[str, str] | None = None) -> list[Entrant]:
    """Entrants for the given bot specs, with unique labels.

    Labels never collide, not even in case: a registry bot keeps its name, and a plugin whose
    class is named like a registry bot or like another plugin goes by its full spec (then by
    ``spec (2)``, ...). A bot listed more than once plays as that many robots, labelled as Robocode
    labels duplicates: ``walls (1)``, ``walls (2)``. ``fingerprints`` (spec -> hash) default to
    ``robozoo.bots.registry.fingerprint``. ``names`` (spec -> name) are the names plugins give
    themselves (an ``exec:`` program's hello), used as their labels where they are free.
    """
    from robozoo.bots.registry import BY_NAME, fingerprint
    names = {k: v for k, v in (names or {}).items() if v and v.isprintable() and len(v) <= 40}
    unique = list(dict.fromkeys(specs))
    taken = {s.lower() for s in unique if not _is_plugin_spec(s)} | set(BY_NAME)
    labels: dict[str, str] = {}
    for spec in unique:
        if not _is_plugin_spec(spec):
            labels[spec] = spec
    for spec in unique:
        if spec in labels:
            continue
        label = names.get(spec) or label_for(spec)
        if label.lower() in taken:
            label = spec
        base, k = label, 1
        while label.lower() in taken:
            k += 1
            label = f"{base} ({k})"
        taken.add(label.lower())
        labels[spec] = label
    fps = fingerprints if fingerprints is not None else {}
    seen: dict[str, int] = {}
    out = []
    for s in specs:
        label = labels[s]
        if specs.count(s) > 1:                 # Robocode: "sample.Walls (1)", "sample.Walls (2)"
            seen[s] = seen.get(s, 0) + 1
            label = f"{label} ({seen[s]})"
        out.append(Entrant(label, s, fps[s] if s in fps else fingerprint(s)))
    return out


def _spec_path(spec: str) -> str:
    """File plugins are passed to workers with an absolute path (workers may start elsewhere)."""
    from robozoo.bots import wheels
    if wheels.is_wheel_spec(spec):
        try:
            return wheels.canonical(spec)
        except wheels.WheelError:
            return spec
    if spec.startswith("exec:"):
        return f"exec:{Path(spec[5:].strip()).resolve()}"
    if ":" in spec:
        path, cls = spec.rsplit(":", 1)
        if path.endswith(".py"):
            return f"{Path(path).resolve()}:{cls}"
    return spec


def schedule(mode: str, entrants: list[Entrant], settings: Settings, seed: int = 0,
             battles: int = 1) -> Tournament:
    """Build a tournament's battle list.

    round-robin: every pair of bots, ``battles`` times each (start order alternates by repetition);
    melee: all bots together, ``battles`` times; series: exactly two bots, ``battles`` times.
    """
    if mode not in MODES:
        raise ScheduleError(f"unknown mode '{mode}'; choose one of: {', '.join(MODES)}")
    if battles < 1:
        raise ScheduleError(f"--battles must be at least 1 (got {battles})")
    if settings.rounds < 1:
        raise ScheduleError(f"--rounds must be at least 1 (got {settings.rounds})")
    n = len(entrants)
    if mode == "series" and n != 2:
        raise ScheduleError(f"series mode takes exactly two bots (got {n}: "
                            f"{', '.join(e.label for e in entrants)})")
    if n < 2:
        raise ScheduleError(f"a tournament needs at least two bots (got {n})")

    if mode == "melee":
        groups = [tuple(entrants)]
    else:
        groups = list(combinations(entrants, 2))

    specs: list[BattleSpec] = []
    for rep in range(battles):
        for group in groups:
            pairing = tuple(e.label for e in group)
            order = list(group)
            if mode != "melee" and rep % 2 == 1:
                order.reverse()
            specs.append(BattleSpec(
                index=len(specs), pairing=pairing, group="|".join(pairing),
                labels=tuple(e.label for e in order),
                bots=tuple(_spec_path(e.spec) for e in order), rep=rep,
                seed=derive_seed(seed, "|".join(pairing), rep)))
    return Tournament(mode=mode, entrants=tuple(entrants), settings=settings, seed=seed,
                      battles_per_pairing=battles, battles=tuple(specs))


def custom(name: str, groups: list[tuple[Entrant, ...]], counts: list[int], settings: Settings,
           seed: int = 0) -> Tournament:
    """A tournament of explicit groups, each played ``counts[i]`` times (used by the paper's t-test evaluation, tournament.ttest).

    A group may hold the same bot twice (self-play); its labels are made unique the way Robocode
    names duplicates: ``corners``, ``corners (1)``.
    """
    specs: list[BattleSpec] = []
    entrants: dict[str, Entrant] = {}
    for group, count in zip(groups, counts):
        labels: list[str] = []
        for e in group:
            label, k = e.label, 0
            while label in labels:
                k += 1
                label = f"{e.label} ({k})"
            labels.append(label)
            entrants.setdefault(e.label, e)
        key = "|".join(labels) + f"#{count}"
        for rep in range(count):
            specs.append(BattleSpec(
                index=len(specs), pairing=tuple(labels), group=key, labels=tuple(labels),
                bots=tuple(_spec_path(e.spec) for e in group), rep=rep,
                seed=derive_seed(seed, key, rep)))
    return Tournament(mode=name, entrants=tuple(entrants.values()), settings=settings, seed=seed,
                      battles_per_pairing=0, battles=tuple(specs))
