"""The robozoo bot protocol, version 1: JSON lines over a pipe.

Any program that speaks it is a bot, in any language (see ``examples/protocol_bot.py`` and the
README's "Bot protocol" section). The engine starts the program with the protocol on its
standard input and output, one JSON object per line (UTF-8, ``\\n``-terminated):

1. the bot speaks first: ``{"type": "hello", "protocol": 1, "name": "MyBot", "version": "1.0",
   "advanced": false}`` (``advanced``: an AdvancedRobot, which takes wall damage and gets no fire
   assist);
2. every round starts with ``{"type": "round", "status": STATUS}``, answered by an INTENT;
3. every tick: ``{"type": "tick", "status": STATUS, "events": [EVENT, ...]}``, answered by an
   INTENT;
4. ``{"type": "death", "status": STATUS, "events": [...]}`` when the robot died (no answer), and
   ``{"type": "round_end", "event": EVENT}`` at the end of each round (no answer);
5. ``{"type": "bye"}``: the battle is over; exit.

STATUS holds the fields of ``robozoo.arena.status.RobotStatus`` by name (``x``, ``y``, ``heading``,
``gun_heading``, ``radar_heading``, ``velocity``, ``energy``, ``gun_heat``,
``distance_remaining``, ``turn_remaining``, ``gun_turn_remaining``, ``radar_turn_remaining``,
``others``, ``time``, ``round_num``, ``num_rounds``, ``battlefield_width``,
``battlefield_height``, ``gun_cooling_rate``, ``alive``, ``name``). An EVENT is
``{"type": "ScannedRobotEvent", "time": 12, ...}`` with the fields of the event classes of
``robozoo.arena.events`` (bullets as objects with ``owner``, ``power``, ``heading``, ``x``, ``y``,
``victim``, ``active``).

An INTENT is ``{"type": "intent", ...}`` with any of the fields of ``robozoo.arena.commands.Intent``:
``distance``, ``body_turn``, ``gun_turn``, ``radar_turn`` (remaining amounts, px and degrees,
+ clockwise), ``fire_power`` (0 = hold), ``max_velocity``, ``max_turn_rate``,
``adjust_gun_for_body``, ``adjust_radar_for_body``, ``adjust_radar_for_gun``, ``scan``, and
``fire_assist_heading`` (a basic robot's fire assist: the engine honours it only when it is the
heading of a robot the last scan saw, i.e. ``heading + bearing`` of a ScannedRobotEvent). A field
left out keeps its current value (the remaining amounts of the status, the caps last sent); fire,
scan and the adjust flags default to off. Values are checked as at every engine input (see
``robozoo.arena.commands``): a bad one is ignored or clipped. Non-finite numbers are written as the
literals ``Infinity``, ``-Infinity`` and ``NaN`` (Python's and JavaScript's JSON extension); the
strings ``"inf"`` and ``"-inf"`` are accepted for ``distance`` too. Optional ``"crashed": "why"``
tells the engine the bot's own code failed: it is disabled for the round.

The bot must answer each ``round`` and ``tick`` within the tick's time budget. A line that is
not valid protocol, a line over ``MAX_LINE`` bytes, a missing answer, or the program exiting
disables the bot for the rest of the battle. Standard error is free for logs.
"""
from __future__ import annotations

import json
import marshal
import math
import numbers
import operator
import struct
import sys
from dataclasses import fields

from robozoo.arena import events as _ev, values as _values
from robozoo.arena.commands import FLAG_FIELDS, NUMBER_FIELDS, Intent
from robozoo.arena.status import RobotStatus

PROTOCOL_VERSION = 1
MAX_LINE = 1 << 20          # bytes in one protocol line

STATUS_FIELDS: tuple[str, ...] = tuple(f.name for f in fields(RobotStatus))
EVENT_CLASSES: dict[str, type] = {cls.__name__: cls for cls in _ev.EVENT_TYPES}
_EVENT_FIELDS: dict[type, tuple[str, ...]] = {cls: tuple(f.name for f in fields(cls)) for cls in _ev.EVENT_TYPES}
_BULLET_FIELDS: tuple[str, ...] = tuple(f.name for f in fields(_ev.BulletInfo))
INTENT_FIELDS: tuple[str, ...] = NUMBER_FIELDS + FLAG_FIELDS


class ProtocolError(Exception):
    """A message that breaks the protocol; the message says what was wrong, in one line."""


# -- encoding (what the engine sends, what a Python bot answers) ---------------------------------
def dumps(msg: dict) -> bytes:
    return (json.dumps(msg, separators=(",", ":")) + "\n").encode()


def loads(line: bytes | str) -> dict:
    """One protocol line as a dict; anything else raises ProtocolError."""
    if len(line) > MAX_LINE:
        raise ProtocolError(f"a line of {len(line)} bytes (at most {MAX_LINE})")
    try:
        msg = json.loads(line)
    except (ValueError, RecursionError) as exc:
        raise ProtocolError(f"not JSON ({type(exc).__name__}: {str(exc)[:80]})") from None
    if not isinstance(msg, dict) or not isinstance(msg.get("type"), str):
        raise ProtocolError("a line that is not a JSON object with a \"type\"")
    return msg


def encode_status(s: RobotStatus) -> dict:
    return {f: getattr(s, f) for f in STATUS_FIELDS}


def encode_event(e: _ev.Event) -> dict:
    d: dict[str, object] = {"type": type(e).__name__}
    for f in _EVENT_FIELDS.get(type(e), ("time",)):
        v = getattr(e, f)
        if isinstance(v, _ev.BulletInfo):
            v = {b: getattr(v, b) for b in _BULLET_FIELDS}
        d[f] = v
    return d


def encode_intent(i: Intent, error: str | None = None) -> dict:
    d: dict[str, object] = {"type": "intent"}
    for f in INTENT_FIELDS:
        d[f] = getattr(i, f)
    if i.fire_assist_heading is not None:
        d["fire_assist_heading"] = i.fire_assist_heading
    if error:
        d["crashed"] = error
    return d


# -- decoding --------------------------------------------------------------------------------------
def decode_status(d: dict) -> RobotStatus:
    try:
        return RobotStatus(**{f: d[f] for f in STATUS_FIELDS})
    except (KeyError, TypeError) as exc:
        raise ProtocolError(f"bad status ({exc})") from None


def decode_event(d: dict) -> _ev.Event:
    cls = EVENT_CLASSES.get(d.get("type")) if isinstance(d, dict) else None
    if cls is None:
        raise ProtocolError(f"unknown event {d!r:.80}")
    kw = {}
    for f in _EVENT_FIELDS[cls]:
        v = d.get(f)
        if isinstance(v, dict):
            v = _ev.BulletInfo(**{b: v.get(b) for b in _BULLET_FIELDS})
        kw[f] = v
    return cls(**kw)


def _inf_string(v: object) -> object:
    if v == "inf" or v == "+inf":
        return math.inf
    if v == "-inf":
        return -math.inf
    return v


def decode_intent(d: dict, status: RobotStatus | None, last: Intent | None = None) -> Intent:
    """The engine's reading of a bot's INTENT: unknown keys are ignored, missing ones keep the
    robot's current amounts (``status``) and caps (``last``). Values are not checked here: the
    engine checks every Intent at its boundary (``robozoo.arena.commands``).

    """
    i = Intent()
    if status is not None:
        i.distance, i.body_turn = status.distance_remaining, status.turn_remaining
        i.gun_turn, i.radar_turn = status.gun_turn_remaining, status.radar_turn_remaining
    if last is not None:
        i.max_velocity, i.max_turn_rate = last.max_velocity, last.max_turn_rate
        i.adjust_gun_for_body = last.adjust_gun_for_body
        i.adjust_radar_for_body = last.adjust_radar_for_body
        i.adjust_radar_for_gun = last.adjust_radar_for_gun
    for f in INTENT_FIELDS:
        if f in d:
            v = d[f]
            setattr(i, f, _inf_string(v) if f == "distance" else v)
    i.fire_assist_heading = d.get("fire_assist_heading")
    return i


# -- the compact wire of robozoo's own Python runner ----------------------------------------------
# A bot whose hello says ``"wire": "compact-1"`` (robozoo's sandbox runner, ``robozoo.bots.sandbox_runner``)
# gets every later message in a compact binary form instead of JSON lines, and answers in one:
#
# * engine -> bot: a 4-byte little-endian length, then ``marshal`` of ``(KIND, status, events)``:
#   ``status`` the tuple of ``STATUS_FIELDS``, each event ``(index in EVENT_TYPES, *its fields)`` with
#   a bullet as the tuple of its fields. The bot trusts the engine, so it may unmarshal what it gets.
# * bot -> engine: ``INTENT_STRUCT``: the number fields as doubles, the fire-assist heading (NaN:
#   none), one byte of flags (``FLAG_FIELDS``, then "has a fire-assist heading", then "crashed")
#   and the length of the crash text that follows (UTF-8, at most ``MAX_CRASH_TEXT`` bytes). The
#   engine never unmarshals what a bot sends: a fixed struct reads any bytes safely, and every
#   value is checked at the engine's boundary as for every Intent.
#
# It carries exactly what the JSON lines carry (a test plays the same battles both ways) at a
# fraction of the encoding cost: a tick's status and events are a tuple, not a dict of 21 names.
COMPACT_WIRE = "compact-1"
KIND_ROUND, KIND_TICK, KIND_DEATH, KIND_ROUND_END, KIND_BYE = range(5)
INTENT_STRUCT = struct.Struct("<%ddBH" % (len(NUMBER_FIELDS) + 1))
MAX_CRASH_TEXT = 300
_HAS_ASSIST, _CRASHED = 1 << len(FLAG_FIELDS), 1 << (len(FLAG_FIELDS) + 1)
_LENGTH = struct.Struct("<I")
_EVENT_INDEX = {cls: i for i, cls in enumerate(_ev.EVENT_TYPES)}
_status_values = operator.attrgetter(*STATUS_FIELDS)     # a status as the tuple of its fields, in order


def _event_tuple(e: _ev.Event) -> tuple:
    """``(index in EVENT_TYPES, time, *the other fields)``."""
    out = [_EVENT_INDEX[type(e)]]
    for f in _EVENT_FIELDS[type(e)]:
        v = getattr(e, f)
        out.append(tuple(getattr(v, b) for b in _BULLET_FIELDS) if isinstance(v, _ev.BulletInfo) else v)
    return tuple(out)


def compact_message(kind: int, status: RobotStatus | None = None, events=(), event: _ev.Event | None = None) -> bytes:
    """One engine -> bot message on the compact wire (``event``: the round's end)."""
    body = marshal.dumps((kind, None if status is None else _status_values(status),
                          [_event_tuple(e) for e in events] if event is None else [_event_tuple(event)]))
    return _LENGTH.pack(len(body)) + body


def read_compact_message(stream) -> tuple[int, RobotStatus | None, list[_ev.Event]]:
    """The bot's side: the next message from ``stream`` (a binary file); ``(KIND_BYE, None, [])`` at its end."""
    head = stream.read(_LENGTH.size)
    if len(head) < _LENGTH.size:
        return KIND_BYE, None, []
    kind, status, events = marshal.loads(stream.read(_LENGTH.unpack(head)[0]))
    decoded = []
    for index, when, *values in events:       # an event's time is keyword-only (robozoo.arena.events.Event)
        cls = _ev.EVENT_TYPES[index]
        decoded.append(cls(*(_ev.BulletInfo(*v) if isinstance(v, tuple) else v for v in values), time=when))
    return kind, None if status is None else RobotStatus(*status), decoded


def _wire_number(v: object, inf_text: bool = False) -> float:
    """A command number as the JSON wire would carry it to the engine's boundary: a number as
    itself (an int past float range as the largest double of its sign, which the boundary clips as
    it clips the int), ``"inf"`` for the distance, and anything else as NaN (ignored there)."""
    if type(v) is float:
        return v
    if isinstance(v, numbers.Real) and not isinstance(v, bool):
        try:
            return float(v)
        except OverflowError:
            return sys.float_info.max if v > 0 else -sys.float_info.max
        except (TypeError, ValueError):
            return math.nan
    if inf_text and isinstance(v, str) and v in ("inf", "+inf", "-inf"):
        return float(v)
    return math.nan


def compact_intent(i: Intent, error: str | None = None) -> bytes:
    """The bot's answer on the compact wire."""
    flags = 0
    for bit, f in enumerate(FLAG_FIELDS):
        if _values.flag(getattr(i, f)):         # the boundary's reading of the flag the JSON wire would carry
            flags |= 1 << bit
    assist = i.fire_assist_heading
    if assist is not None:
        flags |= _HAS_ASSIST
    text = error.encode("utf-8", "replace")[:MAX_CRASH_TEXT] if error else b""
    if error:
        flags |= _CRASHED
    amounts = [_wire_number(getattr(i, f), f == "distance") for f in NUMBER_FIELDS]
    return INTENT_STRUCT.pack(*amounts, math.nan if assist is None else _wire_number(assist), flags, len(text)) + text


def read_compact_intent(head: bytes) -> tuple[Intent, bool, int]:
    """The engine's reading of the fixed part of a compact answer: the Intent, whether the bot
    crashed, and the length of the crash text that follows (at most ``MAX_CRASH_TEXT``)."""
    *amounts, assist, flags, text_len = INTENT_STRUCT.unpack(head)
    i = Intent()
    for f, v in zip(NUMBER_FIELDS, amounts):
        setattr(i, f, v)
    for bit, f in enumerate(FLAG_FIELDS):
        setattr(i, f, bool(flags >> bit & 1))
    i.fire_assist_heading = assist if flags & _HAS_ASSIST else None
    return i, bool(flags & _CRASHED), min(text_len, MAX_CRASH_TEXT)


def hello(name: str, version: str = "1", advanced: bool = False, **extra: object) -> dict:
    return {"type": "hello", "protocol": PROTOCOL_VERSION, "name": name, "version": version,
            "advanced": bool(advanced), **extra}


def check_hello(msg: dict) -> tuple[str, str, bool]:
    """(name, version, advanced) of a bot's hello; ProtocolError if it is not one we speak."""
    if msg.get("type") != "hello":
        raise ProtocolError(f"expected a hello, got a {msg.get('type')!r:.40} message")
    if msg.get("protocol") != PROTOCOL_VERSION:
        raise ProtocolError(f"speaks protocol {msg.get('protocol')!r:.20}; this engine speaks {PROTOCOL_VERSION}")
    name, version = msg.get("name"), msg.get("version", "")
    if not isinstance(name, str) or not name.strip() or len(name) > 100:
        raise ProtocolError("the hello has no usable \"name\" (a non-empty string)")
    return name.strip(), str(version)[:40], msg.get("advanced") is True
