"""Which engine plays: the native core (the default) or the Python rules.

Both are ``engine.py``. The native core, ``robozoo.arena._native.engine``, is that very file (with
``rules.py`` and ``geometry.py``) compiled by ``setup.py`` with Cython, typed by the ``.pxd`` files
beside them; the Python engine is the same file interpreted, and the reference that
``tests/test_native.py`` holds the core to, bit for bit.

``ROBOZOO_ENGINE=native`` (or unset) plays the core, ``ROBOZOO_ENGINE=python`` the Python
engine. Where the core is not built (``ROBOZOO_BUILD_NATIVE=0`` at install, or no Cython), the
Python engine plays and one line on stderr says so. ``ENGINE`` names the engine that plays (it goes into every
``--json`` document as ``"engine"``), ``Arena`` is its arena.
"""
from __future__ import annotations

import os
import sys
from types import ModuleType

from robozoo.arena import engine as python_engine

CHOICES = ("native", "python")
VARIABLE = "ROBOZOO_ENGINE"


def native_engine() -> ModuleType | None:
    """The compiled core, or None where it is not built."""
    try:
        from robozoo.arena._native import engine
    except ImportError:
        return None
    return engine


def _choose() -> tuple[str, ModuleType]:
    wanted = os.environ.get(VARIABLE, "").strip().lower() or "native"
    if wanted not in CHOICES:
        print(f"robozoo: {VARIABLE}={wanted!r} is not an engine; set it to 'native' or 'python' "
              f"(playing the default, native)", file=sys.stderr)
        wanted = "native"
    if wanted == "native":
        core = native_engine()
        if core is not None:
            return "native", core
        print("robozoo: the native engine core is not built, so the Python engine plays "
              "(reinstall with 'pip install -e .' and a C compiler to build it)", file=sys.stderr)
    return "python", python_engine


ENGINE, _module = _choose()
Arena = _module.Arena


def arena_class(engine: str | None = None) -> type:
    """The ``Arena`` of ``engine`` ("native" or "python"; None: the one that plays, ``ENGINE``)."""
    if engine is None:
        return Arena
    if engine == "python":
        return python_engine.Arena
    if engine == "native":
        core = native_engine()
        if core is None:
            raise ValueError("the native engine core is not built; reinstall with 'pip install -e .' "
                             "and a C compiler, or ask for engine='python'")
        return core.Arena
    raise ValueError(f"unknown engine {engine!r}: choose 'native' or 'python'")


# the modules setup.py compiles into the native core, in build order
COMPILED = ("rules", "geometry", "values", "engine", "battle", "observation", "vector")


def compiled(module: str, engine: str | None = None) -> ModuleType:
    """``robozoo.arena.<module>`` as the engine plays it: its compiled twin in the native core when
    ``engine`` (None: ``ENGINE``) is native, else the Python module."""
    import importlib
    if module not in COMPILED:
        raise ValueError(f"robozoo.arena.{module} is not part of the native core ({', '.join(COMPILED)})")
    arena_class(engine)                                  # refuses an engine that is not there
    if (engine or ENGINE) == "native":
        return importlib.import_module(f"robozoo.arena._native.{module}")
    return importlib.import_module(f"robozoo.arena.{module}")


def engine_name(arena_cls: type) -> str:
    """Which engine an ``Arena`` class belongs to."""
    return "python" if arena_cls is python_engine.Arena else "native"


__all__ = ["CHOICES", "COMPILED", "ENGINE", "Arena", "arena_class", "compiled", "engine_name", "native_engine",
           "python_engine"]
