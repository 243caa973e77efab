"""Run code when a module is first imported: ``when_imported(name, callback)``.

robozoo learns NumPy's scalar types (``values``) and registers its Gymnasium ids (``robozoo``)
this way instead of importing NumPy and Gymnasium itself, so a process that never uses them (a
sandboxed bot's, a tournament's) does not pay their start-up (about a quarter of a second).
The finder stays in ``sys.meta_path``, inert once nothing waits, so the import machinery that
``robozoo.bots.hygiene`` records does not change after it.
"""
from __future__ import annotations

import sys
from collections.abc import Callable     # (not typing's: every robozoo import would import typing)


class _ThenCall:
    """A module's own loader, then the callbacks waiting for it."""

    def __init__(self, loader, callbacks: list[Callable]):
        self.loader, self.callbacks = loader, callbacks

    def create_module(self, spec):
        return self.loader.create_module(spec)

    def exec_module(self, module) -> None:
        self.loader.exec_module(module)
        for callback in self.callbacks:
            callback(module)

    def __getattr__(self, name):        # get_source, get_filename, is_package, ...
        return getattr(self.loader, name)


class _Finder:
    """Finds nothing itself: wraps the loader of a module that callbacks wait for."""

    def __init__(self) -> None:
        self.waiting: dict[str, list[Callable]] = {}

    def find_spec(self, fullname, path=None, target=None):
        callbacks = self.waiting.pop(fullname, None)
        if callbacks is None:
            return None
        for finder in sys.meta_path:
            if finder is self or not hasattr(finder, "find_spec"):
                continue
            spec = finder.find_spec(fullname, path, target)
            if spec is not None:
                if spec.loader is not None:
                    spec.loader = _ThenCall(spec.loader, callbacks)
                return spec
        return None

    def invalidate_caches(self) -> None:
        pass


_FINDER = _Finder()


def when_imported(name: str, callback: Callable) -> None:
    """``callback(module)`` now if ``name`` is imported already, else right after its first import."""
    module = sys.modules.get(name)
    if module is not None:
        callback(module)
        return
    _FINDER.waiting.setdefault(name, []).append(callback)
    if _FINDER not in sys.meta_path:
        sys.meta_path.insert(0, _FINDER)
