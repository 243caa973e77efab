"""The robots real Robocode plays beside a bridged robozoo bot, and their names.

A ``RealRobot`` is one of Robocode's sample robots, named as robozoo names the bot that ports it
(``robozoo.bots.table``: ``walls`` is ``sample.Walls``; ``sample.Walls`` and ``sample.Walls 1.0``
work too), or any robot class in a jar or in a folder of compiled classes, named
``PATH:pkg.Bot`` (``parse_robot`` checks that the class is there, in one line if not).
``install`` puts the jars and class folders where the engine loads robots from, the working
folder's ``robots/``: Robocode loads a jar's robot through its ``pkg/Bot.properties``
(``robot.classname=pkg.Bot``), and a class folder's as a development robot (``pkg.Bot*``).
``robozoo_name`` maps a name as Robocode writes it (``sample.Walls``, ``sample.Walls 1.0``,
``my.Bot 1.2*``, ``sample.Walls (2)``) back to robozoo's.
"""
from __future__ import annotations

import hashlib
import re
import shutil
import zipfile
from dataclasses import dataclass
from pathlib import Path
from typing import Mapping, Sequence

from robozoo.bots import table
from robozoo.tournament import robocode_files
from robozoo.tournament.robocode.engine import EngineError

SAMPLE_CLASSES = {r.name: r.robocode for r in table.BOTS if r.robocode}   # robozoo name -> Robocode class
CLASS_TO_BOT = {v: k for k, v in SAMPLE_CLASSES.items()}
BRIDGE_PACKAGE = "robozoo"     # the bridge robot's Java package (bridge.py, java/robozoo/)

# a robot as Robocode names it: class, an optional version, '*' for a development (class-folder)
# robot, and ' (n)' for the n-th copy in one battle
_NAME = re.compile(r"^(?P<cls>[^\s*]+)\*?(?:\s+(?P<version>[^\s(]+?)\*?)?(?P<copy>\s+\(\d+\))?$")


def robozoo_name(robocode_name: str, names: Mapping[str, str] = CLASS_TO_BOT) -> str:
    """``sample.Walls`` -> ``walls``, ``sample.Walls (1)`` -> ``walls (1)``; ``names`` maps Robocode
    classes to labels (default: the samples); a robot it does not know keeps Robocode's name."""
    m = _NAME.match(robocode_name.strip())
    if m and m["cls"] in names:
        return names[m["cls"]] + (m["copy"] or "")
    return robocode_name


# -- robots from jars and class folders -------------------------------------------------------------
_CLASS = re.compile(r"^[A-Za-z_$][\w$]*(\.[A-Za-z_$][\w$]*)*$")
MANIFEST = ".robozoo-installed"     # in robots/: what ``install`` put there last time


@dataclass(frozen=True)
class RealRobot:
    """A robot the real engine loads: a sample (``source`` None) or a class from a jar or a class folder."""

    classname: str               # sample.Walls, pkg.Bot
    label: str                   # its name in robozoo's tables: walls; pkg.Bot 1.2 (with its version)
    spec: str                    # what names it: the robozoo bot (walls) or PATH:pkg.Bot
    source: Path | None = None   # the jar or the folder of classes

    @property
    def selector(self) -> str:
        """How a battle file selects it (a class folder's robot is a development robot: ``pkg.Bot*``)."""
        return self.classname + "*" if self.source is not None and self.source.is_dir() else self.classname

    def __str__(self) -> str:
        return self.classname if self.source is None else f"{self.classname} ({self.source})"


def parse_robot(text: str) -> RealRobot:
    """``walls``, ``sample.Walls``, ``sample.Walls 1.0``, ``path/to/robots.jar:pkg.Bot`` or
    ``path/to/classes:pkg.Bot``; an ``EngineError`` (one line) for a sample that is not one, a
    missing file, or a class that is not in it."""
    text = text.strip()
    if ":" in text:
        path, _, cls = text.rpartition(":")
        return _from_path(Path(path).expanduser(), cls.strip(), text)
    name = robocode_files.robot_name(text, SAMPLE_CLASSES)
    if name is None:
        raise EngineError(f"unknown Robocode sample bot '{text}'; choose from: {', '.join(SAMPLE_CLASSES)}; "
                          "or name a robot in a jar or a folder of classes as PATH:pkg.Bot")
    return RealRobot(SAMPLE_CLASSES[name], name, name)


def _version(properties: str) -> str | None:
    return robocode_files.parse_properties(properties).get("robot.version") or None


def _robots_in(names: Sequence[str]) -> str:
    """The robot classes a jar or folder seems to hold (those with a properties file, else every
    top-level class), for an error message."""
    classes = {n[:-len(".class")] for n in names if n.endswith(".class") and "$" not in n}
    robots = sorted(n[:-len(".properties")] for n in names if n.endswith(".properties")
                    and n[:-len(".properties")] in classes) or sorted(classes)
    shown = [r.replace("/", ".") for r in robots[:8]]
    return (", ".join(shown) + (", ..." if len(robots) > 8 else "")) if shown else "none"


def _from_path(path: Path, cls: str, given: str) -> RealRobot:
    if not _CLASS.match(cls):
        raise EngineError(f"'{given}': write a robot in a jar or a folder of classes as PATH:pkg.Bot")
    if cls.split(".")[0] == BRIDGE_PACKAGE:
        raise EngineError(f"'{given}': the package '{BRIDGE_PACKAGE}' is the bridge robot's")
    entry = cls.replace(".", "/")
    if path.is_dir():
        if not (path / f"{entry}.class").is_file():
            names = [str(p.relative_to(path)) for p in sorted(path.rglob("*")) if p.suffix in (".class", ".properties")]
            raise EngineError(f"{path} has no {entry}.class (give the folder that holds the package folders); "
                              f"robots there: {_robots_in(names)}")
        props = path / f"{entry}.properties"
        version = _version(props.read_text(encoding="latin-1")) if props.is_file() else None
    elif path.is_file():
        try:
            with zipfile.ZipFile(path) as jar:
                names = jar.namelist()
                props = jar.read(f"{entry}.properties").decode("latin-1") if f"{entry}.properties" in names else None
        except (zipfile.BadZipFile, OSError) as exc:
            raise EngineError(f"{path} is not a robot jar: {exc}") from None
        if f"{entry}.class" not in names:
            raise EngineError(f"{path} has no class {cls}; robots in it: {_robots_in(names)}")
        if props is None:
            raise EngineError(f"{path} has {cls} but no {entry}.properties: Robocode loads a robot from a jar "
                              f"only with its properties file (robot.classname={cls})")
        version = _version(props)
    else:
        raise EngineError(f"no robot jar or folder of classes {path} (for {cls})")
    return RealRobot(cls, f"{cls} {version}" if version else cls, given, path.resolve())


def install(robots: Sequence[RealRobot], wd: Path) -> None:
    """Put the jars and class folders of ``robots`` into ``wd/robots/``, where the engine loads
    robots from, in place of those an earlier call put there (listed in ``robots/.robozoo-installed``)."""
    rdir = wd / "robots"
    manifest = rdir / MANIFEST
    old = [n for n in (manifest.read_text().splitlines() if manifest.exists() else []) if n]
    for name in old:
        p = rdir / name
        if p.is_dir():
            shutil.rmtree(p)
        else:
            p.unlink(missing_ok=True)
    placed: list[str] = []
    try:
        for r in robots:
            if r.source is None:
                continue
            if r.source.is_dir():
                for child in sorted(r.source.iterdir()):
                    if child.name in placed:
                        continue
                    if (rdir / child.name).exists():
                        raise EngineError(f"{r.source}: its '{child.name}' would replace {rdir / child.name} "
                                          "(Robocode's own robots or the bridge's): put the robot in another package")
                    if child.is_dir():
                        shutil.copytree(child, rdir / child.name)
                    else:
                        shutil.copy2(child, rdir / child.name)
                    placed.append(child.name)
            else:
                digest = hashlib.sha256(r.source.read_bytes()).hexdigest()[:12]
                name = f"{r.source.stem}-{digest}.jar"
                if name not in placed:
                    shutil.copy2(r.source, rdir / name)
                    placed.append(name)
    finally:
        manifest.write_text("".join(f"{n}\n" for n in placed))
        if old or placed:
            (rdir / "robot.database").unlink(missing_ok=True)    # rescan: the robots changed
