"""Action checks for every env: an invalid action raises one ``ActionError`` that names the agent,
the action and the space, the same way in the PettingZoo env, its AEC form and the Gymnasium env.

==================  ============================================================================
action              accepted as
==================  ============================================================================
discrete            a Python ``int`` (not ``bool``), a numpy integer or a 0-d integer array, in
                    ``0..n-1``; anything else (``-1``, ``2.7``, ``"3"``, ``True``,
                    ``np.array([3])``) raises
Box(6)              exactly 6 real numbers (a list, tuple or array of shape ``(6,)``, integer or
                    float dtype); values beyond the bounds are clipped to them (Robocode clips
                    its commands so), NaN raises unless the env was made with ``nan="noop"``
                    (then a NaN field means "no new command" for that field)
``Intent``          passed to the engine, whose own boundary checks every field
                    (``robozoo.arena.commands``)
``None``            no new command this step (the robot keeps doing what it was told)
the actions dict    every live agent once, and no key that is not an agent of the env
a batch             the vector env's: an array of ``num_envs`` actions of the kinds above
                    (``(n,)`` integers, ``(n, 6)`` real numbers); the error names the env index
==================  ============================================================================
"""
from __future__ import annotations

from typing import Sequence

import numpy as np

from robozoo.arena.commands import action_values

NAN_CHOICES = ("raise", "noop")


class ActionError(ValueError):
    """An action the env cannot take; the message says whose, which and why, in one line."""


def check_nan(nan: str) -> str:
    if nan not in NAN_CHOICES:
        raise ValueError(f"nan={nan!r} is not one of {', '.join(map(repr, NAN_CHOICES))}: 'raise' "
                         f"(the default) refuses a NaN action, 'noop' reads it as no command")
    return nan


def discrete_action(agent: str, action: object, names: Sequence[str]) -> int:
    """``action`` as an index into ``names`` (a ``Discrete(len(names))`` space), or ActionError."""
    n = len(names)
    value: int | None = None
    if type(action) is int:
        value = action
    elif isinstance(action, np.integer):
        value = int(action)
    elif isinstance(action, np.ndarray) and action.shape == () and action.dtype.kind in "iu":
        value = int(action)
    if value is None or not 0 <= value < n:
        why = "out of range" if value is not None else f"not an integer ({type(action).__name__})"
        raise ActionError(f"agent {agent!r}: action {action!r} is {why} for Discrete({n}); give an "
                          f"integer 0..{n - 1} ({', '.join(f'{i}={a}' for i, a in enumerate(names))})")
    return value


def box_action(agent: str, action: object, fields: Sequence[str], nan: str = "raise") -> list[float]:
    """``action`` as ``len(fields)`` floats (a ``Box``), or ActionError; NaN is refused unless ``nan="noop"``."""
    try:
        values = action_values(action, len(fields))
    except ValueError as exc:
        raise ActionError(f"agent {agent!r}: action {_short(action)} is {exc} for Box({len(fields)}); give "
                          f"{len(fields)} numbers ({', '.join(fields)}) or an arena.Intent") from None
    if nan == "raise":
        bad = [f for f, v in zip(fields, values) if v != v]
        if bad:
            raise ActionError(f"agent {agent!r}: action {_short(action)} has NaN in {', '.join(bad)} for "
                              f"Box({len(fields)}); a diverged policy? make the env with nan='noop' to read "
                              f"NaN as no command")
    return values


def action_dict(actions: object, agents: Sequence[str], possible: Sequence[str]) -> dict:
    """The step's actions: a dict with every live agent; a key that is no agent of the env is refused."""
    if not isinstance(actions, dict):
        raise ActionError(f"step() takes a dict of actions by agent ({', '.join(agents)}), got {type(actions).__name__}")
    unknown = [k for k in actions if k not in possible]
    if unknown:
        raise ActionError(f"actions for {', '.join(map(repr, unknown))}, which is no agent of this env "
                          f"(agents: {', '.join(agents)})")
    missing = [a for a in agents if a not in actions]
    if missing:
        raise ActionError(f"no action for {', '.join(map(repr, missing))}: give every live agent an action "
                          f"(None: no new command)")
    return actions


def discrete_batch(actions: object, n: int, names: Sequence[str]) -> list[int]:
    """A vector env's ``n`` discrete actions as ints (``MultiDiscrete`` of ``len(names)``), or ActionError."""
    arr = np.asarray(actions)
    k = len(names)
    if arr.dtype.kind not in "iu" or arr.shape != (n,):
        raise ActionError(f"actions {_short(actions)} are {arr.dtype} of shape {arr.shape}; a vector env of "
                          f"{n} envs takes an integer array of shape ({n},), each 0..{k - 1}")
    bad = np.flatnonzero((arr < 0) | (arr >= k))
    if bad.size:
        i = int(bad[0])
        discrete_action(f"env {i}", int(arr[i]), names)       # raises, naming the first bad one
    return arr.tolist()


def box_batch(actions: object, n: int, fields: Sequence[str], nan: str = "raise") -> np.ndarray:
    """A vector env's ``n`` Box actions as a float64 ``(n, len(fields))`` array, or ActionError."""
    k = len(fields)
    try:
        arr = np.asarray(actions)
    except (TypeError, ValueError):
        arr = np.asarray(None)
    if arr.dtype.kind not in "iuf" or arr.shape != (n, k):
        raise ActionError(f"actions {_short(actions)} are {arr.dtype} of shape {arr.shape}; a vector env of "
                          f"{n} envs takes real numbers of shape ({n}, {k}) ({', '.join(fields)})")
    arr = arr.astype(np.float64)
    if nan == "raise":
        bad = np.argwhere(arr != arr)
        if bad.size:
            i, f = int(bad[0][0]), int(bad[0][1])
            raise ActionError(f"env {i}: action {_short(arr[i].tolist())} has NaN in {fields[f]} for Box({k}); "
                              f"a diverged policy? make the env with nan='noop' to read NaN as no command")
    return arr


def _short(action: object) -> str:
    text = repr(action)
    return text if len(text) <= 80 else text[:77] + "..."
