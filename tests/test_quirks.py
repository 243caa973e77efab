"""One tick-level test per real-engine quirk (README, "Fidelity to real Robocode").

Each quirk was found by replaying real Robocode 1.9.3.9 battles (``tools/fidelity.py``) and is
also pinned by a golden trace (``tests/golden/``, ``tests/test_golden.py``). These tests pin the
rule itself, in a setting built to show it; ``python -m tools.mutate`` checks that breaking any
of them fails a test.
"""
from __future__ import annotations

import math

import pytest

from robozoo.arena import rules
from robozoo.arena.commands import Intent
from robozoo.arena.engine import Arena
from robozoo.arena.settings import BattleSettings
from robozoo.arena.events import (BulletHitBulletEvent, DeathEvent, HitByBulletEvent, HitRobotEvent,
                          ScannedRobotEvent)
from robozoo.bots import AdvancedRobot, Robot
from robozoo.bots.battle import run_battle


def make_arena(positions, advanced=None, **config):
    names = [f"r{i}" for i in range(len(positions))]
    a = Arena(names, list(advanced or [True] * len(positions)), BattleSettings(**config), seed=1)
    a.start_round(positions)
    return a


def events_of(kind, evs):
    return [e for e in evs if isinstance(e, kind)]


# ------------------------------------------------------------------ event aging
class SlowHandler(Robot):
    """Drives toward the target (a scan every tick); the first sighting blocks its handler 4 ticks."""

    log: list = []

    def run(self):
        type(self).log = []
        yield from self.ahead(150)

    def on_scanned_robot(self, e):
        type(self).log.append((self.time, e.time))
        if len(type(self).log) == 1:
            for _ in range(4):
                yield from self.do_nothing()


def test_events_older_than_two_ticks_are_dropped():
    play([SlowHandler, "sittingduck"], [(400, 100, 0), (400, 400, 0)], ticks=20)
    first, second = SlowHandler.log[:2]
    assert first[0] == first[1]
    # the sightings queued while the handler blocked: only this and the last tick's survive,
    # and the older of the two is dispatched first
    assert second == (first[0] + 4, first[0] + 3)
    assert all(now - seen <= 1 for now, seen in SlowHandler.log)


class _Stop(Exception):
    pass


def play(bots, positions, ticks, rounds=1, hook=None, **kw):
    """run_battle from fixed positions, ended after ``ticks`` ticks of the last round."""
    def on_tick(arena):
        if hook is not None:
            hook(arena)
        if arena.round_num == rounds - 1 and arena.time >= ticks:
            raise _Stop
    try:
        run_battle(bots, rounds=rounds, seed=1, start_positions=positions, on_tick=on_tick, **kw)
    except _Stop:
        pass


# ------------------------------------------------------------------ round starts stopped
class StopResume(Robot):
    """stop(); resume() in the first and the second sighting; logs the distance left after each."""

    log: list = []

    def run(self):
        type(self).log = []
        yield from self.ahead(100)
        while True:
            yield from self.ahead(100)

    def on_scanned_robot(self, e):
        if len(type(self).log) >= 2:
            return
        yield from self.stop()
        yield from self.resume()
        type(self).log.append(self.distance_remaining)


def test_a_round_starts_stopped_so_the_first_stop_resume_loses_the_move():
    play([StopResume, "sittingduck"], [(400, 100, 0), (400, 500, 0)], ticks=60)
    first, second = StopResume.log
    assert first == 0.0                   # the first stop() saved nothing: the move is lost
    assert second > 0.0                   # later pairs save and restore it


# ------------------------------------------------------------------ parallel bullets
def _cool(a):
    for b in a.bodies:
        b.gun_heat = 0.0


def test_bullets_on_one_line_never_collide_but_crossing_ones_do():
    a = make_arena([(400, 100, 0), (400, 500, 180)])
    _cool(a)
    hits = {0: [], 1: []}
    a.tick([Intent(fire_power=1), Intent(fire_power=1)])
    for _ in range(30):
        ev = a.tick([None, None])
        for i in (0, 1):
            assert not events_of(BulletHitBulletEvent, ev[i])
            hits[i] += events_of(HitByBulletEvent, ev[i])
    assert hits[0] and hits[1]            # they passed through each other and both hit

    a = make_arena([(300, 100, 45), (500, 100, -45)])   # paths cross at (400, 200)
    _cool(a)
    a.tick([Intent(fire_power=3), Intent(fire_power=3)])
    crossed = []
    for _ in range(20):
        ev = a.tick([None, None])
        crossed += events_of(BulletHitBulletEvent, ev[0])
    assert crossed


# ------------------------------------------------------------------ the ram hit box
def _ram(a):
    for _ in range(40):
        ev = a.tick([Intent(distance=math.inf)] + [Intent() for _ in a.bodies[1:]])
        if events_of(HitRobotEvent, ev[0]):
            return
    raise AssertionError("no ram")


def test_after_a_ram_the_hit_box_stays_where_the_collision_happened():
    # r0 drives east into r1; r2 waits below with a cool gun
    a = make_arena([(300, 300, 90), (350, 300, 0), (0, 0, 0)])
    a.bodies[2].reset(330, 100, 0)
    _ram(a)
    mover = a.bodies[0]
    step = mover.box_x - mover.x
    assert step > 0 and mover.box_y == mover.y       # moved back by its step; the box did not move
    # a bullet fired north through the strip only the stale box covers hits the mover
    a.bodies[2].reset(mover.x + rules.HALF_ROBOT + step / 2, 100, 0)
    a.bodies[2].gun_heat = 0.0
    a.tick([Intent(), Intent(), Intent(fire_power=3)])
    victims = []
    for _ in range(30):
        ev = a.tick([Intent(), Intent(), Intent()])
        victims += [i for i in (0, 1) if events_of(HitByBulletEvent, ev[i])]
        if victims:
            break
    assert victims == [0]
    # once the mover moves again the box follows it
    a.tick([Intent(distance=-20), Intent(), Intent()])
    assert (mover.box_x, mover.box_y) == pytest.approx((mover.x, mover.y), abs=1e-4)


# ------------------------------------------------------------------ radians and the heading snap
def test_angles_step_in_radians_a_full_gun_turn_takes_19_ticks():
    a = make_arena([(400, 300, 0), (100, 100, 0)])
    a.tick([Intent(gun_turn=360), None])
    ticks = 1
    while a.bodies[0].gun_turn != 0.0:
        a.tick([None, None])
        ticks += 1
    assert ticks == 19                    # 18 x toRadians(20) falls a hair short of 2 pi


def test_a_completed_body_turn_snaps_the_heading_to_the_axis():
    a = make_arena([(400, 300, 0), (100, 100, 0)])
    a.tick([Intent(body_turn=90), None])
    while a.bodies[0].body_turn != 0.0:
        a.tick([None, None])
    assert a.bodies[0].heading_rad == math.pi / 2 and a.bodies[0].heading == 90.0
    a.tick([Intent(body_turn=-90), None])
    while a.bodies[0].body_turn != 0.0:
        a.tick([None, None])
    assert a.bodies[0].heading_rad == 0.0


# ------------------------------------------------------------------ fire assist
@pytest.mark.parametrize("advanced,radar_with_gun,assisted", [
    (False, True, True), (False, False, False), (True, True, False)])
def test_fire_assist_needs_a_basic_robot_whose_radar_turned_with_its_gun(advanced, radar_with_gun, assisted):
    a = make_arena([(400, 100, 0), (400, 500, 0)], advanced=[advanced, True])
    me = a.bodies[0]
    me.gun_heat = 0.0
    # the scan tick: the gun turns 5 degrees; the radar turns with it unless held back (it then
    # still scans along its unmoved line, straight at the target)
    ev = a.tick([Intent(gun_turn=5, adjust_radar_for_gun=not radar_with_gun), Intent()])
    seen = events_of(ScannedRobotEvent, ev[0])
    assert seen
    # the heading bots.Robot asks for when fire() is the first call in on_scanned_robot
    assist = rules.normalize_absolute(me.heading + seen[0].bearing)
    a.tick([Intent(fire_power=1, fire_assist_heading=assist, adjust_radar_for_gun=not radar_with_gun), Intent()])
    bullet = a.bullets[0]
    assert bullet.heading == pytest.approx(assist if assisted else 5.0, abs=1e-9)


# ------------------------------------------------------------------ halt at endTimer > 120
def test_robots_are_halted_122_ticks_after_the_last_death():
    # r1 is drained and zapped (inactivity 0); r0 keeps sending a fresh 1-degree turn every tick
    a = make_arena([(400, 300, 0), (100, 100, 0)], inactivity_time=0)
    a.drain(1)
    death = None
    turned = []
    while not a.round_over:
        before = a.bodies[0].heading_rad
        ev = a.tick([Intent(gun_turn=0, body_turn=1.0), Intent()])
        if death is None and events_of(DeathEvent, ev[1]):
            death = a.time
        if death is not None and a.bodies[0].heading_rad != before:
            turned.append(a.time - death)
    assert death is not None
    assert max(turned) == rules.WIN_HALT_TICKS + 2     # the last command runs at death + 122
    assert a.time - death == rules.ROUND_END_TICKS     # and the round ends 150 ticks after


# ------------------------------------------------------------------ bullet kill bonus
def test_bullet_kill_bonus_is_a_fifth_of_the_damage_dealt_to_the_victim():
    a = make_arena([(400, 100, 0), (400, 300, 0)])
    shooter, victim = a.bodies
    _ram_damage = 0.0
    victim.energy = 10.0
    shooter.gun_heat = 0.0
    a.tick([Intent(fire_power=3), Intent()])
    for _ in range(30):
        a.tick([Intent(), Intent()])
        if not victim.alive:
            break
    assert not victim.alive
    assert shooter.score.bullet_damage == pytest.approx(10.0)           # capped at the energy left
    assert shooter.score.bullet_kill_bonus == pytest.approx(rules.BULLET_KILL_BONUS_FRACTION * 10.0)
    assert rules.BULLET_KILL_BONUS_FRACTION == 0.20


# ------------------------------------------------------------------ single-precision hit-box corners
def test_hit_box_corners_are_single_precision():
    # Robocode's BoundingRectangle is a Rectangle2D.Float: x - 18 is rounded to a float
    a = make_arena([(100.1, 300, 0), (400, 300, 0)])
    b = a.bodies[0]
    import struct
    f32 = struct.unpack("f", struct.pack("f", 100.1 - 18))[0]
    assert b.box_x - rules.HALF_ROBOT == f32 != 100.1 - 18


# ------------------------------------------------------------------ the interruptible flag
class Rescanner(Robot):
    """Round 0: stands still sweeping its gun; round 1: drives at the target (a sighting every
    tick). on_scanned_robot fires and rescans; on_win blocks until the round ends. Logs each
    handler's start and shot, per round."""

    log: list = []

    def run(self):
        if self.round_num == 0:
            type(self).log = []
            while True:
                yield from self.turn_gun_right(5)
        yield from self.ahead(1000)

    def on_scanned_robot(self, e):
        type(self).log.append((self.round_num, "start"))
        yield from self.fire(1)
        type(self).log.append((self.round_num, "fired"))
        yield from self.scan()

    def on_win(self, e):
        while True:
            yield from self.do_nothing()


def _round(rnd):
    return [what for r, what in Rescanner.log if r == rnd]


def _kill_when_rescanning(victim):
    """on_tick hook: after the rescanner's first shot (it is now inside scan()), drain ``victim``;
    with inactivity time 0 the zap destroys it in the next tick, the tick of the scan."""
    done = []

    def hook(arena):
        if arena.round_num == 0 and not done and Rescanner.log.count((0, "fired")) >= 1:
            done.append(arena.time)
            arena.drain(victim)
    return hook, done


def test_a_round_that_ends_inside_scan_leaves_the_flag_set_for_the_next_round():
    # Robocode's EventManager lives for the battle and reset() keeps the interruptible flags; the
    # target dies while the rescanner is inside scan(), whose tick dispatches on_win, which blocks
    # until the round is over: the flag is never restored, so next round the first handler is
    # restarted by the next sighting before it fires (golden trace tracker-fire-won-in-scan)
    hook, done = _kill_when_rescanning(1)
    play([Rescanner, "sittingduck"], [(400, 100, 0), (400, 500, 0)], ticks=12, rounds=2, hook=hook,
         inactivity_time=0)
    assert done
    assert _round(0)[:2] == ["start", "fired"]           # a fresh battle: the handler runs to its scan()
    assert _round(1)[:3] == ["start", "start", "fired"]  # next round: interrupted before it fired


def test_a_robot_that_dies_inside_scan_starts_the_next_round_clean():
    # the scan() it dies in still returns (only its next blocking call throws), restoring the flag
    # (golden trace tracker-spinbot-died-in-scan)
    hook, done = _kill_when_rescanning(0)
    play([Rescanner, "sittingduck"], [(400, 100, 0), (400, 500, 0)], ticks=12, rounds=2, hook=hook,
         inactivity_time=0)
    assert done
    assert _round(1)[:2] == ["start", "fired"]


# ------------------------------------------------------------------ results frozen at the last death
def test_hits_after_the_last_death_count_in_the_current_score_but_not_in_the_results():
    # r0 fires at r1 far away, then dies (drained; the zap of inactivity time 0 destroys it); its
    # bullet lands after the death: Robocode's totals were taken at the death (generateTotals)
    a = make_arena([(400, 100, 0), (400, 500, 0)], inactivity_time=0)
    shooter = a.bodies[0]
    shooter.gun_heat = 0.0
    a.tick([Intent(fire_power=3), Intent()])
    a.drain(0)
    hit_after_death = False
    for _ in range(40):
        ev = a.tick([Intent(), Intent()])
        if events_of(HitByBulletEvent, ev[1]):
            hit_after_death = not shooter.alive
            break
    assert hit_after_death
    assert a.round_scores()["r0"].bullet_damage == pytest.approx(16.0)     # Robocode's current score
    assert a.result_scores()["r0"].bullet_damage == 0.0                    # what the results get
    assert a.result_scores()["r1"].last_survivor_bonus == rules.LAST_SURVIVOR_BONUS_PER_ROBOT


# ------------------------------------------------------------------ inactivity energy across rounds
def test_energy_spent_toward_the_inactivity_reset_carries_over_to_the_next_round():
    # 6 energy of shots in round 0 and 6 in round 1: the 10 is reached in round 1 (the counter
    # resets there), so its zap starts later than an idle round's tick 452
    a = make_arena([(100, 100, 0), (700, 500, 180)])
    zap_start = []
    for rnd in range(2):
        if rnd:
            a.start_round([(100, 100, 0), (700, 500, 180)])
        shooter = a.bodies[0]
        for _ in range(2):
            shooter.gun_heat = 0.0
            a.tick([Intent(fire_power=3), Intent()])
        while a.bodies[1].energy == 100.0 and a.time < 600:
            a.tick([Intent(), Intent()])
        zap_start.append(a.time)
    assert zap_start[0] == 452
    assert zap_start[1] == 452 + 2 - 1      # reset by the second shot of round 1 (tick 2)


# ------------------------------------------------------------------ the movement saved by stop()
class Saver(AdvancedRobot):
    """Round 0: a stop()/resume() pair (saves nothing: rounds start stopped), then a stop() that
    saves the move in progress. Round 1: resume() first thing, and log what it restored."""

    restored: list = []

    def run(self):
        if self.round_num == 0:
            type(self).restored = []
            self.set_ahead(300)
            yield from self.execute()
            yield from self.stop()
            yield from self.resume()
            self.set_ahead(300)
            yield from self.execute()
            yield from self.stop()                 # saves about 299 px to go
        else:
            yield from self.resume()
            type(self).restored.append(self.distance_remaining)
        while True:
            yield from self.do_nothing()


def test_the_first_resume_of_a_round_restores_what_the_last_round_saved():
    # StandardRobotProxy.initializeRound sets isStopped but keeps the saved movement
    def hook(arena):
        if arena.round_num == 0 and arena.time == 10:
            arena.drain(1)
    play([Saver, "sittingduck"], [(400, 100, 0), (400, 500, 0)], ticks=5, rounds=2, hook=hook,
         inactivity_time=0)
    assert len(Saver.restored) == 1 and Saver.restored[0] > 290
