"""Robocode ``.battle`` files (Java properties) in, Robocode ``-results`` files out.

Honoured keys: ``robocode.battleField.width``/``.height``, ``robocode.battle.numRounds``,
``robocode.battle.gunCoolingRate``, ``robocode.battle.rules.inactivityTime`` and
``robocode.battle.selectedRobots`` (``sample.Corners`` -> ``corners``). Other Robocode keys are
listed as ignored; keys Robocode does not know are an error.
"""
from __future__ import annotations

import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable, Iterable

DEFAULTS = {"width": 800, "height": 600, "rounds": 10, "gun_cooling_rate": 0.1, "inactivity_time": 450}
KEYS = {
    "robocode.battlefield.width": ("width", int),
    "robocode.battlefield.height": ("height", int),
    "robocode.battle.numrounds": ("rounds", int),
    "robocode.battle.guncoolingrate": ("gun_cooling_rate", float),
    "robocode.battle.rules.inactivitytime": ("inactivity_time", int),
}


class BattleFileError(ValueError):
    """A battle file that cannot be used; the message is one line."""


@dataclass
class BattleFile:
    path: str
    robots: list[str]                 # registry names, in the file's order
    width: int = 800
    height: int = 600
    rounds: int = 10
    gun_cooling_rate: float = 0.1
    inactivity_time: int = 450
    ignored: list[str] = field(default_factory=list)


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


def load(path: str | Path, known: Iterable[str] | Callable[[], Iterable[str]]) -> BattleFile:
    """Read a battle file; ``known`` is the registry's bot names."""
    p = Path(path)
    try:
        text = p.read_text(encoding="latin-1")
    except OSError as exc:
        raise BattleFileError(f"cannot read battle file {p}: {exc.strerror}") from None
    props = parse_properties(text)
    values = dict(DEFAULTS)
    ignored = []
    for key, raw in props.items():
        low = key.lower()
        if low in KEYS:
            attr, typ = KEYS[low]
            try:
                values[attr] = typ(raw)
            except ValueError:
                raise BattleFileError(f"{p}: {key}={raw!r} is not a valid {typ.__name__}") from None
        elif low == "robocode.battle.selectedrobots":
            continue
        elif low.startswith("robocode."):
            ignored.append(key)
        else:
            raise BattleFileError(f"{p}: unknown key '{key}' (a Robocode battle file has robocode.* keys)")
    selected = props.get("robocode.battle.selectedRobots") or next(
        (v for k, v in props.items() if k.lower() == "robocode.battle.selectedrobots"), "")
    names = [s for s in (x.strip() for x in selected.split(",")) if s]
    if len(names) < 2:
        raise BattleFileError(f"{p}: robocode.battle.selectedRobots must list at least two robots")
    known_names = list(known() if callable(known) else known)
    robots = []
    for n in names:
        r = robot_name(n, known_names)
        if r is None:
            raise BattleFileError(f"{p}: robot '{n}' has no robozoo counterpart; known bots: "
                                  f"{', '.join(sorted(known_names))}")
        robots.append(r)
    if values["width"] < 400 or values["height"] < 400:
        raise BattleFileError(f"{p}: battlefield {values['width']}x{values['height']} is below Robocode's 400x400")
    if values["rounds"] < 1:
        raise BattleFileError(f"{p}: robocode.battle.numRounds must be at least 1")
    return BattleFile(path=str(p), robots=robots, ignored=ignored, **values)
