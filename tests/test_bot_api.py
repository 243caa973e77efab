"""The bot API: blocking calls cost ticks, handlers nest with Robocode's priorities, faults are contained."""
import subprocess
import sys

import pytest

from robozoo.bots.battle import run_battle
from robozoo.arena.commands import Intent
from robozoo.arena.engine import Arena
from robozoo.arena.settings import BattleSettings
from robozoo.bots import AdvancedRobot, Robot
from robozoo.bots.driver import BotDriver
from robozoo.bots.registry import BotError, available, resolve


class Script:
    """Drive one bot against a sitting target in a fixed placement, tick by tick."""

    def __init__(self, bot_cls, me=(400, 100, 0), other=(400, 400, 0)):
        self.arena = Arena(["me", "other"], [bot_cls.advanced, True], BattleSettings(), seed=1)
        self.arena.start_round([me, other])
        self.driver = BotDriver(bot_cls, "me")
        self.intent = self.driver.start_round(self.arena.status(self.arena.bodies[0]))
        self.bot = self.driver.bot

    def tick(self, n=1):
        for _ in range(n):
            events = self.arena.tick([self.intent, Intent()])
            self.intent = self.driver.step(self.arena.status(self.arena.bodies[0]), events[0])
        return self


class Recorder(Robot):
    log: list

    def __init__(self):
        self.log = []

    def run(self):
        yield from self.ahead(100)
        self.log.append(("ahead done", self.time))
        yield from self.turn_gun_left(90)
        self.log.append(("gun done", self.time))
        yield from self.fire(1)
        self.log.append(("fire done", self.time))
        yield from self.do_nothing()
        self.log.append(("nothing done", self.time))


def test_blocking_calls_cost_ticks():
    s = Script(Recorder, other=(100, 500, 0))
    s.tick(40)
    log = dict(s.bot.log)
    # 100 px from rest: accelerate 1..8, brake, exactly 100 px in 16 ticks
    assert s.arena.bodies[0].y == pytest.approx(200)
    assert log["gun done"] - log["ahead done"] == 5          # 90 deg at 20 deg/tick
    assert log["fire done"] - log["gun done"] == 1
    assert log["nothing done"] - log["fire done"] == 1


class StopOnSight(Robot):
    def __init__(self):
        self.seen_at = []
        self.restored = []

    def run(self):
        while True:
            yield from self.ahead(300)

    def on_scanned_robot(self, e):
        self.seen_at.append(self.time)
        yield from self.stop()
        for _ in range(5):
            yield from self.do_nothing()
        yield from self.resume()
        self.restored.append(self.distance_remaining)


def test_stop_in_a_handler_halts_the_move_and_resume_restores_it():
    s = Script(StopOnSight, me=(400, 100, 0), other=(400, 500, 0))
    s.tick(1)                                   # moved 1 px, so the radar line scanned the target
    assert s.bot.seen_at == [1]
    body = s.arena.bodies[0]
    for _ in range(6):                          # stop() and 5 x do_nothing(): standing still
        s.tick()
        assert body.velocity == 0 and body.y == pytest.approx(101)
    s.tick()                                    # resume()
    # Robocode's quirk: a round starts "stopped" with nothing saved, so the first resume()
    # restores no movement and the interrupted ahead(300) ends; run() starts a new one
    assert s.bot.restored == [0]
    s.tick()
    assert body.velocity == 1 and s.bot.seen_at == [1, 9]
    s.tick(7)                                   # seen again: this time stop() saves, resume() restores
    assert s.bot.restored == [0, pytest.approx(298)] and body.velocity == 1


class Dispatch(AdvancedRobot):
    def __init__(self):
        self.order = []

    def run(self):
        self.set_ahead(1000)                                   # into the wall ahead, with the enemy in sight
        while True:
            self.set_scan()
            yield from self.execute()

    def on_scanned_robot(self, e):
        self.order.append(("scan", self.time))

    def on_hit_wall(self, e):
        self.order.append(("wall", self.time))


def test_higher_priority_events_run_first():
    s = Script(Dispatch, me=(400, 560, 0), other=(400, 300, 0))
    s.bot.set_turn_radar_right(180)
    s.tick(12)
    kinds = s.bot.order
    wall_tick = next(t for k, t in kinds if k == "wall")
    same_tick = [k for k, t in kinds if t == wall_tick]
    if "scan" in same_tick:
        assert same_tick.index("wall") < same_tick.index("scan")


class RescanForever(Robot):
    def __init__(self):
        self.handler_starts = 0
        self.after_scan = 0

    def run(self):
        while True:
            yield from self.scan()

    def on_scanned_robot(self, e):
        self.handler_starts += 1
        yield from self.fire(0.1)
        yield from self.scan()
        self.after_scan += 1


def test_scan_restarts_the_handler_while_the_target_stays_in_the_beam():
    s = Script(RescanForever, me=(400, 100, 0), other=(400, 400, 0))
    s.tick(60)
    assert s.bot.handler_starts > 20          # restarted every second tick while the target is ahead
    assert s.bot.after_scan == 0              # never ran past scan(): each rescan interrupted it


class AssistedShooter(Robot):
    def run(self):
        while True:
            yield from self.turn_gun_right(5)

    def on_scanned_robot(self, e):
        yield from self.fire(3)


class AdvancedShooter(AssistedShooter, AdvancedRobot):
    advanced = True


@pytest.mark.parametrize("cls,assisted", [(AssistedShooter, True), (AdvancedShooter, False)])
def test_fire_assist_only_for_basic_robots(cls, assisted):
    s = Script(cls, me=(400, 100, 350), other=(430, 500, 0))
    for _ in range(80):
        s.tick()
        if s.arena.bullets:
            break
    bullet = s.arena.bullets[0]
    import math
    toward = math.degrees(math.atan2(430 - 400, 500 - 100)) % 360
    if assisted:
        assert bullet.heading == pytest.approx(toward, abs=1e-9)
    else:
        assert bullet.heading != pytest.approx(toward, abs=1e-6)


class Crasher(Robot):
    def run(self):
        yield from self.ahead(50)
        raise RuntimeError("boom")


class Hanger(Robot):
    def run(self):
        yield from self.ahead(20)
        while True:
            pass


def test_a_crashing_bot_is_disabled_and_the_battle_goes_on():
    result = run_battle([Crasher, "spinbot"], rounds=2, seed=1)
    assert result.crashes["crasher"] == 2
    assert result.totals["spinbot"].firsts == 2


def test_a_hanging_bot_skips_turns_and_is_disabled():
    result = run_battle([Hanger, "sittingduck"], rounds=1, seed=1, turn_budget_ms=5)
    assert result.crashes["hanger"] == 1
    assert result.skipped_turns["hanger"] >= 1
    assert len(result.rounds) == 1


LOG = []


class Counter(Robot):
    def __init__(self):
        self.per_round = 0

    def run(self):
        self.per_round += 1
        self.battle.rounds = getattr(self.battle, "rounds", 0) + 1
        LOG.append((self.per_round, self.battle.rounds))
        yield from self.ahead(10)


def test_a_hanging_bot_is_stopped_even_without_a_budget():
    result = run_battle([Hanger, "sittingduck"], rounds=2, seed=1, hang_timeout_s=0.3)
    assert result.crashes["hanger"] == 2 and result.skipped_turns["hanger"] == 0


def test_per_battle_state_survives_rounds_per_round_state_resets():
    LOG.clear()
    run_battle([Counter, "sittingduck"], rounds=3, seed=1, inactivity_time=10)
    assert LOG == [(1, 1), (1, 2), (1, 3)]
    LOG.clear()
    run_battle([Counter, "sittingduck"], rounds=1, seed=1, inactivity_time=10)
    assert LOG == [(1, 1)]                       # a new battle starts with fresh battle state


def test_unknown_and_broken_bots_give_one_line_errors(tmp_path):
    with pytest.raises(BotError, match="unknown bot 'nosuchbot': `tournament bots` lists every bot") as err:
        resolve("nosuchbot")
    assert "\n" not in str(err.value)
    with pytest.raises(BotError, match="unknown bot 'sample.Wals': did you mean sample.Walls\\?"):
        resolve("sample.Wals")
    bad = tmp_path / "bad.py"
    bad.write_text("import nosuchmodule\n")
    with pytest.raises(BotError, match="failed to import"):
        resolve(f"{bad}:Bot")
    good = tmp_path / "mine.py"
    good.write_text("from robozoo.bots import Robot\nclass Mine(Robot):\n    pass\nclass NotABot:\n    pass\n")
    assert resolve(f"{good}:Mine").__name__ == "Mine"
    with pytest.raises(BotError, match="has no class 'Other'"):
        resolve(f"{good}:Other")
    with pytest.raises(BotError, match="is not a robot"):
        resolve(f"{good}:NotABot")
    assert {"sittingduck", "corners", "walls", "spinbot"} <= set(available())


def test_melee_of_ten_robots():
    bots = ["spinbot", "walls", "corners", "sittingduck"] * 2 + ["spinbot", "walls"]
    result = run_battle(bots, rounds=1, seed=3)
    assert len(result.names) == 10 and len(set(result.names)) == 10
    assert "walls (1)" in result.names
    places = sum(s.firsts + s.seconds + s.thirds for s in result.rounds[0].scores.values())
    assert places >= 3


def test_battles_without_a_learning_bot_never_import_torch():
    code = ("import sys; from robozoo.bots.battle import run_battle; import robozoo.arena, robozoo.bots.registry; "
            "robozoo.bots.registry.available(); run_battle(['corners', 'walls'], rounds=1); "
            "assert 'torch' not in sys.modules, 'torch was imported'")
    subprocess.run([sys.executable, "-c", code], check=True)
