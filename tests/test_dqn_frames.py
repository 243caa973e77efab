"""The frame renderer draws what the agent knows at the right pixels; stacks restart per round."""
import math

import numpy as np

from robozoo.agents.dqn.frames import (BULLET_SHADE, ENEMY_SHADE, SELF_SHADE, FrameStack, RobotView, Scene,
                               render, stack_frames, to_pixel)


def test_robot_at_known_position_lights_expected_pixels():
    img = render(Scene(RobotView(400.0, 300.0, 0.0)))
    assert img.shape == (80, 80) and img.dtype == np.uint8
    # 800x600 -> 80x60, padded with 10 black rows above and below
    assert img[40, 40] == SELF_SHADE
    assert img[:10].max() == 0 and img[70:].max() == 0
    lit = np.argwhere(img > 0)
    assert lit[:, 0].min() >= 37 and lit[:, 0].max() <= 43
    assert lit[:, 1].min() >= 37 and lit[:, 1].max() <= 43


def test_y_axis_points_up_and_corners_map():
    assert to_pixel(0, 600) == (0.0, 10.0)
    assert to_pixel(800, 0) == (80.0, 70.0)
    img = render(Scene(RobotView(100.0, 500.0, 90.0)))
    r, c = np.unravel_index(np.argmax(img), img.shape)
    assert abs(c - 10) <= 2 and abs(r - 20) <= 2


def test_triangle_points_along_heading():
    # heading 90 = east: more lit mass left of the centre (the base) than right (the tip)
    img = render(Scene(RobotView(400.0, 300.0, 90.0))).astype(int)
    base, tip = img[:, 37:40].sum(), img[:, 41:44].sum()
    assert base > tip > 0
    north = render(Scene(RobotView(400.0, 300.0, 0.0))).astype(int)
    assert north[41:44].sum() > north[37:40].sum()   # base below (rows grow downwards)


def test_enemy_and_bullets_have_their_own_shades():
    img = render(Scene(RobotView(100.0, 100.0, 0.0), [RobotView(700.0, 500.0, 180.0)], [(400.0, 300.0)]))
    c, r = (int(v) for v in to_pixel(700.0, 500.0))
    assert img[r, c] == ENEMY_SHADE
    c, r = (round(v) for v in to_pixel(400.0, 300.0))
    assert 0 < img[r - 1:r + 1, c - 1:c + 1].max() <= BULLET_SHADE


def test_frame_stack_repeats_first_frame_and_restarts():
    frames = [np.full((80, 80), i, np.uint8) for i in range(6)]
    stacks = stack_frames(frames)
    assert [int(s[:, 0, 0].tolist()[0]) for s in stacks] == [0, 0, 0, 0, 1, 2]
    assert stacks[5][:, 0, 0].tolist() == [2, 3, 4, 5]
    fs = FrameStack()
    fs.push(frames[3])
    fs.reset()                    # a new round: nothing of the old one leaks in
    assert fs.push(frames[1])[:, 0, 0].tolist() == [1, 1, 1, 1]


def test_pettingzoo_wrapper_gives_knowledge_stacks_and_paper_reward():
    from robozoo.agents.dqn.wrappers import ParallelKnowledgeFrames
    from robozoo.arena import parallel_env
    env = ParallelKnowledgeFrames(parallel_env(num_robots=2))
    obs, infos = env.reset(seed=1)
    assert all(o.shape == (4, 80, 80) and o.dtype == np.uint8 for o in obs.values())
    assert all(np.array_equal(o[0], o[3]) for o in obs.values())     # a round starts with 4 copies
    spin = np.array([0, 10, 0, 0, 0, 8], np.float32)               # turn: the radar sweeps with the body
    for _ in range(40):
        obs, rewards, terms, truncs, infos = env.step({a: spin for a in env.agents})
    assert all((o[-1] == ENEMY_SHADE).any() for o in obs.values())  # each has scanned the other
    assert all("energy_reward" in infos[a] for a in infos)


def _enemy_centre(img):
    rows, cols = np.nonzero(img == ENEMY_SHADE)
    return rows.mean(), cols.mean()


def test_egocentric_frame_puts_the_gun_up_and_the_aim_on_the_centre_column():
    from robozoo.agents.dqn.frames import EGO_SCALE, WALL_SHADE, render_egocentric
    # gun east, rival 300 px east: straight above the agent, 300 * 0.08 = 24 px up
    img = render_egocentric(Scene(RobotView(300.0, 300.0, 90.0), [RobotView(600.0, 300.0, 0.0)], gun_heading=90.0))
    r, c = _enemy_centre(img)
    assert abs(c - 40) < 1.0 and abs(r - (40 - 300 * EGO_SCALE)) < 1.5
    assert img[40, 40] == SELF_SHADE
    # the same rival with the gun turned 10 degrees left of it: right of the centre column
    left = render_egocentric(Scene(RobotView(300.0, 300.0, 80.0), [RobotView(600.0, 300.0, 0.0)], gun_heading=80.0))
    r2, c2 = _enemy_centre(left)
    assert c2 - 40 > 3.0 and abs(r2 - r) < 1.5
    # a rival beyond the frame's reach is drawn on its edge, in its true direction
    far = render_egocentric(Scene(RobotView(50.0, 300.0, 90.0), [RobotView(750.0, 300.0, 0.0)], gun_heading=90.0))
    rf, cf = _enemy_centre(far)
    assert rf < 5 and abs(cf - 40) < 1.0
    # beyond the walls the ground is grey: an agent near the west wall facing north has it on its left
    wall = render_egocentric(Scene(RobotView(100.0, 300.0, 0.0), gun_heading=0.0))
    assert wall[40, 5] == WALL_SHADE and wall[40, 75] == 0


def test_fitted_egocentric_frame_keeps_every_distance_legible():
    from robozoo.agents.dqn.frames import FIT_EDGE, FIT_HALFWAY, WALL_SHADE, render_egocentric
    def up(me_x: float, rival_x: float) -> float:   # gun east, rival due east: px above the centre
        img = render_egocentric(Scene(RobotView(me_x, 300.0, 90.0), [RobotView(rival_x, 300.0, 0.0)], gun_heading=90.0), fit=True)
        r, c = _enemy_centre(img)
        assert abs(c - 40) < 1.0                     # aimed is still the centre column
        return 40 - r
    assert abs(up(300.0, 300.0 + FIT_HALFWAY) - FIT_EDGE / 2) < 1.0    # halfway to the edge
    near, mid, far = up(300.0, 400.0), up(300.0, 600.0), up(50.0, 750.0)
    assert near < mid < far < FIT_EDGE and far - mid > 4.0             # 700 px is not pinned to the edge
    # from a corner facing the field, the ground 820 px ahead is still drawn black; beyond FIT_EDGE and behind, grey
    corner = render_egocentric(Scene(RobotView(20.0, 20.0, 45.0), gun_heading=45.0), fit=True)
    assert corner[40 - 25, 40] == 0 and corner[1, 40] == WALL_SHADE and corner[40 + 10, 40] == WALL_SHADE


def test_true_size_rival_spans_the_angle_it_truly_spans():
    """frames-ego-true: a rival's icon shrinks with its distance, so touching the centre column is a hit."""
    from robozoo.agents.dqn.frames import FRAME_STYLES
    def lit_columns(distance: float, bearing: float, style: str = "frames-ego-true") -> set[int]:
        b = math.radians(bearing)
        scene = Scene(RobotView(100.0, 300.0, 90.0), [RobotView(100.0 + distance * math.cos(b), 300.0 - distance * math.sin(b), 0.0)],
                      gun_heading=90.0)
        img = FRAME_STYLES[style](scene).astype(int)
        rows = img[:36, :] - FRAME_STYLES[style](Scene(scene.me, [], gun_heading=90.0))[:36, :]
        return {int(c) for c in np.nonzero(rows.max(axis=0) > 30)[0]}
    near, far = lit_columns(150.0, 0.0), lit_columns(600.0, 0.0)
    assert {39, 40} <= near and {39, 40} <= far and len(far) < len(near)     # aimed: both straddle the centre
    # 600 px away, a hit needs the gun within atan(18 / 600) = 1.7 deg: at 1 deg the icon still touches
    # the centre line, at 4 deg (a miss) it lies wholly to one side of it; the fitted view draws both alike
    assert 39 in lit_columns(600.0, 1.0) and 40 in lit_columns(600.0, 1.0)
    assert min(lit_columns(600.0, 4.0)) >= 40
    assert 39 in lit_columns(600.0, 4.0, "frames-ego-fit")


class _FrameRecorder:
    """A scripted policy on the paper's actions that keeps every frame the ``dqn`` robot draws."""

    actions = ("turn_right_10", "turn_left_10", "ahead_5", "back_5", "fire_1")

    def __init__(self, kind, choose, opening_scan=False):
        self.obs, self.choose, self.opening_scan, self.frames = kind, choose, opening_scan, []

    def begin_round(self, seed):
        pass

    def observe(self, frame, reward):
        self.frames.append(frame)
        return self.choose(len(self.frames))

    def finish(self, reward, done, won):
        pass


def _record(policy, seed):
    from robozoo.agents.dqn.bot import DQNRobot
    from robozoo.bots.battle import run_battle
    run_battle([type("Probe", (DQNRobot,), {"policy": policy}), "sittingduck"], rounds=1, seed=seed)
    return policy.frames


def test_every_frame_kind_plays_a_battle():
    from robozoo.agents.dqn.observation import OBS_KINDS
    for kind in (k for k in OBS_KINDS if k.startswith("frames")):
        # turn right (the radar sweeps), fire now and then
        frames = _record(_FrameRecorder(kind, lambda n: 0 if n % 5 else 4), seed=3)
        assert frames and all(f.shape == (80, 80) and f.dtype == np.uint8 for f in frames)
        assert any((f == ENEMY_SHADE).any() for f in frames), kind   # the rival was scanned and drawn


def test_opening_scan_shows_the_rival_in_the_first_frame():
    seen = {}
    for scan in (False, True):
        # ahead, back: the body (and so the radar) never turns
        frames = _record(_FrameRecorder("frames-ego", lambda n: 2 if n % 2 else 3, opening_scan=scan), seed=5)
        seen[scan] = (frames[0] == ENEMY_SHADE).any()
    assert seen == {False: False, True: True}
