"""A bot's console for one battle: what it printed, the warnings it caused and its errors, bounded.

Robocode gives every robot a console window; robozoo gives every bot's driver a ``BotConsole``.
``robozoo.arena.battle.play_battle`` routes ``print()`` and warnings of a bot's code to the console
of the bot whose code is running, a crash appends its traceback cut to the bot's own frames, and
the battle's result keeps each console's text (``BattleResult.console``) and one line per crash
(``BattleResult.errors``: ``ValueError: bad (at mybot.py:42)``). A sandboxed bot's console is its
sandbox log (``robozoo.bots.sandbox``), read back the same bounded way.

Bounded: at most ``LIMIT`` characters a battle are kept, the first half and the last half, with
a line saying how much was dropped between them, so a bot that floods cannot fill the disk or the
database.
"""
from __future__ import annotations

import os
import traceback

LIMIT = 16_384          # characters kept per bot per battle


class BotConsole:
    """Bounded text: the first ``limit / 2`` characters and the last ``limit / 2``."""

    def __init__(self, limit: int = LIMIT):
        self.limit = limit
        self.head: list[str] = []
        self.head_size = 0
        self.tail: list[str] = []
        self.tail_size = 0
        self.dropped = 0

    def write(self, text: str) -> int:
        text = str(text)
        half = self.limit // 2
        if self.head_size < half:
            take = text[:half - self.head_size]
            self.head.append(take)
            self.head_size += len(take)
            text = text[len(take):]
        if text:
            self.tail.append(text)
            self.tail_size += len(text)
            while self.tail_size > half and len(self.tail) > 1:
                gone = self.tail.pop(0)
                self.tail_size -= len(gone)
                self.dropped += len(gone)
            if self.tail_size > half:           # one huge write: keep its end
                only = self.tail[0]
                self.dropped += len(only) - half
                self.tail = [only[-half:]]
                self.tail_size = half
        return len(text)

    def flush(self) -> None:
        pass

    def text(self) -> str:
        middle = f"\n[... {self.dropped} characters dropped ...]\n" if self.dropped else ""
        return "".join(self.head) + middle + "".join(self.tail)


class StreamConsole:
    """A console that writes straight to a stream (inside a sandbox: its log, read back bounded)."""

    def __init__(self, stream):
        self.stream = stream

    def write(self, text: str) -> int:
        try:
            self.stream.write(text)
            self.stream.flush()
        except (OSError, ValueError):
            pass
        return len(text)

    def flush(self) -> None:
        pass


_PLUMBING = tuple(os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), p)
                  for p in (os.path.join("bots", "api.py"), os.path.join("bots", "driver.py"),
                            os.path.join("bots", "console.py"), os.path.join("arena", "battle.py")))


def _own_frames(exc: BaseException) -> list[traceback.FrameSummary]:
    frames = traceback.extract_tb(exc.__traceback__)
    own = [f for f in frames if not os.path.abspath(f.filename).startswith(_PLUMBING)
           and not f.filename.startswith("<frozen ")]
    return own or frames


def where(exc: BaseException) -> str:
    """``mybot.py:42``: the bot's own line the error came from ("" when there is none)."""
    own = _own_frames(exc)
    if not own:
        return ""
    f = own[-1]
    return f"{os.path.basename(f.filename)}:{f.lineno}"


def crash_report(exc: BaseException) -> str:
    """The traceback of a bot's error, cut to the bot's own frames (robozoo's plumbing left out)."""
    lines = ["Traceback (most recent call last):\n"]
    lines += traceback.format_list(_own_frames(exc))
    lines += traceback.format_exception_only(type(exc), exc)
    return "".join(lines)
