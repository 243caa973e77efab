"""Replays: record, store, load, and every export checked by its pixels (GIF, MP4, the web page in
headless Chromium), the tournament commands, and real Robocode records in the same viewer."""
import os
import shutil
import sqlite3
import subprocess
from pathlib import Path

import cv2
import numpy as np
import pytest

from robozoo.arena import replay_html, replay_video
from robozoo.arena.replay import Recorder, Replay, ReplayError
from robozoo.bots.battle import run_battle

ROOT = Path(__file__).resolve().parents[1]
BOTS, SEED, ROUNDS = ["corners", "walls"], 5, 2


@pytest.fixture(scope="module")
def recorded():
    rec = Recorder({"title": "corners vs walls"})
    result = run_battle(BOTS, rounds=ROUNDS, seed=SEED, on_tick=rec)
    return rec.replay(), result


def _rerun_states():
    states = []

    def on_tick(arena):
        states.append([(b.x, b.y, b.heading, b.gun_heading, b.radar_heading, b.energy, b.alive)
                       for b in arena.bodies])
    run_battle(BOTS, rounds=ROUNDS, seed=SEED, on_tick=on_tick)
    return np.array(states, dtype=np.float64)


def test_round_trip_matches_a_rerun_of_the_same_seed_tick_by_tick(recorded):
    replay, result = recorded
    blob = replay.to_bytes()
    loaded = Replay.from_bytes(blob)
    rerun = _rerun_states()
    assert loaded.ticks == len(rerun) == result.ticks
    assert len(loaded.rounds) == ROUNDS and [r["ticks"] for r in loaded.rounds] == [r.ticks for r in result.rounds]
    # positions, headings, energy: the same on every tick, to the file's 0.01 fixed point
    assert np.abs(loaded.robots[:, :, :6] - rerun[:, :, :6]).max() <= 0.005 + 1e-9
    assert ((loaded.flags & 1).astype(bool) == rerun[:, :, 6].astype(bool)).all()
    # round results and the battle total at the last tick are the battle's
    for r, rr in zip(loaded.rounds, result.rounds):
        assert r["result"] == pytest.approx({n: s.total for n, s in rr.scores.items()})
        assert r["survivors"] == rr.survivors
    assert loaded.battle_scores(loaded.ticks - 1) == pytest.approx([result.totals[n].total for n in loaded.names])
    assert len(loaded.bullets) == len(replay.bullets) > 0 and (loaded.events == replay.events).all()
    assert len(blob) < 40 * loaded.ticks          # compact: tens of bytes a tick, not kilobytes
    with pytest.raises(ReplayError):
        Replay.from_bytes(b"RZREPLAY1\n" + blob[10:40])
    with pytest.raises(ReplayError):
        Replay.from_bytes(b"not a replay")


def _robot_pixel_ok(img, x, y, rgb, tol=40, radius=4):
    """Some pixel within ``radius`` of (x, y) has the robot's colour (within ``tol``)."""
    x, y = int(round(x)), int(round(y))
    patch = img[max(0, y - radius):y + radius + 1, max(0, x - radius):x + radius + 1].astype(int)
    return bool((np.abs(patch - np.array(rgb)).max(axis=2) <= tol).any())


def _picture_xy(replay, g, i, scale):
    return replay.robots[g, i, 0] * scale, (replay.height - replay.robots[g, i, 1]) * scale


def _moving_tick(replay):
    """A tick where both robots are alive and away from where they were 30 ticks before."""
    for g in range(40, replay.ticks):
        if (replay.flags[g] & 1).all() and np.abs(replay.robots[g, :, :2] - replay.robots[g - 30, :, :2]).min() > 60:
            return g
    pytest.fail("no tick with both robots moving: the recorded battle no longer shows what the picture tests need")


def test_gif_and_mp4_have_the_frames_and_draw_the_robots_where_they_are(recorded, tmp_path):
    from PIL import Image
    replay, _ = recorded
    g = _moving_tick(replay)
    ticks = list(range(g - 10, g + 1))
    scale = 0.5
    n = replay_video.write_gif(tmp_path / "b.gif", replay_video.frames(replay, ticks, scale=scale), fps=10)
    m = replay_video.write_mp4(tmp_path / "b.mp4", replay_video.frames(replay, ticks, scale=scale), fps=10)
    assert n == m == len(ticks)
    gif = Image.open(tmp_path / "b.gif")
    assert gif.n_frames == len(ticks)
    gif.seek(len(ticks) - 1)
    gif_img = np.array(gif.convert("RGB"))
    cap = cv2.VideoCapture(str(tmp_path / "b.mp4"))
    frames = []
    while True:
        ok, f = cap.read()
        if not ok:
            break
        frames.append(cv2.cvtColor(f, cv2.COLOR_BGR2RGB))
    assert len(frames) == len(ticks)
    for img, tol in ((gif_img, 40), (frames[-1], 60)):
        for i in range(2):
            x, y = _picture_xy(replay, g, i, scale)
            assert _robot_pixel_ok(img, x, y, replay_video.color(i), tol), (i, x, y)
            # ... and not where it was 30 ticks earlier
            x0, y0 = _picture_xy(replay, g - 30, i, scale)
            assert not _robot_pixel_ok(img, x0, y0, replay_video.color(i), 30, radius=2), (i, x0, y0)


def _chromium():
    for name in ("chromium", "chromium-browser", "google-chrome", "google-chrome-stable"):
        path = shutil.which(name)
        if path:
            return path
    return None


def _chromium_cmd(profile: Path, size=(900, 420), budget_ms: int = 2000) -> list[str]:
    """Headless Chromium, no network chatter, a fresh profile; virtual time runs the page's timers."""
    return [_chromium(), "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
            "--disable-background-networking", "--disable-component-update", "--disable-sync",
            "--disable-extensions", "--disable-default-apps", "--hide-scrollbars", "--force-device-scale-factor=1",
            f"--user-data-dir={profile}", f"--window-size={size[0]},{size[1]}", f"--virtual-time-budget={budget_ms}"]


def screenshot(html: Path, fragment: str, out: Path, size=(900, 420)) -> np.ndarray:
    """Load the page in headless Chromium (no network, fresh profile) and return its screenshot."""
    from PIL import Image
    cmd = _chromium_cmd(out.parent / f"profile-{out.stem}", size) + [f"--screenshot={out}",
                                                                    html.resolve().as_uri() + fragment]
    proc = subprocess.run(cmd, capture_output=True, text=True, timeout=90, env={**os.environ, "HOME": str(out.parent)})
    assert out.is_file(), proc.stderr[-2000:]
    return np.array(Image.open(out).convert("RGB"))


@pytest.mark.skipif(_chromium() is None, reason="headless Chromium not installed (apt-get install -y chromium; "
                    ".ci/run installs it)")
def test_html_page_draws_the_tick_in_headless_chromium(recorded, tmp_path):
    replay, _ = recorded
    g = _moving_tick(replay)
    scale = 0.5
    page = replay_html.write_html(tmp_path / "r.html", [replay], scale=scale)
    text = page.read_text()
    assert "http://" not in text and "https://" not in text and "<script src" not in text   # self-contained
    img = screenshot(page, f"#t={g}", tmp_path / "shot.png")
    for i in range(2):
        x, y = _picture_xy(replay, g, i, scale)
        assert _robot_pixel_ok(img, x, y, replay_video.color(i), 30), (i, x, y)
        x0, y0 = _picture_xy(replay, g - 30, i, scale)
        assert not _robot_pixel_ok(img, x0, y0, replay_video.color(i), 30, radius=2), (i, x0, y0)
    # it plays: 2 s of (virtual) time at 2x is about 120 ticks
    dom = subprocess.run(_chromium_cmd(tmp_path / "p2") + ["--dump-dom", page.resolve().as_uri() + "#t=10&play=1&speed=2"],
                         capture_output=True, text=True, timeout=90).stdout
    played = int(dom.split('data-tick="', 1)[1].split('"', 1)[0])
    assert played > 40, played
    # the page agrees with the OpenCV frame of the same tick over the arena (same drawing rules)
    ref = replay_video.frame(replay, g, scale=scale, panel=False)
    shot = img[:ref.shape[0], :ref.shape[1]].astype(int)
    assert (np.abs(shot - ref).max(axis=2) <= 40).mean() > 0.97


def test_tournament_record_and_replay_commands(tmp_path, capsys):
    from robozoo.tournament.cli import main
    db = tmp_path / "t.sqlite"
    assert main(["run", "--bots", "dqn,walls", "--mode", "series", "--rounds", "1", "--record", "--workers", "1",
                 "--quiet", "--db", str(db), "--out", ""]) == 0
    with sqlite3.connect(db) as c:
        (tid, idx, size), = c.execute("SELECT tournament, idx, length(data) FROM replays").fetchall()
    assert size > 1000
    capsys.readouterr()
    assert main(["replay", "--db", str(db), "--list"]) == 0
    assert f"{tid[:8]}:{idx}" in capsys.readouterr().out
    out = tmp_path / "o"
    assert main(["replay", "--db", str(db), "--gif", str(out / "a.gif"), "--every", "50", "--mp4", str(out / "a.mp4"),
                 "--max-frames", "4", "--html", str(out / "a.html"), "--save", str(out / "a.rzr")]) == 0
    assert all((out / f).stat().st_size > 0 for f in ("a.gif", "a.mp4", "a.html", "a.rzr"))
    saved = Replay.load(out / "a.rzr")
    assert saved.labels == ["dqn", "walls"] and saved.meta["bots"] == ["dqn", "walls"]
    # the DQN's view: the battle played again, each decision's frame and Q-values beside the arena
    assert main(["replay", f"{tid[:6]}:{idx}", "--db", str(db), "--dqn", "--save", str(out / "d.rzr")]) == 0
    assert "differs" not in capsys.readouterr().err
    d = Replay.load(out / "d.rzr")
    ov = d.overlay
    assert ov["frames"].shape[1:] == (80, 80) and len(ov["q"]) == len(ov["ticks"]) > 10
    assert ov["q"].shape[1] == len(ov["actions"]) and (ov["chosen"] == ov["q"].argmax(1)).all()
    g = int(ov["ticks"][5])
    pic = replay_video.frame(d, g, scale=0.5)
    assert pic.shape[1] > replay_video.frame(saved, g, scale=0.5).shape[1]          # the overlay column
    # bad input is one line
    assert main(["replay", "--db", str(db), "nosuch:3"]) == 2
    assert main(["replay", "--db", str(tmp_path / "none.sqlite")]) == 2
    assert main(["replay", "--file", str(out / "a.gif")]) == 2


def test_dqn_overlay_replays_the_paper_agent_s_own_battle(tmp_path, capsys):
    """dqn-paper plays with an opening radar sweep and exploratory runs: the overlay's rerun must too."""
    from robozoo.tournament.cli import main
    db = tmp_path / "t.sqlite"
    assert main(["run", "--bots", "dqn-paper,sittingduck", "--mode", "series", "--rounds", "1", "--record",
                 "--workers", "1", "--quiet", "--db", str(db), "--out", "", "--seed", "91"]) == 0
    with sqlite3.connect(db) as c:
        (tid, idx), = c.execute("SELECT tournament, idx FROM replays").fetchall()
    capsys.readouterr()
    assert main(["replay", f"{tid[:6]}:{idx}", "--db", str(db), "--dqn", "--save", str(tmp_path / "d.rzr")]) == 0
    assert "differs" not in capsys.readouterr().err
    assert len(Replay.load(tmp_path / "d.rzr").overlay["ticks"]) > 10


def test_watch_draws_in_the_terminal_and_records(tmp_path, capsys):
    from robozoo.tournament.cli import main
    from robozoo.tournament.replay import terminal_view
    assert main(["watch", "--bots", "corners,walls", "--rounds", "1", "--speed", "0", "--max-ticks", "60",
                 "--record", str(tmp_path / "w.rzr")]) == 0
    rp = Replay.load(tmp_path / "w.rzr")
    assert rp.ticks == 60
    text = terminal_view(rp, 59, cols=40, rows=12).plain
    assert "tick 60" in text and "corners" in text and sum(text.count(c) for c in "↑↗→↘↓↙←↖") >= 2


def test_a_real_robocode_record_loads_and_plays_beside_robozoo(tmp_path):
    from tools import replay_real
    real, doc = replay_real.load_golden("corners-walls")
    assert real.meta["engine"].startswith("real Robocode") and real.rounds[0]["first_turn"] == 0
    start = doc["rounds_recorded"][0]["start"]
    assert real.robots[0, 0, 0] == pytest.approx(start["corners"]["x"], abs=0.01)
    one, zoo = replay_real.side_by_side(real, doc["rounds_recorded"], doc["bots"], doc["seed"])
    assert "agree" in zoo.meta["divergence"]["text"]          # the golden trace is replayed exactly
    k = min(one.ticks, zoo.ticks) - 1
    assert np.abs(one.robots[1:k + 1, :, :2] - zoo.robots[:k, :, :2]).max() < 0.02   # turn t beside turn t
    pics = list(replay_video.frames_side_by_side([one, zoo], [50], ["real", "robozoo"], scale=0.5))
    assert pics[0].shape[1] > 2 * replay_video.frame(one, 50, scale=0.5).shape[1]
    page = replay_html.write_html(tmp_path / "s.html", [one, zoo], titles=["real", "robozoo"],
                                  note=zoo.meta["divergence"]["text"])
    assert page.read_text().count("RZREPLAY") >= 1
