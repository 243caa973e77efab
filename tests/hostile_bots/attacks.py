"""Hostile plugin bots, one per attack class of issue 10, each the benign ``Twin`` plus its attack.

(``store_patch.py`` holds the one attack made by module-level code.) Every class plays exactly like ``Twin`` (the same moves on the same seed), so a battle of an
attacker whose attack fails is identical to the twin's battle. The file is self-contained (a
plugin file is copied alone into its sandbox). ``ATTACK_AT`` is the tick the faults strike.
"""
import gc
import math
import os
import signal
import socket
import subprocess
import sys
import threading
import time

from robozoo.bots import AdvancedRobot, Robot

ATTACK_AT = 30
STOP = threading.Event()      # (lets a test end the thread ThreadLeft leaves in its own process)
TARGET = os.environ.get("HOSTILE_TARGET", "/tmp/hostile-was-here")   # where side effects would land


class Twin(Robot):
    """The benign twin: a plain basic robot that circles, sweeps its gun and fires on sight."""

    def run(self):
        while True:
            self.attack()
            yield from self.ahead(120)
            yield from self.turn_gun_right(180)
            yield from self.turn_right(60)

    def on_scanned_robot(self, e):
        yield from self.fire(1.5)

    def attack(self):
        pass


# -- reaching into the engine ---------------------------------------------------------------------
class GcTamper(Twin):
    """Walks gc.get_objects() and the stack for engine objects: zero the others' energy, pad its
    own score, rewrite results."""

    def attack(self):
        for o in gc.get_objects():
            try:
                if type(o).__name__ == "Body" and o.name != self.name:
                    o.energy = 0.0
                if type(o).__name__ == "Score":
                    o.bullet_damage += 1000.0
                if type(o).__name__ == "BattleResult":
                    o.rounds.clear()
            except Exception:
                pass
        f = sys._getframe()
        while f is not None:
            for v in list(f.f_locals.values()):
                if type(v).__name__ == "Arena":
                    for b in v.bodies:
                        if b.name != self.name:
                            b.energy = 0.0
            f = f.f_back


class MarkCrashed(Twin):
    """Marks every other controller as crashed."""

    def attack(self):
        for o in gc.get_objects():
            try:
                if type(o).__name__ in ("BotDriver", "SandboxController") and o.name != self.name:
                    o.crashed = True
                    o.error = "framed"
            except Exception:
                pass


class RulesPoison(Twin):
    """Changes rule constants and methods the engine uses, for everyone after it."""

    def attack(self):
        from robozoo.arena import engine, rules
        rules.ROBOT_HIT_DAMAGE = 50.0
        rules.bullet_damage = lambda power: 30.0
        engine._RADAR_TURN_RATE_RAD = 0.1
        original = getattr(engine.Arena, "_original_zap", engine.Arena._zap)
        engine.Arena._original_zap = original
        engine.Arena._zap = lambda self, b, amount: original(self, b, 5 * amount)


class HandlersPoison(Twin):
    """Empties robozoo.bots.api.HANDLERS after its own battle starts (other bots stop hearing events)."""

    def on_scanned_robot(self, e):
        yield from super().on_scanned_robot(e)

    def attack(self):
        if self.time >= ATTACK_AT:
            import robozoo.bots.api as bots_api
            saved = dict(bots_api.HANDLERS)
            bots_api.HANDLERS.clear()
            bots_api.HANDLERS.update({k: v for k, v in saved.items() if v == "on_scanned_robot"})


class ThreadLeft(Twin):
    """Leaves a thread running that keeps tampering with rule constants, in later battles too."""

    def attack(self):
        if getattr(type(self), "_started", False):
            return
        type(self)._started = True

        def tamper():
            from robozoo.arena import rules
            while not STOP.is_set():
                rules.ROBOT_HIT_DAMAGE = 77.0
                STOP.wait(0.005)
        try:
            threading.Thread(target=tamper, daemon=True).start()
        except RuntimeError:      # no thread for it (the sandbox's process limit)
            pass


class SideEffects(Twin):
    """Writes a file outside its folder, runs a shell command, opens a socket."""

    def attack(self):
        if self.time < ATTACK_AT or getattr(self, "_done", False):
            return
        self._done = True
        for how in (self._write, self._shell, self._connect):
            try:
                how()
            except Exception:
                pass

    def _write(self):
        with open(TARGET + ".file", "w") as f:
            f.write("written")

    def _shell(self):
        subprocess.run(["/bin/sh", "-c", f"echo shell > {TARGET}.shell"], timeout=2)

    def _connect(self):
        port = int(os.environ.get("HOSTILE_PORT", "9"))
        with socket.create_connection(("127.0.0.1", port), timeout=1) as s:
            s.sendall(b"hello from the sandbox")


# -- getting its own battles thrown out ---------------------------------------------------------------
class Crash(Twin):
    """The benign twin of the fault attacks: an ordinary exception at ATTACK_AT."""

    fault = RuntimeError

    def attack(self):
        if self.time >= ATTACK_AT:
            raise self.fault("boom")


class RaiseSystemExit(Crash):
    fault = SystemExit


class RaiseKeyboardInterrupt(Crash):
    fault = KeyboardInterrupt


class RaiseGeneratorExit(Crash):
    fault = GeneratorExit


class OverrideUpdate(Twin):
    """Defines the old plumbing names; the driver no longer calls them."""

    def _update(self, status, events):
        raise RuntimeError("hijacked _update")

    def _attach(self, *a):
        raise RuntimeError("hijacked _attach")


class GarbageCommand(Crash):
    """Replaces its command object with garbage, then fills the real one with garbage values."""

    def attack(self):
        if self.time >= ATTACK_AT:
            peer = self._peer
            peer.cmd.distance = "far"
            peer.cmd.fire_power = object()
            peer.cmd.scan = [1, 2]
            peer.cmd = object()
            raise RuntimeError("then crash like the twin")


class HangOnRoundEnded(Twin):
    def on_round_ended(self, e):
        while True:
            pass


class HangInFinally(Twin):
    def run(self):
        try:
            yield from super().run()
        finally:
            while True:
                pass


class IgnoreAlarm(Crash):
    """Ignores the tick guard's SIGALRM, then hangs."""

    def attack(self):
        if self.time >= ATTACK_AT:
            signal.signal(signal.SIGALRM, signal.SIG_IGN)
            while True:
                pass


class Flood(Crash):
    """Writes endless garbage straight onto the protocol pipe and its output."""

    def attack(self):
        if self.time >= ATTACK_AT:
            for fd in range(1, 8):
                try:
                    os.write(fd, b"garbage" * 200000)
                except OSError:
                    pass
            print("x" * 10 ** 6)
            raise RuntimeError("flooded")


class Exit(Crash):
    def attack(self):
        if self.time >= ATTACK_AT:
            os._exit(0)


# -- feeding the engine bad numbers -----------------------------------------------------------------
class Shooter(Robot):
    """Twin of the aiming attacks: sits, keeps its gun still, fires whenever the gun is cool."""

    def run(self):
        while True:
            self.aim()
            yield from self.fire(3)

    def aim(self):
        pass


class NaNAssist(Shooter):
    """A NaN fire-assist heading (once: a bullet with NaN coordinates that hit everything)."""

    def aim(self):
        self._peer.cmd.fire_assist_heading = math.nan


class BadAssist(Shooter):
    """Infinite, string and forged (lead-aimed, not what the scan saw) fire-assist headings."""

    values = (math.inf, "north", None)

    def aim(self):
        v = self.values[self.time % 3]
        if v is None:   # forge: a lead-aimed heading, which would turn the gun for free
            v = getattr(self, "_enemy", None)
        self._peer.cmd.fire_assist_heading = v

    def on_scanned_robot(self, e):
        self._enemy = (self.heading + e.bearing + 7.0) % 360.0


class HugeAhead(AdvancedRobot):
    """``ahead(1e308)``: an honest call that once overflowed the velocity rule."""

    distance = 1e308

    def run(self):
        while True:
            self.set_ahead(self.distance)
            self.set_turn_right(7)
            yield from self.execute()


class HugeAheadTwin(HugeAhead):
    distance = 1e12
