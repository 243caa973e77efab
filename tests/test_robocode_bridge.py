"""The real Robocode engine (robozoo.tournament.robocode): its battles, and the bridge (`tournament robocode`).

The real-engine battles run when Debian's `robocode` is installed (`apt-get install -y robocode`;
`.ci/run` installs it) and are skipped with the reason otherwise. The rest needs no Java.
"""
import json
import subprocess
import time
import zipfile
from pathlib import Path

import pytest

from robozoo.bots import protocol
from robozoo.tournament import cli
from robozoo.tournament.robocode import battle, bridge as rb
from robozoo.tournament.robocode.engine import ADD_OPENS, EngineError, RealEngine, find_engine, java_command
from robozoo.tournament.robocode.robots import install, parse_robot, robozoo_name

ROOT = Path(__file__).resolve().parent.parent


def _engine():
    try:
        engine = find_engine()
    except EngineError as exc:
        pytest.skip(f"real Robocode is not installed ({exc})")
    if engine.javac is None:
        pytest.skip("javac is not installed (apt-get install -y default-jdk-headless)")
    return engine


@pytest.fixture(scope="module")
def workdir(tmp_path_factory):
    """One Robocode working folder for this file's real battles: the bridge is compiled once."""
    return tmp_path_factory.mktemp("robocode-wd")


# a robot that is no sample: it circles, sweeping its gun (and so its radar), and fires at what it sees.
# It first waits 50 ms: Robocode starts a robot's thread before it waits for the robot's first turn
# (RobotPeer.startRound), so a robot that reaches its first execute() before that wait begins
# loses the wake-up, and the round stands still for the whole start wait (300 CPU constants,
# capped at 10 s: 10 s with the pinned constant). The bridged robozoo bots never win that race
# (their first turn asks robozoo over a socket); the sample robots sometimes do.
CIRCLER = """package zoo.tests;

import robocode.*;

public class Circler extends Robot {
    public void run() {
        try { Thread.sleep(50); } catch (InterruptedException e) { return; }
        while (true) { ahead(100); turnRight(40); turnGunRight(90); }
    }
    public void onScannedRobot(ScannedRobotEvent e) { fire(2); }
}
"""


@pytest.fixture(scope="module")
def circler(tmp_path_factory):
    """zoo.tests.Circler compiled with javac against robocode.jar: its class folder, and a jar of
    it with the properties file Robocode loads a packaged robot by."""
    engine = _engine()
    d = tmp_path_factory.mktemp("circler")
    src = d / "src" / "zoo" / "tests" / "Circler.java"
    src.parent.mkdir(parents=True)
    src.write_text(CIRCLER)
    classes = d / "classes"
    out = subprocess.run([engine.javac, "-nowarn", "-cp", str(engine.jar), "-d", str(classes), str(src)],
                         capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    jar = d / "zoo-circler.jar"
    with zipfile.ZipFile(jar, "w") as z:
        z.write(classes / "zoo" / "tests" / "Circler.class", "zoo/tests/Circler.class")
        z.writestr("zoo/tests/Circler.properties", "robot.classname=zoo.tests.Circler\nrobot.version=1.0\n"
                   "robot.name=Circler\nrobot.description=robozoo's test robot\nrobocode.version=1.9.3.9\n")
    return classes, jar


def test_robocode_names_map_back_to_robozoo_names():
    assert robozoo_name("sample.Walls") == robozoo_name("sample.Walls 1.0") == "walls"
    assert robozoo_name("sample.Walls (2)") == robozoo_name("sample.Walls 1.0* (2)") == "walls (2)"
    assert robozoo_name("robozoo.RobozooBasicBridge*", {"robozoo.RobozooBasicBridge": "dqn"}) == "dqn"
    assert robozoo_name("my.Bot 1.2", {"my.Bot": "my.Bot 1.2"}) == "my.Bot 1.2"
    assert robozoo_name("other.Bot 2.0") == "other.Bot 2.0"      # unknown: Robocode's own name


def test_the_headless_command_line(tmp_path):
    eng = RealEngine(java="java", jar=tmp_path / "robocode.jar", data=tmp_path)
    cmd = java_command(eng, tmp_path, tmp_path / "a.battle", tmp_path / "a.results", 7, tmp_path / "a.xml",
                       jvm_args=["-DNOSECURITY=true"])
    assert ADD_OPENS in cmd and "-DRANDOMSEED=7" in cmd and cmd[cmd.index("-tps") + 1] == "10000"
    assert cmd.index("-DNOSECURITY=true") < cmd.index("robocode.Robocode") < cmd.index("-recordXML")


FAKE_JAVA = """#!/bin/sh
# stands in for the JVM: prints what Robocode prints, writes the -results file it is given
while [ $# -gt 0 ]; do [ "$1" = -results ] && out=$2; shift; done
echo "$FAKE_LOG"
[ -n "$FAKE_RESULTS" ] && printf '%b' "$FAKE_RESULTS" > "$out"
exit 0
"""


def test_a_battle_that_did_not_run_is_one_line(tmp_path, monkeypatch):
    """battle.run: Robocode exits 0 whatever happened; a robot it could not load, or no results
    file, is an EngineError naming the log; a battle that ran gives its rows."""
    java = tmp_path / "java"
    java.write_text(FAKE_JAVA)
    java.chmod(0o755)
    eng = RealEngine(java=str(java), jar=tmp_path / "robocode.jar", data=tmp_path)
    row = "1st: sample.Walls\t10 (100%)\t10\t0\t0\t0\t0\t0\t1\t0\t0\t\n"
    monkeypatch.setenv("FAKE_RESULTS", "Results for 1 round\n" + row)
    monkeypatch.setenv("FAKE_LOG", "Can't find 'zoo.Nope'")
    with pytest.raises(EngineError, match=r"^real Robocode: Can't find 'zoo.Nope' \(log: .*t1.log\)$"):
        battle.run(eng, tmp_path, ["zoo.Nope", "sample.Walls"], 1, 1, tag="t1")
    monkeypatch.setenv("FAKE_LOG", "Let the games begin!")
    run = battle.run(eng, tmp_path, ["sample.Walls", "sample.Walls"], 1, 1, tag="t2")
    assert [r["name"] for r in run.rows] == ["sample.Walls"] and run.record is None
    assert not list(tmp_path.glob("t2.*"))                    # its files are gone, unless keep=True
    monkeypatch.setenv("FAKE_RESULTS", "")
    with pytest.raises(EngineError, match="wrote no results for t3"):
        battle.run(eng, tmp_path, ["sample.Walls", "sample.Walls"], 1, 1, tag="t3")
    with pytest.raises(EngineError, match="log: "):
        battle.RealRun("t4", "garbage", None, tmp_path / "t4.log", 0.0, 0.0).rows


def test_the_bridge_source_ships_as_package_data():
    import tomllib
    data = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"]["package-data"]
    package_dir = Path(rb.__file__).parent
    shipped = {p for g in data["robozoo.tournament.robocode"] for p in package_dir.glob(g)}
    assert {p.name for p in shipped} >= {"Link.java", f"{rb.CLASSES[False]}.java", f"{rb.CLASSES[True]}.java"}
    assert shipped == set(rb.SOURCE_DIR.glob("*.java"))


def test_the_server_speaks_the_bot_protocol_to_the_bridge():
    """What the Java robot sends (status, Robocode names) reaches the bot as arena objects."""
    import socket
    server = rb.DecisionServer("sittingduck", "sittingduck", {"sample.Walls": "walls"})
    try:
        with socket.create_connection(("127.0.0.1", server.port), timeout=10) as s:
            f = s.makefile("rwb", buffering=0)
            assert protocol.check_hello(protocol.loads(f.readline()))[0] == "sittingduck"
            status = {k: 0 for k in protocol.STATUS_FIELDS} | {"name": "robozoo.RobozooBasicBridge*", "energy": 100.0,
                                                              "alive": True, "num_rounds": 1}
            f.write(protocol.dumps({"type": "round", "rtt_ns": 0, "skipped": 0, "status": status}))
            assert protocol.loads(f.readline())["type"] == "intent"
            time.sleep(1.2)     # a dead robot is silent until the next round: no read timeout may end the server
            scan = {"type": "ScannedRobotEvent", "time": 1, "name": "sample.Walls", "bearing": 10.0,
                    "distance": 200.0, "energy": 100.0, "heading": 0.0, "velocity": 8.0}
            f.write(protocol.dumps({"type": "tick", "rtt_ns": 1000, "skipped": 2, "status": status | {"time": 1},
                                    "events": [scan]}))
            assert protocol.loads(f.readline())["type"] == "intent"
            f.write(protocol.dumps({"type": "bye"}))
    finally:
        server.close()
    assert server.stats.turns == 2 and server.stats.rtt_ns == [1000] and server.stats.skipped_turns == 2
    assert server.stats.skipped_at == [(1, 1, 2)]           # round 1, the tick at time 1, 2 turns missing
    assert not server.stats.errors
    assert server._name("sample.Walls (1)") == "walls (1)"


def test_unknown_opponent_is_one_line(capsys):
    assert cli.main(["robocode", "--bot", "walls", "--opponents", "nosuchbot"]) == 2
    assert "unknown Robocode sample bot" in capsys.readouterr().err


def _fake_robots(tmp_path: Path) -> tuple[Path, Path]:
    """A jar and a class folder that look like robots to robozoo (Robocode is never started)."""
    jar = tmp_path / "bots.jar"
    with zipfile.ZipFile(jar, "w") as z:
        z.writestr("pkg/Bot.class", b"\xca\xfe\xba\xbe")
        z.writestr("pkg/Bot.properties", "robot.classname=pkg.Bot\nrobot.version=2.1\n")
        z.writestr("pkg/Bare.class", b"\xca\xfe\xba\xbe")
    classes = tmp_path / "classes"
    (classes / "pkg").mkdir(parents=True)
    (classes / "pkg" / "Bot.class").write_bytes(b"\xca\xfe\xba\xbe")
    return jar, classes


def test_robot_jars_and_class_folders_are_checked_in_one_line(tmp_path, capsys):
    jar, classes = _fake_robots(tmp_path)
    (tmp_path / "notes.txt").write_text("not a jar")
    for spec, says in [(f"{tmp_path}/nope.jar:pkg.Bot", "no robot jar or folder of classes"),
                       (f"{jar}:pkg.Nope", "has no class pkg.Nope; robots in it: pkg.Bot"),
                       (f"{jar}:pkg.Bare", "has pkg.Bare but no pkg/Bare.properties"),
                       (f"{classes}:pkg.Nope", "has no pkg/Nope.class"),
                       (f"{tmp_path}/notes.txt:pkg.Bot", "is not a robot jar"),
                       (f"{jar}:pkg Bot", "write a robot in a jar or a folder of classes as PATH:pkg.Bot"),
                       ("sample.Nosuch", "unknown Robocode sample bot 'sample.Nosuch'")]:
        assert cli.main(["robocode", "--bot", "walls", "--opponents", spec]) == 2, spec
        err = capsys.readouterr().err.strip()
        assert says in err and err.count("\n") == 0, err
    assert (parse_robot(f"{jar}:pkg.Bot").label, parse_robot(f"{jar}:pkg.Bot").selector) == ("pkg.Bot 2.1", "pkg.Bot")
    assert (parse_robot(f"{classes}:pkg.Bot").label, parse_robot(f"{classes}:pkg.Bot").selector) == ("pkg.Bot", "pkg.Bot*")
    assert parse_robot("sample.Walls 1.0").classname == "sample.Walls" and parse_robot("walls").source is None


def test_install_puts_robots_where_robocode_loads_them_and_takes_them_back(tmp_path):
    jar, classes = _fake_robots(tmp_path)
    robots = tmp_path / "wd" / "robots"
    (robots / "sample").mkdir(parents=True)
    (robots / "robot.database").write_text("")
    install([parse_robot(f"{jar}:pkg.Bot"), parse_robot(f"{classes}:pkg.Bot"), parse_robot("walls")], tmp_path / "wd")
    assert (robots / "pkg" / "Bot.class").is_file() and len(list(robots.glob("bots-*.jar"))) == 1
    assert not (robots / "robot.database").exists()          # Robocode rescans its robots
    install([], tmp_path / "wd")                              # the next battle's: none of those
    assert sorted(p.name for p in robots.iterdir()) == [".robozoo-installed", "sample"]
    (classes / "sample").mkdir()
    with pytest.raises(EngineError, match="would replace .*sample"):
        install([parse_robot(f"{classes}:pkg.Bot")], tmp_path / "wd")


def test_a_short_real_engine_battle(workdir, tmp_path, capsys):
    """dqn through the bridge vs real sample.SittingDuck (named as Robocode names it, with its
    version): it plays, scores, skips no turn. One round: a round start of SittingDuck's can stand
    still for 10 s (see CIRCLER); the rounds after the first are played in the test below."""
    _engine()
    out = tmp_path / "r.json"
    code = cli.main(["robocode", "--bot", "dqn", "--opponents", "sample.SittingDuck 1.0", "--rounds", "1", "--seed", "1",
                     "--json", str(out), "--workdir", str(workdir)])
    assert code == 0, capsys.readouterr().err
    doc = json.loads(out.read_text())
    bots = {b["name"]: b for b in doc["bots"]}
    assert set(bots) == {"dqn", "sittingduck"} and doc["rounds"] == 1
    assert bots["dqn"]["bullet_damage"] > 0 and bots["dqn"]["firsts"] == 1
    bridge = doc["robocode"][0]["bridge"]
    assert bridge["turns"] > 100 and bridge["rounds"] == 1 and not bridge["errors"]
    assert bridge["skipped_turns"] == 0 and bots["dqn"]["skipped_turns"] == 0
    assert not list(Path(rb.SOURCE_DIR).glob("*.class"))      # compiled into the working folder only

    # the real-vs-arena report reads that very document and plays the same pairing in the arena
    from tools import real_robocode
    report = tmp_path / "real-robocode.md"
    assert real_robocode.main(["--real", str(out), "--seeds", "1", "--out", str(report)]) == 0
    row = next(line for line in report.read_text().splitlines() if line.startswith("| dqn | sittingduck |"))
    cells = [c.strip() for c in row.strip("|").split("|")]
    assert cells[2] == "1" and float(cells[3]) == pytest.approx(doc["pairings"][0]["share"]["dqn"] / 100.0, abs=1e-3)
    assert float(cells[4]) > 0.9 and cells[6] == "1" and cells[7] == "1.0"    # the arena's share and wins
    assert "`dqn`: mean |share diff|" in report.read_text()


def test_a_robot_jar_and_a_class_folder_play_through_the_bridge(circler, workdir, tmp_path, capsys):
    """A robot that is no sample, compiled here, plays a bridged robozoo bot in the real engine:
    from its jar (named by the jar's properties, with its version) and from its class folder, two
    rounds each (the bridge plays on from round to round; Circler's first wait keeps Robocode's round
    start from standing still: see CIRCLER)."""
    classes, jar = circler
    out = tmp_path / "r.json"
    code = cli.main(["robocode", "--bot", "sittingduck", "--opponents",
                     f"{jar}:zoo.tests.Circler,{classes}:zoo.tests.Circler", "--rounds", "2", "--seed", "1",
                     "--json", str(out), "--workdir", str(workdir)])
    assert code == 0, capsys.readouterr().err
    doc = json.loads(out.read_text())
    bots = {b["name"]: b for b in doc["bots"]}
    assert set(bots) == {"sittingduck", "zoo.tests.Circler 1.0", "zoo.tests.Circler"}
    for circ in ("zoo.tests.Circler 1.0", "zoo.tests.Circler"):
        assert bots[circ]["total_score"] > 0 and bots[circ]["bullet_damage"] > 0
    assert [p["bots"] for p in doc["pairings"]] == [["sittingduck", "zoo.tests.Circler 1.0"],
                                                    ["sittingduck", "zoo.tests.Circler"]]
    assert all(p["rounds"] == 2 for p in doc["pairings"])
    assert all(b["bridge"]["rounds"] == 2 and not b["bridge"]["errors"] for b in doc["robocode"])
