"""Workers that cannot be poisoned: put back the shared state that in-process bots could change.

A worker process plays battle after battle. Sandboxed plugins cannot reach it, but trusted
plugins and built-in bots run in it, and one of them could change ``robozoo.arena.rules`` constants,
``robozoo.bots.api.HANDLERS``, a method of the engine, ``math.sqrt``, a signal handler or the import
machinery, and so change *later* battles between other bots. ``Baseline`` records that state the
first time a worker sees it; ``restore()`` after every battle puts it back and says what had
changed, and ``threads_left()`` names threads the battle left running (those cannot be stopped:
the worker retires, and a fresh one takes its place).

What is covered: every module of ``arena``, ``bots``, ``agents`` and ``tournament`` (and
``math``, ``random``, ``builtins``, ``json``): their globals, the contents of their top-level
dicts, lists and sets, the attributes of the classes they define, and the code, defaults and
keyword defaults of their functions and methods; ``sys.modules`` entries of those packages;
``sys.meta_path``, ``sys.path_hooks``, ``sys.path``; trace and profile hooks; ``gc.callbacks``;
the SIGALRM/SIGINT/SIGTERM handlers. Not covered (a trusted bot is trusted): deeper mutations
(an attribute of an object held in a global), C-level state, audit hooks, files.
"""
from __future__ import annotations

import gc
import signal
import sys
import threading
from types import FunctionType, ModuleType

PREFIXES = ("robozoo",)
STDLIB = ("math", "random", "builtins", "json")
_SIGNALS = tuple(s for s in (getattr(signal, "SIGALRM", None), signal.SIGINT, signal.SIGTERM) if s is not None)
_MISSING = object()


def _ours(name: str) -> bool:
    if name == __name__:
        return False
    return name in STDLIB or any(name == p or name.startswith(p + ".") for p in PREFIXES)


class Baseline:
    def __init__(self) -> None:
        self.modules: dict[str, tuple[ModuleType, dict]] = {}
        self.containers: list[tuple[str, object, object]] = []
        self.classes: list[tuple[str, type, dict]] = []
        self.functions: list[tuple[str, FunctionType, object, object, object]] = []
        self.lists = {"meta_path": (sys.meta_path, list(sys.meta_path)),
                      "path_hooks": (sys.path_hooks, list(sys.path_hooks)),
                      "path": (sys.path, list(sys.path)),
                      "gc.callbacks": (gc.callbacks, list(gc.callbacks))}
        self.trace = (sys.gettrace(), sys.getprofile())
        self.handlers = {s: signal.getsignal(s) for s in _SIGNALS}
        self.threads = set(threading.enumerate())
        self.update()

    def update(self) -> None:
        """Record the modules imported since (call before a battle)."""
        for name, mod in list(sys.modules.items()):
            if name in self.modules or not isinstance(mod, ModuleType) or not _ours(name):
                continue
            d = vars(mod)
            self.modules[name] = (mod, dict(d))
            for key, v in list(d.items()):
                self._record(f"{name}.{key}", v, name)

    def _record(self, where: str, v: object, module: str, depth: int = 0) -> None:
        if type(v) in (dict, list, set):
            self.containers.append((where, v, v.copy()))
        elif isinstance(v, FunctionType) and v.__module__ == module:
            self.functions.append((where, v, v.__code__, v.__defaults__, v.__kwdefaults__))
        elif isinstance(v, type) and getattr(v, "__module__", None) == module and depth == 0:
            self.classes.append((where, v, dict(vars(v))))
            for key, a in list(vars(v).items()):
                if isinstance(a, (staticmethod, classmethod)):
                    a = a.__func__
                elif isinstance(a, property):
                    a = a.fget
                if a is not None:
                    self._record(f"{where}.{key}", a, module, depth + 1)

    def restore(self) -> list[str]:
        """Put everything back; returns what had changed (empty when nothing had)."""
        changed: list[str] = []
        for name, (mod, snap) in self.modules.items():
            if sys.modules.get(name) is not mod:
                sys.modules[name] = mod
                changed.append(f"sys.modules[{name!r}]")
            d = vars(mod)
            for key in [k for k in d if k not in snap]:
                if not isinstance(d[key], ModuleType):     # submodules imported since stay
                    del d[key]
                    changed.append(f"{name}.{key} (added)")
            for key, v in snap.items():
                if d.get(key, _MISSING) is not v:
                    d[key] = v
                    changed.append(f"{name}.{key}")
        for where, obj, snap in self.containers:
            if _differs(obj, snap):
                obj.clear()
                obj.update(snap) if not isinstance(obj, list) else obj.extend(snap)
                changed.append(f"{where} (contents)")
        for where, cls, snap in self.classes:
            now = vars(cls)
            for key in [k for k in now if k not in snap]:
                try:
                    delattr(cls, key)
                    changed.append(f"{where}.{key} (added)")
                except (AttributeError, TypeError):
                    pass
            for key, v in snap.items():
                if now.get(key, _MISSING) is not v and key not in ("__dict__", "__weakref__"):
                    try:
                        setattr(cls, key, v)
                        changed.append(f"{where}.{key}")
                    except (AttributeError, TypeError):
                        pass
        for where, fn, code, defaults, kwdefaults in self.functions:
            if fn.__code__ is not code or fn.__defaults__ is not defaults or fn.__kwdefaults__ is not kwdefaults:
                fn.__code__, fn.__defaults__, fn.__kwdefaults__ = code, defaults, kwdefaults
                changed.append(f"{where} (code)")
        for name, (obj, snap) in self.lists.items():
            if _differs(obj, snap):
                obj[:] = snap
                changed.append(f"sys.{name}")
        if (sys.gettrace(), sys.getprofile()) != self.trace:
            sys.settrace(self.trace[0])
            sys.setprofile(self.trace[1])
            changed.append("trace/profile hook")
        for s, h in self.handlers.items():
            if signal.getsignal(s) is not h:
                try:
                    signal.signal(s, h)
                    changed.append(f"signal handler {signal.Signals(s).name}")
                except (ValueError, TypeError, OSError):
                    changed.append(f"signal handler {signal.Signals(s).name} (not restorable)")
        return changed

    def threads_left(self) -> list[str]:
        """Threads started since the baseline and still running (they cannot be stopped)."""
        return [t.name for t in threading.enumerate() if t not in self.threads and t.is_alive()]


def _differs(obj, snap) -> bool:
    if len(obj) != len(snap):
        return True
    if isinstance(obj, dict):
        return any(obj.get(k, _MISSING) is not v for k, v in snap.items())
    if isinstance(obj, list):
        return any(a is not b for a, b in zip(obj, snap))
    return obj != snap


_BASELINE: Baseline | None = None


def baseline() -> Baseline:
    """This process's baseline, taken on first use and extended with modules imported since."""
    global _BASELINE
    if _BASELINE is None:
        _BASELINE = Baseline()
    else:
        _BASELINE.update()
    return _BASELINE
