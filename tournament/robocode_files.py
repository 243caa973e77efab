"""Robocode's file formats, read and written in one place: ``.battle`` files and ``-results`` files.

``.battle`` (Java properties): ``read_battle`` / ``load`` honour ``robocode.battleField.width`` /
``.height``, ``robocode.battle.numRounds``, ``robocode.battle.gunCoolingRate``,
``robocode.battle.rules.inactivityTime``, ``robocode.battle.selectedRobots`` (``sample.Corners``
-> ``corners``) and ``robocode.battle.initialPositions``; other Robocode keys are listed as
ignored, keys Robocode does not know are an error. ``battle_text`` writes one (the tournament's
``--battle-file`` reads what ``robozoo.tournament.robocode.battle`` hands to the real engine).

``-results``: ``results_text`` writes Robocode's table (the ``--results`` file of ``tournament
run``), ``parse_results`` reads it back (the real engine's output, in
``robozoo.tournament.robocode.battle``).
``tests/test_robocode_files.py`` round-trips both.
"""
from __future__ import annotations

import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable, Iterable, Sequence

from robozoo.arena.scoring import Score
from robozoo.arena.settings import BATTLE_FILE_ROUNDS, DEFAULT, MAX_FIELD, MIN_FIELD, check_positions

# robocode.battle.* key (lower case) -> (BattleFile attribute, type)
KEYS = {
    "robocode.battlefield.width": ("width", int),
    "robocode.battlefield.height": ("height", int),
    "robocode.battle.numrounds": ("rounds", int),
    "robocode.battle.guncoolingrate": ("gun_cooling_rate", float),
    "robocode.battle.rules.inactivitytime": ("inactivity_time", int),
}
DEFAULTS = {"width": DEFAULT.width, "height": DEFAULT.height, "rounds": BATTLE_FILE_ROUNDS,
            "gun_cooling_rate": DEFAULT.gun_cooling_rate, "inactivity_time": DEFAULT.inactivity_time}
# the score columns of a results line, in order, as robozoo's Score fields
SCORE_KEYS = ("survival", "last_survivor_bonus", "bullet_damage", "bullet_kill_bonus",
              "ram_damage", "ram_kill_bonus", "firsts", "seconds", "thirds")
RESULTS_COLUMNS = ["Robot Name", "    Total Score    ", "Survival", "Surv Bonus", "Bullet Dmg", "Bullet Bonus",
                   "Ram Dmg * 2", "Ram Bonus", " 1sts ", " 2nds ", " 3rds "]


class RobocodeFileError(ValueError):
    """A Robocode file that cannot be used; the message is one line."""


BattleFileError = RobocodeFileError


# ------------------------------------------------------------------------------------------------
# .battle files
# ------------------------------------------------------------------------------------------------

@dataclass
class BattleFile:
    path: str
    robots: list[str]                 # registry names, in the file's order
    width: int = DEFAULTS["width"]
    height: int = DEFAULTS["height"]
    rounds: int = DEFAULTS["rounds"]
    gun_cooling_rate: float = DEFAULTS["gun_cooling_rate"]
    inactivity_time: int = DEFAULTS["inactivity_time"]
    ignored: list[str] = field(default_factory=list)
    positions: list[tuple[float, float, float]] | None = None   # initialPositions (x, y, heading)


def parse_properties(text: str) -> dict[str, str]:
    """Java ``.properties`` parsing: ``key=value`` or ``key: value``, ``#``/``!`` comments,
    backslash line continuations."""
    props: dict[str, str] = {}
    lines = text.splitlines()
    i = 0
    while i < len(lines):
        line = lines[i].lstrip()
        i += 1
        if not line or line[0] in "#!":
            continue
        while line.endswith("\\") and not line.endswith("\\\\") and i < len(lines):
            line = line[:-1] + lines[i].lstrip()
            i += 1
        m = re.match(r"((?:\\.|[^=:\s])+)\s*[=:\s]\s*(.*)$", line)
        if m is None:
            props[line.strip()] = ""
            continue
        props[m.group(1).replace("\\", "")] = m.group(2).strip()
    return props


def robot_name(robocode_name: str, known: Iterable[str]) -> str | None:
    """Map a Robocode robot name (``sample.Corners``, ``sample.Corners 1.0``, ``my.Bot*``) to a
    registry name, or None."""
    known = {k.lower(): k for k in known}
    name = robocode_name.strip().split(" ")[0].rstrip("*")
    for candidate in (name, name.rsplit(".", 1)[-1]):
        if candidate.lower() in known:
            return known[candidate.lower()]
    return None


def robocode_class(name: str) -> str:
    """Registry name -> the Robocode class a battle file names (``corners`` -> ``sample.Corners``);
    a bot without a Robocode counterpart keeps its own name."""
    from robozoo.bots.table import BY_NAME
    row = BY_NAME.get(name)
    return row.robocode if row is not None and row.robocode else name


def parse_positions(text: str) -> list[tuple[float | None, float | None, float | None]]:
    """``"(x,y,h),(?,?,?)"``: Robocode's initialPositions, one group per robot in the file's order
    (headings in degrees). A ``?`` (or a value left out) is None: the arena draws it at random, once
    for the battle, as Robocode does."""
    groups = re.findall(r"\(([^)]*)\)", text)
    out = []
    for g in groups:
        values = [v.strip() for v in g.split(",")]
        if len(values) > 3:
            out = []
            break
        values += [""] * (3 - len(values))
        try:
            out.append(tuple(None if v in ("", "?") else float(v) for v in values))
        except ValueError:
            out = []
            break
    if not out:
        raise RobocodeFileError(f"bad initial positions {text!r}: write (x,y,heading),(x,y,heading) with "
                                f"numbers, or ? for a random one")
    return out  # type: ignore[return-value]


def format_positions(positions: Sequence[Sequence[float | None]]) -> str:
    return ",".join("(" + ",".join("?" if v is None else _num(v) for v in p) + ")" for p in positions)


def _num(v: float) -> str:
    return str(int(v)) if float(v).is_integer() else repr(float(v))


def read_battle(text: str, known: Iterable[str] | Callable[[], Iterable[str]], path: str = "<battle>") -> BattleFile:
    """Parse a battle file's text; ``known`` is the registry's bot names."""
    p = path
    props = parse_properties(text)
    values = dict(DEFAULTS)
    ignored = []
    positions = None
    for key, raw in props.items():
        low = key.lower()
        if low in KEYS:
            attr, typ = KEYS[low]
            try:
                values[attr] = typ(raw)
            except ValueError:
                raise RobocodeFileError(f"{p}: {key}={raw!r} is not a valid {typ.__name__}") from None
        elif low == "robocode.battle.selectedrobots":
            continue
        elif low == "robocode.battle.initialpositions" and raw.strip():
            try:
                positions = parse_positions(raw)
            except RobocodeFileError as exc:
                raise RobocodeFileError(f"{p}: {exc}") from None
        elif low.startswith("robocode."):
            ignored.append(key)
        else:
            raise RobocodeFileError(f"{p}: unknown key '{key}' (a Robocode battle file has robocode.* keys)")
    selected = next((v for k, v in props.items() if k.lower() == "robocode.battle.selectedrobots"), "")
    names = [s for s in (x.strip() for x in selected.split(",")) if s]
    if len(names) < 2:
        raise RobocodeFileError(f"{p}: robocode.battle.selectedRobots must list at least two robots")
    known_names = list(known() if callable(known) else known)
    robots = []
    for n in names:
        r = robot_name(n, known_names)
        if r is None:
            raise RobocodeFileError(f"{p}: robot '{n}' has no robozoo counterpart; known bots: "
                                    f"{', '.join(sorted(known_names))}")
        robots.append(r)
    for side in ("width", "height"):
        if not MIN_FIELD <= values[side] <= MAX_FIELD:
            raise RobocodeFileError(f"{p}: battlefield {values['width']}x{values['height']} is outside Robocode's "
                                    f"limits ({MIN_FIELD}..{MAX_FIELD} a side)")
    if values["rounds"] < 1:
        raise RobocodeFileError(f"{p}: robocode.battle.numRounds must be at least 1")
    if positions is not None and len(positions) > len(robots):
        raise RobocodeFileError(f"{p}: robocode.battle.initialPositions gives {len(positions)} positions "
                                f"for {len(robots)} robots: give one (x,y,heading) per robot")
    if positions is not None:
        try:
            positions = list(check_positions(positions, values["width"], values["height"]))
        except ValueError as exc:
            raise RobocodeFileError(f"{p}: robocode.battle.initialPositions: {exc}") from None
    return BattleFile(path=str(p), robots=robots, ignored=ignored, positions=positions, **values)


def load(path: str | Path, known: Iterable[str] | Callable[[], Iterable[str]]) -> BattleFile:
    """Read a battle file; ``known`` is the registry's bot names."""
    p = Path(path)
    try:
        text = p.read_text(encoding="latin-1")
    except OSError as exc:
        raise RobocodeFileError(f"cannot read battle file {p}: {exc.strerror}") from None
    return read_battle(text, known, str(p))


def battle_text(robots: Sequence[str], rounds: int, width: int = DEFAULT.width, height: int = DEFAULT.height,
                gun_cooling_rate: float = DEFAULT.gun_cooling_rate, inactivity_time: int = DEFAULT.inactivity_time,
                positions: str | Sequence[Sequence[float]] | None = None,
                comment: str = "Battle Properties (written by robozoo)") -> str:
    """A Robocode ``.battle`` file. ``robots`` are Robocode class names (``sample.Corners``) or
    registry names (mapped with ``robocode_class``); ``positions`` is initialPositions, as text
    or as (x, y, heading) triples."""
    classes = [r if "." in r else robocode_class(r) for r in robots]
    lines = [f"#{comment}",
             f"robocode.battleField.width={width}", f"robocode.battleField.height={height}",
             f"robocode.battle.numRounds={rounds}", f"robocode.battle.gunCoolingRate={gun_cooling_rate}",
             f"robocode.battle.rules.inactivityTime={inactivity_time}",
             f"robocode.battle.selectedRobots={','.join(classes)}"]
    if positions:
        text = positions if isinstance(positions, str) else format_positions(positions)
        lines.append(f"robocode.battle.initialPositions={text}")
    return "\n".join(lines) + "\n"


def write_battle(bf: BattleFile) -> str:
    """The text of ``bf`` as a battle file (``read_battle`` gives ``bf`` back)."""
    return battle_text(bf.robots, bf.rounds, bf.width, bf.height, bf.gun_cooling_rate, bf.inactivity_time,
                       bf.positions)


# ------------------------------------------------------------------------------------------------
# -results files
# ------------------------------------------------------------------------------------------------

def rounded(x: float) -> int:
    """Robocode's integer display: x + 0.5 truncated."""
    return int(x + 0.5)


def placement(i: int) -> str:
    """1st, 2nd, 3rd, 4th, ... 11th, 21st (Robocode's placement string)."""
    if 3 < i < 20:
        return f"{i}th"
    return f"{i}" + {1: "st", 2: "nd", 3: "rd"}.get(i % 10, "th")


def results_text(rows: Sequence[tuple[str, Score]], rounds: int) -> str:
    """Robocode's ``-results`` block for one battle (or a summed set): ``rows`` are (name, score)."""
    title = f"Results for {rounds} round" + ("s" if rounds > 1 else "")
    grand = sum(s.total for _n, s in rows)
    lines = [title, "".join(c + "\t" for c in RESULTS_COLUMNS)]
    ordered = sorted(rows, key=lambda r: -r[1].total)
    for i, (name, s) in enumerate(ordered):
        place = i + 1
        while place < len(ordered) and ordered[place][1].total == s.total:
            place += 1
        pct = f" ({round(100 * s.total / grand):d}%)" if grand else ""
        vals = [name, f"{rounded(s.total)}{pct}", rounded(s.survival), rounded(s.last_survivor_bonus),
                rounded(s.bullet_damage), rounded(s.bullet_kill_bonus), rounded(s.ram_damage),
                rounded(s.ram_kill_bonus), s.firsts, s.seconds, s.thirds]
        lines.append(f"{placement(place)}: " + "".join(f"{v}\t" for v in vals))
    return "\n".join(lines) + "\n"


_RESULT_LINE = re.compile(r"^\s*(\d+)\w*:\s*(.+?)\s*$")
_TITLE = re.compile(r"^Results for (\d+) rounds?\s*$")


def parse_results_blocks(text: str) -> list[tuple[int, list[dict]]]:
    """Every ``Results for N rounds`` block of a results file: (N, rows in rank order).

    A row: ``rank``, ``name``, ``total``, ``pct`` and the integer columns ``SCORE_KEYS``
    (line format, tab separated: ``RANK: name  total (pct%)  survival  survBonus  bulletDmg
    bulletBonus  ramDmg*2  ramBonus  1sts  2nds  3rds``).
    """
    blocks: list[tuple[int, list[dict]]] = []
    for line in text.splitlines():
        t = _TITLE.match(line.strip())
        if t:
            blocks.append((int(t.group(1)), []))
            continue
        cells = [c.strip() for c in line.split("\t")]
        cells = [c for c in cells if c != ""]
        if len(cells) < 11 or not re.match(r"^\d+\w*:", cells[0]):
            continue
        m = _RESULT_LINE.match(cells[0])
        tm = re.match(r"^(-?\d+)\s*(?:\((\d+)%\))?$", cells[1])
        if m is None or tm is None:
            raise RobocodeFileError(f"malformed Robocode results line: {line!r}")
        try:
            nums = [int(c) for c in cells[2:11]]
        except ValueError:
            raise RobocodeFileError(f"malformed Robocode results line: {line!r}") from None
        row = {"rank": int(m.group(1)), "name": m.group(2), "total": int(tm.group(1)),
               "pct": int(tm.group(2)) if tm.group(2) is not None else 0}
        row.update(zip(SCORE_KEYS, nums))
        if not blocks:
            blocks.append((0, []))
        blocks[-1][1].append(row)
    blocks = [b for b in blocks if b[1]]
    if not blocks:
        raise RobocodeFileError("no robot lines in the Robocode results file (did the battle run?)")
    return blocks


def parse_results(text: str) -> list[dict]:
    """The robot rows of a results file, in rank order (all blocks, one after the other)."""
    return [row for _n, rows in parse_results_blocks(text) for row in rows]
