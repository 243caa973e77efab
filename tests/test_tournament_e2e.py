"""Real tournaments, small: every mode, the files they write, resumption after kill -9, faulty
plugins, worker death, the Ray backend, the example plugin package and the t-test protocol."""
import importlib.util
import json
import os
import shutil
import signal
import sqlite3
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import pytest

from robozoo.tournament.cli import main

ROOT = Path(__file__).resolve().parents[1]

FAULTY = textwrap.dedent('''
    import os, time
    from robozoo.bots import Robot

    class Crasher(Robot):
        def run(self):
            yield from self.ahead(50)
            raise RuntimeError("boom")

    class Sleeper(Robot):          # too slow for its tick budget, every tick
        def run(self):
            while True:
                time.sleep(0.01)
                yield from self.turn_right(5)

    class Hanger(Robot):           # never returns from its tick
        def run(self):
            yield from self.ahead(20)
            while True:
                pass

    class Killer(Robot):           # takes its worker process down, once (two of its battles may start
        def run(self):             # at the same moment: only the one that creates the marker dies)
            try:
                os.close(os.open(os.environ["KILLER_MARKER"], os.O_CREAT | os.O_EXCL | os.O_WRONLY))
            except FileExistsError:
                pass
            else:
                os._exit(3)
            while True:
                yield from self.turn_right(10)

    class BadInit(Robot):
        def __init__(self):
            raise ValueError("no can do")
''')


@pytest.fixture
def faulty(tmp_path):
    p = tmp_path / "faulty.py"
    p.write_text(FAULTY)
    return p


def run_cli(capsys, *argv):
    rc = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    assert rc == 0, err
    return out, err


def comparable(doc):
    """A JSON document less what may differ between two runs of the same tournament."""
    doc = dict(doc)
    for k in ("command", "worker_retries"):
        doc.pop(k, None)
    return doc


def test_round_robin_writes_json_tables_results_and_db(capsys, tmp_path):
    db, js, out_dir, res = tmp_path / "t.sqlite", tmp_path / "t.json", tmp_path / "lb", tmp_path / "t.results"
    out, _ = run_cli(capsys, "run", "--bots", "corners,walls,spinbot", "--rounds", 2, "--battles", 2,
                     "--workers", 2, "--db", db, "--json", js, "--out", out_dir, "--name", "rr",
                     "--results", res, "--quiet")
    assert "Robocode results" in out and "RoboRumble" in out
    doc = json.loads(js.read_text())
    assert doc["mode"] == "round-robin" and doc["rounds"] == 2 and doc["seed"] == 0
    assert doc["engine"] == "native"                 # which engine played (ROBOZOO_ENGINE, robozoo.arena.engines)
    assert sorted(b["name"] for b in doc["bots"]) == ["corners", "spinbot", "walls"]
    assert len(doc["pairings"]) == 3 and all(p["battles"] == 2 and p["rounds"] == 4 for p in doc["pairings"])
    for b in doc["bots"]:
        assert b["firsts"] + b["seconds"] == 8     # 4 battles x 2 rounds, 1v1
        assert b["total_score"] == pytest.approx(b["survival"] + b["survival_bonus"] + b["bullet_damage"]
                                                 + b["bullet_bonus"] + b["ram_damage"] + b["ram_bonus"])
    assert sum(b["total_score"] for b in doc["bots"]) == pytest.approx(
        sum(sum(p["total_score"].values()) for p in doc["pairings"]))
    for name in ("rr.md", "rr.robocode.csv", "rr.rumble.csv"):
        assert (out_dir / name).is_file()
    md = (out_dir / "rr.md").read_text()
    assert "| Rank | Robot | Total Score | Survival | Surv Bonus | Bullet Dmg |" in md
    blocks = res.read_text().split("Results for 2 rounds")
    assert len(blocks) == 7                        # one Robocode block per battle
    con = sqlite3.connect(db)
    assert con.execute("SELECT COUNT(*) FROM battles WHERE status = 'done'").fetchone()[0] == 6
    assert con.execute("SELECT COUNT(*) FROM round_scores").fetchone()[0] == 6 * 2 * 2

    # the stored tournament shows the same leaderboard again, from the db and from the json
    shown_db, _ = run_cli(capsys, "show", "--db", db)
    shown_js, _ = run_cli(capsys, "show", "--json", js)
    robocode_part = out.split("RoboRumble")[0]
    assert shown_db.split("RoboRumble")[0] == robocode_part
    assert shown_js.split("RoboRumble")[0] == robocode_part

    # running it again plays nothing and gives the same document
    run_cli(capsys, "run", "--bots", "corners,walls,spinbot", "--rounds", 2, "--battles", 2,
            "--workers", 1, "--db", db, "--json", tmp_path / "again.json", "--out", "", "--quiet")
    assert comparable(json.loads((tmp_path / "again.json").read_text())) == comparable(doc)


def test_melee_and_series(capsys, tmp_path):
    js = tmp_path / "m.json"
    run_cli(capsys, "run", "--bots", "corners,walls,spinbot,sittingduck", "--mode", "melee", "--rounds", 2,
            "--battles", 2, "--db", tmp_path / "t.sqlite", "--json", js, "--out", "", "--quiet")
    doc = json.loads(js.read_text())
    assert doc["mode"] == "melee" and doc["rating_system"] == "openskill-plackett-luce"
    assert len(doc["pairings"]) == 6 and all(p["battles"] == 2 for p in doc["pairings"])
    assert sum(b["firsts"] for b in doc["bots"]) >= 4          # someone wins each of the 4 rounds
    js = tmp_path / "s.json"
    run_cli(capsys, "run", "--bots", "spinbot,sittingduck", "--mode", "series", "--rounds", 2, "--battles", 3,
            "--field", "600x500", "--db", tmp_path / "t.sqlite", "--json", js, "--out", "", "--quiet")
    doc = json.loads(js.read_text())
    assert doc["mode"] == "series" and doc["field"] == "600x500" and doc["rating_system"] == "glicko2"
    (p,) = doc["pairings"]
    assert p["battles"] == 3 and p["share"]["spinbot"] > 90
    best = doc["bots"][0]
    assert best["name"] == "spinbot" and best["pwin"] == 100 and best["rating"] > 1500


def test_battle_file(capsys, tmp_path):
    bf = tmp_path / "pair.battle"
    bf.write_text("robocode.battleField.width=640\nrobocode.battleField.height=480\n"
                  "robocode.battle.numRounds=2\nrobocode.battle.gunCoolingRate=0.2\n"
                  "robocode.battle.rules.inactivityTime=200\n"
                  "robocode.battle.selectedRobots=sample.SpinBot,sample.SittingDuck\n")
    js, res = tmp_path / "b.json", tmp_path / "b.results"
    run_cli(capsys, "run", "--battle-file", bf, "--db", tmp_path / "t.sqlite", "--json", js,
            "--results", res, "--out", "", "--quiet")
    doc = json.loads(js.read_text())
    assert doc["mode"] == "series" and doc["rounds"] == 2 and doc["field"] == "640x480"
    assert doc["settings"]["gun_cooling_rate"] == 0.2 and doc["settings"]["inactivity_time"] == 200
    lines = res.read_text().splitlines()
    assert lines[0] == "Results for 2 rounds" and lines[2].startswith("1st: sample.SpinBot\t")   # Robocode's names


def test_robocodes_intro_battle_plays_with_its_random_spot(capsys, tmp_path):
    bf = tmp_path / "intro.battle"       # Robocode's own, "?" positions included
    bf.write_text("robocode.battleField.width=800\nrobocode.battleField.height=600\nrobocode.battle.numRounds=1\n"
                  "robocode.battle.selectedRobots=sample.Tracker,sample.SittingDuck\n"
                  "robocode.battle.initialPositions=(50,50,0),(?,?,?)\n")
    js = tmp_path / "i.json"
    run_cli(capsys, "run", "--battle-file", bf, "--db", tmp_path / "t.sqlite", "--json", js, "--out", "", "--quiet")
    doc = json.loads(js.read_text())
    assert doc["settings"]["start_positions"] == [[50, 50, 0], [None, None, None]]
    assert doc["pairings"][0]["firsts"]["tracker"] == 1


def _wait_for_battles(db, n, proc, limit=120):
    t0 = time.time()
    while time.time() - t0 < limit:
        if proc.poll() is not None:
            return None
        try:
            con = sqlite3.connect(db, timeout=1)
            k = con.execute("SELECT COUNT(*) FROM battles").fetchone()[0]
            con.close()
            if k >= n:
                return k
        except sqlite3.Error:
            pass
        time.sleep(0.05)
    return None


def test_resume_after_kill_9_gives_the_uninterrupted_table(tmp_path, capsys):
    # qbot plays its Python code, so the battles last long enough to be killed among (two sample bots
    # play natively, in milliseconds)
    args = ["run", "--bots", "corners,walls,spinbot,qbot", "--rounds", "2", "--battles", "2",
            "--workers", "2", "--out", "", "--quiet"]
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    killed_db = tmp_path / "killed.sqlite"
    proc = subprocess.Popen([sys.executable, "-m", "robozoo.tournament", *args, "--db", str(killed_db)],
                            cwd=tmp_path, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                            start_new_session=True)
    stored = _wait_for_battles(killed_db, 3, proc)
    os.killpg(proc.pid, signal.SIGKILL)
    proc.wait()
    assert stored is not None, "the tournament finished or stalled before it could be killed"
    con = sqlite3.connect(killed_db)
    partial = con.execute("SELECT COUNT(*) FROM battles").fetchone()[0]
    con.close()
    assert 3 <= partial < 12

    resumed = subprocess.run([sys.executable, "-m", "robozoo.tournament", *args, "--db", str(killed_db),
                              "--json", str(tmp_path / "resumed.json")],
                             cwd=tmp_path, env=env, capture_output=True, text=True, timeout=300)
    assert resumed.returncode == 0, resumed.stderr
    assert f"{partial} of 12 battles already played" in resumed.stderr
    # the uninterrupted run, in this process, from its own working directory: it takes the idle warm workers
    fresh, _ = run_cli(capsys, *args, "--db", tmp_path / "fresh.sqlite", "--json", tmp_path / "fresh.json")
    a = comparable(json.loads((tmp_path / "resumed.json").read_text()))
    b = comparable(json.loads((tmp_path / "fresh.json").read_text()))
    assert a == b
    assert resumed.stdout == fresh


def test_crashing_slow_and_hanging_plugins_are_disabled_not_fatal(capsys, tmp_path, faulty):
    js = tmp_path / "f.json"
    bots = ",".join(["spinbot"] + [f"{faulty}:{c}" for c in ("Crasher", "Sleeper", "Hanger")])
    out, _ = run_cli(capsys, "run", "--bots", bots, "--rounds", 1, "--turn-budget-ms", 5, "--max-skipped-turns", 10,
                     "--workers", 2, "--db", tmp_path / "t.sqlite", "--json", js, "--out", "", "--quiet")
    doc = json.loads(js.read_text())
    by = {b["name"]: b for b in doc["bots"]}
    assert doc["failed_battles"] == [] and sum(p["battles"] for p in doc["pairings"]) == 6
    assert by["Crasher"]["crashes"] == 3            # disabled in each of its 3 rounds (3 battles of 1 round)
    assert by["Hanger"]["crashes"] == 3
    assert by["Sleeper"]["skipped_turns"] >= 3 * 10 and by["Sleeper"]["crashes"] == 3   # 10 skipped a round
    assert by["spinbot"]["crashes"] == 0 and by["spinbot"]["firsts"] == 3
    assert "crashes" in out and "skipped_turns" in out


KILLER_RUN = ["run", "--rounds", "1", "--workers", "2", "--out", "", "--quiet"]


@pytest.fixture(scope="module")
def killer_local(tmp_path_factory):
    """corners, walls and the Killer (trusted, so it runs in the worker itself: sandboxed, it could
    only take down its sandbox), which takes down its worker process once, on the local backend;
    the worker-death test and the Ray comparison share this run."""
    d = tmp_path_factory.mktemp("killer")
    faulty = d / "faulty.py"
    faulty.write_text(FAULTY)
    saved = os.environ.get("KILLER_MARKER")
    os.environ["KILLER_MARKER"] = str(d / "local-died")
    try:
        assert main([*KILLER_RUN, "--bots", f"corners,walls,{faulty}:Killer", "--trusted", f"{faulty}:Killer",
                     "--db", str(d / "l.sqlite"), "--json", str(d / "local.json")]) == 0
    finally:
        if saved is None:
            os.environ.pop("KILLER_MARKER", None)
        else:
            os.environ["KILLER_MARKER"] = saved
    return d, faulty, json.loads((d / "local.json").read_text())


def test_a_dead_worker_has_its_battle_rerun(killer_local):
    d, _, doc = killer_local
    assert (d / "local-died").exists()
    assert doc["failed_battles"] == [] and doc["battles_played"] == 3
    assert doc["worker_retries"] == 1
    assert {b["name"]: b for b in doc["bots"]}["Killer"]["battles"] == 2


def test_warm_workers_serve_the_next_run_only_when_clean_and_started_alike(capsys, tmp_path, faulty, monkeypatch):
    """runner.warm_workers (the suite runs inside one): a finished run's idle worker plays the next
    run started the same way; a changed environment starts a new one, unless only a variable the
    block ignores changed; a worker that played a plugin in its own process is not kept; outside
    the block no worker outlives its run."""
    import multiprocessing
    from robozoo.tournament import runner
    monkeypatch.setattr(runner, "_WARM", None)          # a block of this test's own
    monkeypatch.setattr(runner, "_IGNORED_ENV", frozenset())
    args = ["run", "--rounds", 1, "--workers", 1, "--out", "", "--quiet"]
    idle = lambda: [w.proc.pid for _, w in runner._WARM]
    with runner.warm_workers(ignore_env=("ROBOZOO_TEST_IGNORED",)):
        run_cli(capsys, *args, "--bots", "corners,walls", "--db", tmp_path / "a.sqlite")
        (first,) = idle()
        monkeypatch.setenv("ROBOZOO_TEST_IGNORED", "1")
        run_cli(capsys, *args, "--bots", "spinbot,walls", "--db", tmp_path / "b.sqlite")
        assert idle() == [first]                       # the same process played the second run
        monkeypatch.setenv("ROBOZOO_TEST_WARM", "1")
        run_cli(capsys, *args, "--bots", "spinbot,walls", "--db", tmp_path / "c.sqlite")
        first_, second = idle()
        assert first_ == first and second != first
        run_cli(capsys, *args, "--bots", f"spinbot,{faulty}:Crasher", "--trusted", f"{faulty}:Crasher",
                "--db", tmp_path / "d.sqlite")
        assert idle() == [first]                       # it took the second worker and let it go
    alive = {p.pid for p in multiprocessing.active_children()}
    assert first not in alive and second not in alive  # the block's end stopped them
    run_cli(capsys, *args, "--bots", "corners,walls", "--db", tmp_path / "e.sqlite")
    assert {p.pid for p in multiprocessing.active_children()} <= alive     # outside it no worker stays


def test_broken_plugins_are_reported_in_one_line_and_the_rest_play(capsys, tmp_path, faulty):
    broken = tmp_path / "broken.py"
    broken.write_text("import nonexistent_module_xyz\n")
    js = tmp_path / "p.json"
    out, err = run_cli(capsys, "run", "--bots", f"corners,walls,{broken}:Bot,{faulty}:BadInit",
                       "--rounds", 1, "--db", tmp_path / "t.sqlite", "--json", js, "--out", "", "--quiet",
                       "--skip-broken")
    skipped = [l for l in err.splitlines() if l.startswith("skipping bot")]
    assert len(skipped) == 2
    assert "failed to import" in skipped[0] and "failed to construct" in skipped[1]
    assert [b["name"] for b in json.loads(js.read_text())["bots"]].count("corners") == 1
    assert "Traceback" not in err


def test_ray_backend_gives_identical_tables(capsys, killer_local, monkeypatch):
    assert importlib.util.find_spec("ray") is not None, "ray is not installed: pip install -e '.[dev,ray]' (.ci/run does)"
    # the Killer takes down one worker under each backend; both re-run its battle
    d, faulty, local = killer_local
    monkeypatch.setenv("KILLER_MARKER", str(d / "ray-died"))
    run_cli(capsys, *KILLER_RUN, "--bots", f"corners,walls,{faulty}:Killer", "--trusted", f"{faulty}:Killer",
            "--backend", "ray", "--db", d / "r.sqlite", "--json", d / "ray.json")
    assert (d / "ray-died").exists()
    ray = comparable(json.loads((d / "ray.json").read_text()))
    assert ray["failed_battles"] == [] and ray["battles_played"] == 3
    assert ray == comparable(local)


def test_example_plugin_package_installs_and_plays(tmp_path):
    src = tmp_path / "src"
    shutil.copytree(ROOT / "examples" / "robozoo-example-plugin", src)
    site = tmp_path / "site"
    pip = subprocess.run([sys.executable, "-m", "pip", "install", "--quiet", "--no-deps", "--no-build-isolation",
                          "--target", str(site), str(src)], capture_output=True, text=True, timeout=300)
    assert pip.returncode == 0, pip.stderr
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(site), str(ROOT)]))
    listed = subprocess.run([sys.executable, "-m", "robozoo.tournament", "bots", "--json"], env=env, cwd=tmp_path,
                            capture_output=True, text=True, timeout=120)
    bots = {b["name"]: b for b in json.loads(listed.stdout)}
    assert bots["wobbler"]["kind"] == "plugin" and "robozoo-example-plugin" in bots["wobbler"]["origin"]
    played = subprocess.run([sys.executable, "-m", "robozoo.tournament", "run", "--bots", "wobbler,sittingduck",
                             "--mode", "series", "--rounds", "2", "--db", str(tmp_path / "t.sqlite"),
                             "--json", str(tmp_path / "w.json"), "--out", "", "--quiet"],
                            env=env, cwd=tmp_path, capture_output=True, text=True, timeout=300)
    assert played.returncode == 0, played.stderr
    doc = json.loads((tmp_path / "w.json").read_text())
    assert {b["name"] for b in doc["bots"]} == {"wobbler", "sittingduck"}


@pytest.mark.filterwarnings("ignore::RuntimeWarning")
def test_ttest_protocol_matches_scipy(capsys, tmp_path):
    from scipy import stats as sps
    js = tmp_path / "tt.json"
    out, _ = run_cli(capsys, "ttest", "--bot", "spinbot", "--opponents", "walls,sittingduck", "--battles", "2,3",
                     "--rounds", 1, "--workers", 2, "--db", tmp_path / "t.sqlite", "--json", js, "--quiet")
    rep = json.loads(js.read_text())
    assert rep["bot"] == "spinbot" and [t["opponent"] for t in rep["tables"]] == ["walls", "sittingduck"]
    assert "t Stat" in out and "t Critical two-tail" in out
    con = sqlite3.connect(tmp_path / "t.sqlite")
    assert con.execute("SELECT COUNT(*) FROM battles").fetchone()[0] == 2 * 2 * (2 + 3)
    for t in rep["tables"]:
        a, b = t["opponent_self_win_pct"], t["bot_win_pct"]
        assert len(a) == len(b) == 2
        assert all(v in (0.0, 50.0, 100.0) or 0 < v < 100 for v in a + b)
        ref = sps.ttest_ind(a, b, equal_var=False)
        w = t["welch"]
        if ref.statistic == ref.statistic:    # defined (not both samples constant)
            assert w["t_stat"] == pytest.approx(ref.statistic)
            assert w["p_two_tail"] == pytest.approx(ref.pvalue)
            assert w["p_one_tail"] == pytest.approx(ref.pvalue / 2)
            assert w["t_critical_one_tail"] == pytest.approx(sps.t.ppf(0.95, ref.df))
            assert w["t_critical_two_tail"] == pytest.approx(sps.t.ppf(0.975, ref.df))
    # spinbot never loses to the sitting duck
    assert rep["tables"][1]["bot_win_pct"] == [100.0, 100.0]
