"""Rule tests with the numbers of Robocode's published rules, on the real engine tick."""
import math

import pytest

from robozoo.arena import rules
from robozoo.bots.battle import run_battle
from robozoo.arena.commands import Intent
from robozoo.arena.engine import Arena
from robozoo.arena.settings import BattleSettings
from robozoo.arena.events import BulletHitEvent, HitByBulletEvent, HitRobotEvent, HitWallEvent, ScannedRobotEvent


def make_arena(positions, advanced=(True, True), **config):
    names = [f"r{i}" for i in range(len(positions))]
    a = Arena(names, list(advanced), BattleSettings(**config), seed=1)
    a.start_round(positions)
    return a


def idle(a):
    return [Intent() for _ in a.bodies]


def test_stopping_from_full_speed_covers_12px():
    a = make_arena([(400, 100, 0), (100, 500, 90)])
    go = Intent(distance=math.inf)
    while a.bodies[0].velocity < 8:
        a.tick([go, None])
    y0 = a.bodies[0].y
    stop = Intent(distance=0)
    speeds = []
    while a.bodies[0].velocity > 0:
        a.tick([stop, None])
        speeds.append(a.bodies[0].velocity)
    assert speeds == [6, 4, 2, 0]
    assert a.bodies[0].y - y0 == pytest.approx(12)


def test_move_of_100px_stops_exactly():
    a = make_arena([(400, 100, 0), (100, 500, 90)])
    a.tick([Intent(distance=100), None])
    for _ in range(30):
        a.tick([None, None])
    assert a.bodies[0].y == pytest.approx(200) and a.bodies[0].velocity == 0


def test_turn_rate_at_full_speed_is_4_degrees():
    assert math.degrees(rules.body_turn_rate(8)) == pytest.approx(4) and rules.body_turn_rate(0) == math.radians(10)
    a = make_arena([(400, 100, 0), (100, 500, 90)])
    while a.bodies[0].velocity < 8:
        a.tick([Intent(distance=math.inf), None])
    h0 = a.bodies[0].heading
    a.tick([Intent(distance=math.inf, body_turn=90), None])
    assert a.bodies[0].heading - h0 == pytest.approx(4)


@pytest.mark.parametrize("power,speed,damage,heat", [(0.1, 19.7, 0.4, 1.02), (1, 17, 4, 1.2),
                                                     (2, 14, 10, 1.4), (3, 11, 16, 1.6)])
def test_bullet_speed_damage_heat(power, speed, damage, heat):
    assert rules.bullet_speed(power) == pytest.approx(speed)
    assert rules.bullet_damage(power) == pytest.approx(damage)
    assert rules.gun_heat(power) == pytest.approx(heat)
    assert rules.bullet_hit_bonus(power) == pytest.approx(3 * power)


def test_first_shot_possible_at_tick_30_and_bullet_hits():
    # r0 faces r1 straight north; it asks to fire every tick
    a = make_arena([(400, 100, 0), (400, 400, 0)])
    fired_at = None
    for _ in range(40):
        a.tick([Intent(fire_power=1), None])
        if a.bullets and fired_at is None:
            fired_at = a.time
            assert a.bullets[0].y == pytest.approx(100 + 17)   # first step in the same tick
    # gun heat 3.0 cools by 0.1 a tick: it reaches 0 at tick 30, so the shot leaves at tick 31's load
    assert fired_at == 31
    assert a.bodies[0].energy == pytest.approx(99)
    hit = None
    for _ in range(30):
        ev = a.tick([None, None])
        if any(isinstance(e, HitByBulletEvent) for e in ev[1]):
            hit = ev
            break
    assert hit is not None
    assert any(isinstance(e, BulletHitEvent) for e in hit[0])
    assert a.bodies[1].energy == pytest.approx(96)
    assert a.bodies[0].energy == pytest.approx(102)
    assert a.bodies[0].score.bullet_damage == pytest.approx(4)


def test_gun_heat_reaches_zero_at_tick_30():
    a = make_arena([(400, 100, 0), (100, 500, 90)])
    heats = []
    for _ in range(31):
        a.tick(idle(a))
        heats.append(a.bodies[0].gun_heat)
    assert heats[28] > 0 and heats[29] == 0          # status after tick 30


@pytest.mark.parametrize("advanced,expected", [(True, 100 - 3), (False, 100)])
def test_wall_damage_only_for_advanced_robots(advanced, expected):
    a = make_arena([(400, 300, 90), (100, 500, 0)], advanced=(advanced, True))
    hits = []
    for _ in range(80):
        ev = a.tick([Intent(distance=math.inf), None])
        hits += [e for e in ev[0] if isinstance(e, HitWallEvent)]
        if hits:
            break
    assert hits and hits[0].bearing == pytest.approx(0)
    assert a.bodies[0].energy == pytest.approx(expected)     # speed 8: 8/2 - 1 = 3


def test_robot_leaving_the_field_is_pushed_back_onto_the_boundary():
    a = make_arena([(700, 300, 60), (100, 500, 0)])
    for _ in range(100):
        a.tick([Intent(distance=math.inf), None])
        b = a.bodies[0]
        assert 18 <= b.x <= 800 - 18 and 18 <= b.y <= 600 - 18
    assert b.x == pytest.approx(800 - 18)
    assert b.velocity == 0 or b.x == pytest.approx(782)


def test_ram_costs_both_0_6_and_scores_1_2_for_the_mover():
    a = make_arena([(400, 300, 0), (400, 380, 90)])
    ram_events = None
    for _ in range(40):
        ev = a.tick([Intent(distance=math.inf), Intent()])
        if any(isinstance(e, HitRobotEvent) for e in ev[0]):
            ram_events = ev
            break
    assert ram_events is not None
    mover, victim = a.bodies
    assert mover.energy == pytest.approx(99.4) and victim.energy == pytest.approx(99.4)
    assert mover.score.ram_damage == pytest.approx(1.2) and victim.score.ram_damage == 0
    mine = [e for e in ram_events[0] if isinstance(e, HitRobotEvent)][0]
    theirs = [e for e in ram_events[1] if isinstance(e, HitRobotEvent)][0]
    assert mine.is_my_fault and not theirs.is_my_fault
    assert mover.velocity == 0
    # the mover cannot turn its body in the next tick
    h = mover.heading
    a.tick([Intent(body_turn=30), Intent()])
    assert mover.heading == h


def test_sitting_duck_never_scans():
    a = make_arena([(400, 100, 0), (400, 400, 180)])
    scans = 0
    for _ in range(200):
        ev = a.tick([Intent(), Intent()])
        scans += sum(isinstance(e, ScannedRobotEvent) for e in ev[0])
    assert scans == 0
    # but an explicit scan along the radar line sees the robot in front
    ev = a.tick([Intent(scan=True), Intent()])
    assert any(isinstance(e, ScannedRobotEvent) for e in ev[0])


def test_radar_sweep_sees_robot_inside_the_slice():
    a = make_arena([(400, 300, 0), (600, 300, 0)])
    ev = a.tick([Intent(radar_turn=45), None])             # sweeps 0..45: robot at 90 not seen
    assert not any(isinstance(e, ScannedRobotEvent) for e in ev[0])
    ev = a.tick([Intent(radar_turn=45), None])             # 45..90: seen
    seen = [e for e in ev[0] if isinstance(e, ScannedRobotEvent)]
    assert seen and seen[0].bearing == pytest.approx(90) and seen[0].distance == pytest.approx(200)


def test_inactivity_zap_after_450_idle_ticks():
    a = make_arena([(100, 100, 0), (600, 500, 0)])
    energies = []
    for _ in range(470):
        a.tick(idle(a))
        energies.append(a.bodies[0].energy)
    assert energies[450] == 100                      # status after tick 451
    assert energies[452] < 100
    assert energies[469] == pytest.approx(100 - 0.1 * (469 - 450))


def test_one_vs_one_round_scores_add_up():
    result = run_battle(["spinbot", "sittingduck"], rounds=3, seed=2)
    for rnd in result.rounds:
        win, lose = rnd.scores["spinbot"], rnd.scores["sittingduck"]
        assert rnd.survivors == ["spinbot"]
        assert win.survival == 50 and win.last_survivor_bonus == 10 and win.firsts == 1
        assert lose.seconds == 1 and lose.total == 0
        # all 100 energy went to SpinBot's bullet damage (capped at the victim's energy) or rams
        assert win.bullet_damage + win.ram_damage / 2 == pytest.approx(100, abs=1e-6)
        assert win.bullet_kill_bonus + win.ram_kill_bonus > 0
        assert win.total == pytest.approx(win.survival + win.last_survivor_bonus + win.bullet_damage
                                          + win.bullet_kill_bonus + win.ram_damage + win.ram_kill_bonus)
    totals = result.totals
    assert totals["spinbot"].firsts == 3


def test_same_seed_same_battle_every_tick():
    def trace(seed):
        ticks = []
        res = run_battle(["corners", "walls"], rounds=2, seed=seed,
                         on_tick=lambda a: ticks.append(tuple((b.x, b.y, b.heading, b.energy) for b in a.bodies)))
        return ticks, [s.as_dict() for s in res.totals.values()]
    assert trace(5) == trace(5)
    assert trace(5) != trace(6)


def test_round_ends_about_150_ticks_after_the_last_death():
    ticks = []
    res = run_battle(["spinbot", "sittingduck"], rounds=1, seed=4,
                     on_tick=lambda a: ticks.append(all(b.alive for b in a.bodies)))
    last_both_alive = max(i for i, both in enumerate(ticks) if both) + 1
    assert res.rounds[0].ticks == last_both_alive + 1 + 150


# -- one home for the battle settings (robozoo.arena.settings) ---------------------------------------------
def test_every_entry_point_takes_its_defaults_from_arena_settings():
    import inspect

    from robozoo.arena.settings import DEFAULT
    from robozoo.tournament import robocode_files, schedule
    sig = inspect.signature(run_battle).parameters
    assert {k: sig[k].default for k in DEFAULT.as_dict()} == DEFAULT.as_dict()
    s = schedule.Settings()
    assert {k: getattr(s, k) for k in DEFAULT.as_dict()} == DEFAULT.as_dict()
    assert Arena(["a", "b"], [True, True]).config is DEFAULT
    from robozoo.arena.pettingzoo_env import RobocodeParallelEnv
    from robozoo.bots.vector_env import ArenaVectorEnv
    for make in (RobocodeParallelEnv, ArenaVectorEnv):
        sig = inspect.signature(make.__init__).parameters
        assert {k: sig[k].default for k in ("width", "height", "gun_cooling_rate", "inactivity_time")} == {
            k: getattr(DEFAULT, k) for k in ("width", "height", "gun_cooling_rate", "inactivity_time")}
    assert robocode_files.DEFAULTS["width"] == DEFAULT.width


@pytest.mark.parametrize("w,h,ok", [(400, 400, True), (5000, 5000, True), (399, 600, False),
                                    (800, 5001, False), (73, 73, False)])
def test_the_cli_and_the_engine_accept_the_same_fields(w, h, ok):
    from robozoo.tournament.cli import UsageError, parse_field
    try:
        BattleSettings(width=w, height=h)
        engine_ok = True
    except ValueError:
        engine_ok = False
    try:
        parse_field(f"{w}x{h}")
        cli_ok = True
    except UsageError:
        cli_ok = False
    assert engine_ok == cli_ok == ok
