"""Where bots come from: the built-in table, the ``robozoo.bots`` entry points, and file plugins.

``resolve("corners")``, ``resolve("my_pkg_bot")`` (an entry point) and
``resolve("path/to/file.py:MyBot")`` all return a bot class; anything else raises ``BotError``
with a one-line message that says how to fix it. ``wheel:PATH.whl[:NAME]`` names a bot of a wheel
that is not installed here (``robozoo.bots.wheels``): it plays in its sandbox, where
``load_from_site`` loads it; ``resolve`` loads it in this process only for a bot trusted by that
exact spec.
"""
from __future__ import annotations

import importlib
import importlib.util
import os
import sys
from dataclasses import dataclass
from pathlib import Path

from robozoo.bots import wheels
from robozoo.bots.table import BY_NAME, ROBOCODE_NAMES

# importlib.metadata and hashlib are imported where they are used: a sandboxed bot's runner imports
# this module at every start, and loads a file plugin without them
TYPE_CHECKING = False          # (typing's costs an import)
if TYPE_CHECKING:
    from importlib import metadata

ENTRY_POINT_GROUP = "robozoo.bots"

TRAINER_GROUP = "robozoo.trainers"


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


def _entry_points(group: str = ENTRY_POINT_GROUP) -> dict[str, metadata.EntryPoint]:
    """One entry point per name: robozoo's own win over plugins; two plugins claiming one name are
    kept out (``_clashes`` names them, and resolving the name is an error listing both)."""
    from importlib import metadata
    try:
        eps = list(metadata.entry_points(group=group))
    except Exception:
        return {}
    by_name: dict[str, list[metadata.EntryPoint]] = {}
    for ep in eps:
        by_name.setdefault(ep.name.lower(), []).append(ep)
    out = {}
    for name, found in by_name.items():
        own = [ep for ep in found if _is_own(ep)]
        distinct = {(ep.value, _dist_name(ep)) for ep in found}
        if own:
            out[name] = own[0]
        elif len(distinct) == 1:
            out[name] = found[0]
    return out


def _clashes(group: str = ENTRY_POINT_GROUP) -> dict[str, list[str]]:
    """Bot names that two or more plugin packages claim: name -> "value (package)" of each."""
    from importlib import metadata
    try:
        eps = list(metadata.entry_points(group=group))
    except Exception:
        return {}
    by_name: dict[str, set[str]] = {}
    for ep in eps:
        if not _is_own(ep):
            by_name.setdefault(ep.name.lower(), set()).add(f"{ep.value} (package {_dist_name(ep) or '?'})")
    own = {ep.name.lower() for ep in eps if _is_own(ep)}
    return {n: sorted(v) for n, v in by_name.items() if len(v) > 1 and n not in own}


def _dist_name(ep: metadata.EntryPoint) -> str:
    dist = getattr(ep, "dist", None)
    return getattr(dist, "name", "") or ""


def _is_own(ep: metadata.EntryPoint) -> bool:
    """robozoo's own bots are the modules inside the robozoo package, whatever a METADATA file says."""
    module = ep.value.split(":", 1)[0].strip()
    return module.startswith("robozoo.")


def available() -> dict[str, BotInfo]:
    """Every bot that can be named in a battle: the table, robozoo's learned bots, then plugins."""
    out = {row.name: BotInfo(row.name, row.kind, row.target) for row in BY_NAME.values()
           if _module_exists(row.target)}
    eps = sorted(_entry_points().items(), key=lambda kv: (not _is_own(kv[1]), kv[0]))
    for name, ep in eps:
        if name not in out:
            if _is_own(ep):
                out[name] = BotInfo(name, "learned", ep.value)
                continue
            dist = getattr(ep, "dist", None)
            where = f"{ep.value} (entry point of {dist.name})" if dist is not None else ep.value
            out[name] = BotInfo(name, "plugin", where)
    return out


def trainers() -> dict[str, str]:
    """Bot name -> the module whose ``main(argv)`` retrains it."""
    out = {row.name: row.trainer for row in BY_NAME.values() if row.trainer}
    for name, ep in _entry_points(TRAINER_GROUP).items():
        out.setdefault(name, ep.value.split(":", 1)[0])
    return out


def canonical(spec: str) -> str:
    """Robocode's class names (``sample.Walls``) as aliases of the built-in bots."""
    return ROBOCODE_NAMES.get(spec.strip(), spec)


def is_file_spec(spec: str) -> bool:
    return ":" in spec and spec.split(":", 1)[0].endswith(".py")


def bot_name(spec: str | type) -> str:
    """The robot name a spec gets in a battle: the registry name, or the class name lower-cased
    (``exec:path/to/bot.py``: the file's stem)."""
    if isinstance(spec, type):
        return spec.__name__.lower()
    if wheels.is_wheel_spec(spec):
        return wheels.bot_name(spec)
    if is_file_spec(spec):
        return spec.rsplit(":", 1)[1].lower()
    if spec.strip().startswith("exec:"):
        return Path(spec.strip()[5:].strip()).stem.lower() or "exec"
    return canonical(spec).strip().lower()


def is_plugin(spec: str | type) -> bool:
    """Code from outside robozoo: a file plugin, a protocol program (``exec:``), a wheel's bot
    (``wheel:``) or an entry point of another distribution. These run sandboxed by default (``robozoo.bots.sandbox``); the built-in table
    and robozoo's own entry points (its learned bots) run in-process. Nothing is imported here."""
    if isinstance(spec, type):
        return False
    spec = spec.strip()
    if is_file_spec(spec) or spec.startswith("exec:") or wheels.is_wheel_spec(spec):
        return True
    name = canonical(spec).lower()
    if name in BY_NAME:
        return False
    ep = _entry_points().get(name)
    return ep is not None and not _is_own(ep)


_COMMUNITY_PARAMS = Path(__file__).resolve().parent / "community" / "params"


def _hash_files(paths, root: Path | None = None) -> str:
    import hashlib
    h = hashlib.sha256()
    for p in sorted({Path(p) for p in paths}):
        try:
            data = p.read_bytes()
        except OSError:
            data = b"<unreadable>"
        h.update(str(p.relative_to(root) if root and p.is_relative_to(root) else p.name).encode())
        h.update(hashlib.sha256(data).digest())
    return h.hexdigest()[:16]


def _package_dir(module: str) -> Path | None:
    """The folder of a module's top package, found without running any of its code."""
    try:
        spec = importlib.util.find_spec(module.split(".", 1)[0])
    except (ImportError, ValueError):
        return None
    if spec is None:
        return None
    if spec.submodule_search_locations:
        return Path(list(spec.submodule_search_locations)[0])
    return Path(spec.origin).parent if spec.origin else None


def fingerprint(spec: str) -> str:
    """A short hash of what decides how a bot plays, beyond robozoo's own code: a plugin's code
    (the file, the ``exec:`` program, a ``wheel:`` bot's wheel file, or every file of the
    distribution that provides an entry point) and a learned bot's weights (its package's data files, and the file named by any
    ``ROBOZOO_*CHECKPOINT`` variable). ``""`` for the built-in sample bots. Imports nothing."""
    spec = spec.strip()
    if wheels.is_wheel_spec(spec):
        return wheels.fingerprint(spec)
    if is_file_spec(spec):
        return _hash_files([spec.rsplit(":", 1)[0]])
    if spec.startswith("exec:"):
        return _hash_files([spec[5:].strip()])
    name = canonical(spec).lower()
    env_files = [v for k, v in sorted(os.environ.items())
                 if k.startswith("ROBOZOO_") and k.endswith("CHECKPOINT") and v and Path(v).is_file()]
    row = BY_NAME.get(name)
    if row is not None:
        if row.kind != "community":
            return ""
        return _hash_files([p for p in _COMMUNITY_PARAMS.glob(f"{name}.*")], _COMMUNITY_PARAMS)
    ep = _entry_points().get(name)
    if ep is None:
        return ""
    module = ep.value.split(":", 1)[0]
    if _is_own(ep):
        # robozoo's learned bots: the weights shipped in the bot's package, plus overrides
        try:
            mspec = importlib.util.find_spec(module.rsplit(".", 1)[0]) if "." in module else None
        except (ImportError, ValueError):
            mspec = None
        folder = Path(list(mspec.submodule_search_locations)[0]) if mspec and mspec.submodule_search_locations else None
        files = [p for p in folder.rglob("*") if p.is_file() and "__pycache__" not in p.parts] if folder else []
        return _hash_files(files + [Path(f) for f in env_files], folder)
    dist = getattr(ep, "dist", None)
    files = []
    if dist is not None and dist.files:
        files = [Path(dist.locate_file(f)) for f in dist.files       # every file its RECORD lists
                 if "__pycache__" not in str(f) and not str(f).endswith((".pyc", "RECORD", "INSTALLER"))]
        files = [f for f in files if f.is_file()]
    if not files:   # an editable install lists no code: hash its package folder, every file
        folder = _package_dir(module)
        if folder is not None and folder.is_dir():
            files = [p for p in folder.rglob("*") if p.is_file() and "__pycache__" not in p.parts]
        elif folder is not None:
            files = [folder]
    return _hash_files(files)


def native_twin(spec: str | type) -> str | None:
    """The name under which the vector env's batch core plays ``spec`` natively
    (``robozoo.arena.native_lanes.BOTS``): only a shipped sample bot's own class, never a subclass or a
    user's bot of the same name. None for any other bot, or where the core is not built. ``spec`` is
    resolved, so a plugin must not be passed (its code would load in this process)."""
    try:
        from robozoo.arena.native_lanes import BOTS
    except ImportError:
        return None
    cls = resolve(spec)
    return next((name for name in BOTS if resolve(name) is cls), None)


def resolve(spec: str | type) -> type:
    """A bot class from a name, an entry point, ``path/file.py:Class`` or a class."""
    if isinstance(spec, type):
        return _check(spec, spec.__name__)
    spec = spec.strip()
    if wheels.is_wheel_spec(spec):        # (only for a bot trusted by this exact spec: see battle.sandboxed)
        try:
            inst, name = wheels.prepare(spec)
        except wheels.WheelError as exc:
            raise BotError(str(exc)) from None
        return load_from_site(inst.site, name, first=False)
    if is_file_spec(spec):
        return _check(_load_file(spec), spec)
    name = canonical(spec).lower()
    if name in BY_NAME:
        target = BY_NAME[name].target
        if not _module_exists(target):
            raise BotError(f"bot '{name}' is not built yet in this install ({target} is missing); "
                           f"choose one of: {', '.join(available())}")
        return _check(_load_target(target, name), name)
    clash = _clashes().get(name)
    if clash:
        raise BotError(f"bot name '{name}' is claimed by {len(clash)} packages: {'; '.join(clash)}; "
                       f"uninstall all but one")
    eps = _entry_points()
    if name in eps:
        try:
            return _check(eps[name].load(), name)
        except BotError:
            raise
        except Exception as exc:
            raise BotError(f"plugin bot '{name}' failed to import ({type(exc).__name__}: {exc}); "
                           f"fix or uninstall the package that provides it") from None
    raise BotError(f"unknown bot '{spec}': {did_you_mean(spec)}`tournament bots` lists every bot "
                   f"(a plugin file is path/to/file.py:ClassName)")


def load_from_site(site: str | Path, name: str, first: bool = True) -> type:
    """The bot ``name`` of the wheel installed in ``site`` (``robozoo.bots.wheels``): the folder
    joins the import path (first, in the bot's jail; last, in a process that trusts it) and its
    entry point is loaded. Its ``.pth`` files are not run."""
    ep = wheels.site_bots(site).get(name.lower())
    if ep is None:
        raise BotError(f"the wheel installed in '{site}' has no bot '{name}'")
    site = str(site)
    if site not in sys.path:
        sys.path.insert(0, site) if first else sys.path.append(site)
    try:
        return _check(ep.load(), name)
    except BotError:
        raise
    except Exception as exc:
        raise BotError(f"wheel bot '{name}' failed to import ({type(exc).__name__}: {exc}); "
                       f"fix the package and build its wheel again") from None


def did_you_mean(spec: str) -> str:
    """``"did you mean walls? "`` for a near miss of a bot name or a Robocode name, else ``""``."""
    import difflib
    names = list(available()) + list(ROBOCODE_NAMES)
    lowered = {n.lower(): n for n in names}
    close = difflib.get_close_matches(spec.strip().lower(), list(lowered), n=2, cutoff=0.8)
    return f"did you mean {' or '.join(lowered[c] for c in close)}? " if close else ""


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
    from robozoo.bots.api import Robot
    if not (isinstance(cls, type) and issubclass(cls, Robot)):
        raise BotError(f"'{name}' is not a robot: a bot class must subclass bots.Robot or bots.AdvancedRobot")
    return cls
