"""A replay as one self-contained web page: canvas, play/pause, speed, tick slider; no network.

``write_html(path, [replay, ...])`` embeds the replay files themselves (base64) in
``arena/replay_viewer.html``; the page inflates them with the browser's ``DecompressionStream``
and draws them as ``robozoo.arena.replay_video`` does. Several replays play side by side, matched by
round and turn. The page reads its URL fragment: ``#t=G`` (global tick G, paused), ``#round=R&turn=T``,
``&play=1``, ``&speed=X``, ``&scale=S``.
"""
from __future__ import annotations

import base64
import json
from pathlib import Path
from typing import Sequence

from robozoo.arena.replay import Replay
from robozoo.arena.replay_video import COLORS

TEMPLATE = Path(__file__).with_name("replay_viewer.html")
_SLOT = "/*ROBOZOO_DATA*/null"


def page(replays: Sequence[Replay], titles: Sequence[str] | None = None, note: str | None = None,
         jump: dict | None = None, scale: float = 0.75) -> str:
    """The viewer page's text. ``note`` is shown under the controls; ``jump`` (``{"round": k,
    "turn": t}``, k a stored round's position) adds a button that goes there."""
    data = {"replays": [base64.b64encode(r.to_bytes()).decode("ascii") for r in replays],
            "titles": list(titles) if titles else None, "note": note, "jump": jump,
            "scale": scale, "colors": [list(c) for c in COLORS]}
    text = json.dumps(data, separators=(",", ":")).replace("</", "<\\/")
    html = TEMPLATE.read_text(encoding="utf-8")
    if _SLOT not in html:
        raise RuntimeError(f"{TEMPLATE} has lost its data slot")
    return html.replace(_SLOT, text, 1)


def write_html(path: str | Path, replays: Sequence[Replay], **kw) -> Path:
    p = Path(path)
    p.parent.mkdir(parents=True, exist_ok=True)
    p.write_text(page(replays, **kw), encoding="utf-8")
    return p
