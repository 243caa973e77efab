"""The robots real Robocode plays beside a bridged robozoo bot, and their names.

Robocode's sample robots are the robozoo bots that port them (``robozoo.bots.table``: ``walls`` is
``sample.Walls``). ``robozoo_name`` maps a name as Robocode writes it (``sample.Walls``,
``sample.Walls 1.0``, ``my.Bot 1.2*``, ``sample.Walls (2)``) back to robozoo's.
"""
from __future__ import annotations

import re
from typing import Mapping

from robozoo.bots import table

SAMPLE_CLASSES = {r.name: r.robocode for r in table.BOTS if r.robocode}   # robozoo name -> Robocode class
CLASS_TO_BOT = {v: k for k, v in SAMPLE_CLASSES.items()}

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
