"""Where bots come from: the built-in table, the ``robozoo.bots`` entry points, and file plugins.

``resolve("corners")``, ``resolve("my_pkg_bot")`` (an entry point) and
``resolve("path/to/file.py:MyBot")`` all return a bot class; anything else raises ``BotError``
with a one-line message that says how to fix it.
"""
from __future__ import annotations

import importlib
import importlib.util
import sys
from dataclasses import dataclass
from importlib import metadata
from pathlib import Path

ENTRY_POINT_GROUP = "robozoo.bots"

# name -> (module:Class, kind). Imported only when resolved, so listing bots stays cheap and
# torch stays out of battles that have no learning bot.
BUILTIN: dict[str, tuple[str, str]] = {
    "sittingduck": ("bots.standard.sittingduck:SittingDuck", "standard"),
    "corners": ("bots.standard.corners:Corners", "standard"),
    "walls": ("bots.standard.walls:Walls", "standard"),
    "tracker": ("bots.standard.tracker:Tracker", "standard"),
    "spinbot": ("bots.standard.spinbot:SpinBot", "standard"),
    "ramfire": ("bots.standard.ramfire:RamFire", "standard"),
    "crazy": ("bots.standard.crazy:Crazy", "standard"),
    "fire": ("bots.standard.fire:Fire", "standard"),
    "trackfire": ("bots.standard.trackfire:TrackFire", "standard"),
    "velocirobot": ("bots.standard.velocirobot:VelociRobot", "standard"),
    "myfirstrobot": ("bots.standard.myfirstrobot:MyFirstRobot", "standard"),
    "target": ("bots.standard.target:Target", "standard"),
    "qbot": ("bots.community.qbot:QBot", "community"),
    "net": ("bots.community.net:Net", "community"),
    "bl4ck": ("bots.community.bl4ck:Bl4ck", "community"),
    "dqn": ("agents.dqn.bot:DQNBot", "learned"),
    "dqn-aim": ("agents.dqn.bot:DQNAimBot", "learned"),
}


class BotError(Exception):
    """A bot that cannot be found, imported or built; the message is one line with the fix."""


@dataclass(frozen=True)
class BotInfo:
    name: str
    kind: str      # standard | community | learned | plugin
    origin: str    # "module:Class", "entry point dist-name", or a file path


def _module_exists(target: str) -> bool:
    module = target.split(":", 1)[0]
    try:
        return importlib.util.find_spec(module) is not None
    except (ImportError, ValueError):
        return False


def _entry_points() -> dict[str, metadata.EntryPoint]:
    try:
        eps = metadata.entry_points(group=ENTRY_POINT_GROUP)
    except Exception:
        return {}
    return {ep.name.lower(): ep for ep in eps}


def available() -> dict[str, BotInfo]:
    """Every bot that can be named in a battle, built-ins first, then entry-point plugins."""
    out = {name: BotInfo(name, kind, target) for name, (target, kind) in BUILTIN.items()
           if _module_exists(target)}
    for name, ep in sorted(_entry_points().items()):
        if name not in out:
            dist = getattr(ep, "dist", None)
            where = f"{ep.value} (entry point of {dist.name})" if dist is not None else ep.value
            out[name] = BotInfo(name, "plugin", where)
    return out


def is_file_spec(spec: str) -> bool:
    return ":" in spec and spec.split(":", 1)[0].endswith(".py")


def bot_name(spec: str | type) -> str:
    """The robot name a spec gets in a battle: the registry name, or the class name lower-cased."""
    if isinstance(spec, type):
        return spec.__name__.lower()
    if is_file_spec(spec):
        return spec.rsplit(":", 1)[1].lower()
    return spec.strip().lower()


def resolve(spec: str | type) -> type:
    """A bot class from a name, an entry point, ``path/file.py:Class`` or a class."""
    if isinstance(spec, type):
        return _check(spec, spec.__name__)
    spec = spec.strip()
    if is_file_spec(spec):
        return _check(_load_file(spec), spec)
    name = spec.lower()
    if name in BUILTIN:
        target = BUILTIN[name][0]
        if not _module_exists(target):
            raise BotError(f"bot '{name}' is not built yet in this install ({target} is missing); "
                           f"choose one of: {', '.join(available())}")
        return _check(_load_target(target, name), name)
    eps = _entry_points()
    if name in eps:
        try:
            return _check(eps[name].load(), name)
        except BotError:
            raise
        except Exception as exc:
            raise BotError(f"plugin bot '{name}' failed to import ({type(exc).__name__}: {exc}); "
                           f"fix or uninstall the package that provides it") from None
    raise BotError(f"unknown bot '{spec}': choose one of {', '.join(available())}, "
                   f"or give a plugin file as path/to/file.py:ClassName")


def _load_target(target: str, name: str) -> type:
    module_name, cls_name = target.split(":", 1)
    try:
        module = importlib.import_module(module_name)
        return getattr(module, cls_name)
    except BotError:
        raise
    except Exception as exc:
        raise BotError(f"bot '{name}' failed to import ({type(exc).__name__}: {exc})") from None


def _load_file(spec: str) -> type:
    path_text, cls_name = spec.rsplit(":", 1)
    path = Path(path_text)
    if not path.is_file():
        raise BotError(f"plugin file '{path}' does not exist: give path/to/file.py:ClassName")
    module_name = f"robozoo_plugin_{abs(hash(str(path.resolve())))}"
    try:
        module_spec = importlib.util.spec_from_file_location(module_name, path)
        module = importlib.util.module_from_spec(module_spec)
        sys.modules[module_name] = module
        module_spec.loader.exec_module(module)
    except Exception as exc:
        sys.modules.pop(module_name, None)
        raise BotError(f"plugin file '{path}' failed to import ({type(exc).__name__}: {exc}); "
                       f"fix the file and try again") from None
    cls = getattr(module, cls_name, None)
    if cls is None:
        raise BotError(f"plugin file '{path}' has no class '{cls_name}': give path/to/file.py:ClassName")
    return cls


def _check(cls: object, name: str) -> type:
    from bots.api import Robot
    if not (isinstance(cls, type) and issubclass(cls, Robot)):
        raise BotError(f"'{name}' is not a robot: a bot class must subclass bots.Robot or bots.AdvancedRobot")
    return cls
