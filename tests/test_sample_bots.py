"""The 12 Robocode sample bots: each plays without crashing and behaves as section 3 of the spec says."""
from __future__ import annotations

import pytest

from robozoo.bots.battle import run_battle
from robozoo.bots.registry import resolve
from robozoo.bots.table import BY_NAME, SAMPLE_BOTS
from robozoo.bots.standard.corners import Corners



def test_all_twelve_samples_are_registered():
    assert len(SAMPLE_BOTS) == 12


@pytest.mark.parametrize("name", SAMPLE_BOTS)
def test_sample_bot_plays_without_crashing(name):
    opponent = "spinbot" if name != "spinbot" else "walls"
    result = run_battle([name, opponent], rounds=1, seed=3)
    assert resolve(name).__name__ == BY_NAME[name].target.split(":")[1]
    assert result.crashes == {name: 0, opponent: 0}
    assert result.rounds[0].ticks > 0


def _track(bots, rounds, seed, name):
    """Per tick (time, x, y, heading, velocity) of robot ``name``."""
    samples = []

    def on_tick(arena):
        b = arena.by_name[name]
        if b.alive:
            samples.append((arena.time, b.x, b.y, b.heading, b.velocity))

    run_battle(bots, rounds=rounds, seed=seed, on_tick=on_tick)
    return samples


def test_walls_runs_clockwise_along_the_walls():
    # clockwise with the wall on its left: west along the bottom, north up the left side, ...
    clockwise = {(None, 18.0): 270.0, (18.0, None): 0.0, (None, 582.0): 90.0, (782.0, None): 180.0}
    moving = [s for s in _track(["walls", "sittingduck"], 1, 2, "walls") if s[0] > 100 and abs(s[4]) > 0]
    on_wall = 0
    for _, x, y, heading, _ in moving:
        for (wx, wy), h in clockwise.items():
            if (wx is None or abs(x - wx) < 1e-6) and (wy is None or abs(y - wy) < 1e-6) and abs(heading - h) < 1e-6:
                on_wall += 1
                break
    assert moving and on_wall / len(moving) > 0.95


def test_spinbot_circles_at_speed_5_turning_6_25_degrees_per_tick():
    track = _track(["spinbot", "sittingduck"], 1, 4, "spinbot")[:200]
    turns = [round((b[3] - a[3]) % 360.0, 9) for a, b in zip(track, track[1:]) if a[4] == 5.0 and b[4] == 5.0]
    assert len(turns) > 100
    assert turns.count(6.25) / len(turns) > 0.9


def test_ramfire_scores_by_ramming_the_sitting_duck():
    score = run_battle(["ramfire", "sittingduck"], rounds=3, seed=5).totals["ramfire"]
    ram = score.ram_damage + score.ram_kill_bonus
    # real Robocode (35 rounds): ram 1753 of 4998 damage points; it only fires while touching
    assert score.ram_kill_bonus > 0
    assert 0.2 < ram / (ram + score.bullet_damage + score.bullet_kill_bonus) < 0.6


def test_fire_never_moves_unless_hit():
    track = _track(["fire", "sittingduck"], 2, 6, "fire")
    assert len({(x, y) for _, x, y, _, _ in track}) <= 2       # one start spot per round


class _LoggingCorners(Corners):
    """Corners that logs (corner for the next round, whether it survived) at each round end."""

    log: list = []

    def on_round_ended(self, e):
        type(self).log.append((self.battle.corner, self.energy > 0))


@pytest.mark.parametrize("opponent", ["sittingduck", "walls"])
def test_corners_moves_on_after_a_lost_round_and_keeps_its_corner_otherwise(opponent):
    _LoggingCorners.log = []
    run_battle([_LoggingCorners, opponent], rounds=4, seed=7)
    corner = 0                                  # the static corner starts at 0 (top-left)
    for next_corner, survived in _LoggingCorners.log:
        assert next_corner == (corner if survived else {0: 90, 90: 180, 180: -90, -90: 0}[corner])
        corner = next_corner
    survived = [s for _, s in _LoggingCorners.log]
    assert all(survived) if opponent == "sittingduck" else not all(survived)


def test_tracker_trackfire_and_target_react_to_their_opponent():
    totals = run_battle(["tracker", "target"], rounds=2, seed=8).totals
    assert totals["tracker"].bullet_damage > totals["target"].bullet_damage == 0
    # Target moves (turnLeft 65, ahead 100) each time it has lost 20 more energy
    track = _track(["trackfire", "target"], 1, 9, "target")
    assert len({(round(x, 6), round(y, 6)) for _, x, y, _, _ in track}) > 1
