"""No shipped bot reaches into the bot API's internals: they read the public status and getters."""
import re
from pathlib import Path

from robozoo.bots.api import AdvancedRobot, Robot, _Peer

ROOT = Path(__file__).resolve().parent.parent
SHIPPED = [ROOT / "bots" / "standard", ROOT / "bots" / "community", ROOT / "agents",
           ROOT / "bots" / "tactics.py", ROOT / "bots" / "actions.py", ROOT / "bots" / "ratecontrol.py",
           ROOT / "examples"]


def _internals() -> set[str]:
    """The private names the API defines on a robot (``_peer``, ``_status``, ``_tick``, ...)."""
    names = {n for cls in (Robot, AdvancedRobot) for n in (*vars(cls), *cls.__annotations__)
             if n.startswith("_") and not n.startswith("__")}
    assert "status" in _Peer.__slots__    # everything else of the engine's side is reached through _peer
    return names


def test_the_api_has_a_public_status():
    assert isinstance(Robot.status, property)
    assert {"_peer", "_status", "_cmd", "_tick"} <= _internals()


def test_no_shipped_bot_touches_a_private_attribute_of_the_api():
    internals = _internals()
    pattern = re.compile(r"\b\w+\.(_\w+)\b")
    files = [f for p in SHIPPED for f in ([p] if p.is_file() else sorted(p.rglob("*.py")))]
    assert len(files) > 20
    offenders = [f"{f.relative_to(ROOT)}:{n}: {m.group(0)}" for f in files
                 for n, line in enumerate(f.read_text().splitlines(), 1)
                 for m in pattern.finditer(line) if m.group(1) in internals]
    assert not offenders, "shipped bots use the public API (self.status, self.x, ...), not: " + "; ".join(offenders)
