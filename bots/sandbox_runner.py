"""Inside the sandbox: import one plugin bot and play it over the bot protocol.

``python -I -m robozoo.bots.sandbox_runner SPEC [--check] [--json-wire]`` (``robozoo.bots.sandbox`` starts it
through ``run(argv)`` under ``python -I -S``, after setting the import path and where robozoo's
packages are: ``_BOOT`` there). It sits beside the ``sandbox`` package, not
in it, so that a bot's start imports none of the controller's modules (``subprocess``,
``tempfile``, the cgroups, ...): only what playing the bot needs. ``SPEC`` is ``path/file.py:Class``, an
entry-point name, or ``wheel-site:FOLDER:NAME`` (a wheel bot: the entry point ``NAME`` of the
package installed in ``FOLDER``, its folder bound read-only in the jail, ``robozoo.bots.wheels``). The plugin is driven by the ordinary ``robozoo.bots.driver.BotDriver`` and every
message is translated to and from ``robozoo.bots.protocol``: its hello is a JSON line asking for the
compact wire, and the battle is then played on it (``--json-wire``: on JSON lines, as an ``exec:``
bot plays, which the tests compare it with). ``--check`` imports the plugin,
builds one instance, answers the hello (with ``"error"`` if that failed) and exits: how the
tournament validates plugins without importing them itself.

The protocol runs on private copies of the standard input and output taken before the plugin is
imported; file descriptors 0 and 1 then point at /dev/null and ``sys.stdout`` at standard error,
so a plugin's prints cannot corrupt the protocol.
"""
from __future__ import annotations

import os
import sys


def _take_protocol_fds():
    proto_in = os.fdopen(os.dup(0), "rb")          # buffered: readline is one read, not one per byte
    proto_out = os.fdopen(os.dup(1), "wb", buffering=0)
    null = os.open(os.devnull, os.O_RDWR)
    os.dup2(null, 0)
    os.dup2(2, 1)
    os.close(null)
    sys.stdin = open(os.devnull)
    sys.stdout = sys.stderr
    return proto_in, proto_out


def main(argv: list[str]) -> int:
    proto_in, proto_out = _take_protocol_fds()
    from robozoo.bots import protocol
    from robozoo.bots.driver import BotDriver, describe
    from robozoo.bots import wheels
    from robozoo.bots.registry import BotError, bot_name, load_from_site, resolve

    check = "--check" in argv
    compact = "--json-wire" not in argv         # the compact wire unless asked for JSON lines (tests compare the two)
    args = [a for a in argv if a not in ("--check", "--json-wire")]
    if not args:
        return 2
    spec = args[0]

    def send(msg: dict) -> None:
        proto_out.write(protocol.dumps(msg))

    site = None
    if spec.startswith(wheels.SITE_PREFIX):
        site, name = spec[len(wheels.SITE_PREFIX):].rsplit(":", 1)
    else:
        name = bot_name(spec)
    try:
        cls = load_from_site(site, name) if site else resolve(spec)
    except BaseException as exc:   # SystemExit or KeyboardInterrupt at import is a failure too
        why = str(exc) if isinstance(exc, BotError) else f"failed to import ({describe(exc)})"
        send(protocol.hello(name, error=why))
        return 0
    if check:
        try:
            cls()
        except BaseException as exc:
            send(protocol.hello(name, error=f"it failed to construct ({describe(exc)})"))
            return 0
    send(protocol.hello(name, version=str(getattr(cls, "version", "1")),
                        advanced=bool(getattr(cls, "advanced", False)), module=getattr(cls, "__module__", ""),
                        **({"wire": protocol.COMPACT_WIRE} if compact else {})))
    if check:
        return 0
    from robozoo.bots.console import StreamConsole
    driver = BotDriver(cls, name)
    driver.console = StreamConsole(sys.stderr)      # tracebacks join the prints in the sandbox log
    if compact:
        return _play_compact(driver, proto_in, proto_out)
    status = None
    for line in proto_in:
        try:
            msg = protocol.loads(line)
            kind = msg["type"]
            if kind == "bye":
                break
            if kind in ("round", "tick", "death"):
                status = protocol.decode_status(msg["status"])
            if kind == "round":
                intent = driver.start_round(status)
            elif kind == "tick":
                intent = driver.step(status, [protocol.decode_event(e) for e in msg.get("events", [])])
            elif kind == "death":
                driver.died(status, [protocol.decode_event(e) for e in msg.get("events", [])])
                continue
            elif kind == "round_end":
                driver.end_round(protocol.decode_event(msg["event"]))
                continue
            else:
                continue
        except protocol.ProtocolError as exc:
            print(f"runner: {exc}", file=sys.stderr)
            return 3
        send(protocol.encode_intent(intent, (driver.errors[-1] if driver.errors else driver.error)
                                    if driver.crashed else None))
    return 0


def _play_compact(driver, proto_in, proto_out) -> int:
    """The battle on the compact wire (``robozoo.bots.protocol``): what the JSON loop above does, in
    tuples and one fixed-size answer a tick."""
    from robozoo.bots import protocol
    while True:
        kind, status, events = protocol.read_compact_message(proto_in)
        if kind == protocol.KIND_BYE:
            return 0
        if kind == protocol.KIND_ROUND:
            intent = driver.start_round(status)
        elif kind == protocol.KIND_TICK:
            intent = driver.step(status, events)
        elif kind == protocol.KIND_DEATH:
            driver.died(status, events)
            continue
        else:
            driver.end_round(events[0])
            continue
        proto_out.write(protocol.compact_intent(intent, (driver.errors[-1] if driver.errors else driver.error)
                                                if driver.crashed else None))


def run(argv: list[str]) -> None:
    try:
        code = main(argv)
    except BaseException:   # the plugin tore the runner down (it raised from a finalizer, ...)
        code = 4
    os._exit(code)    # no atexit handlers or finalizers of the plugin's


if __name__ == "__main__":
    run(sys.argv[1:])
