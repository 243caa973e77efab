"""robozoo bots inside the real Robocode engine: the bridge robot, its decision server, ``tournament robocode``.

``java/robozoo/`` (beside this module, installed with it) is a Robocode robot
(``RobozooBasicBridge`` for basic robozoo bots, ``RobozooBridge``, an AdvancedRobot, for
``advanced = True`` ones) that speaks the engine side of the bot protocol (``robozoo.bots.protocol``)
over a localhost TCP socket. ``DecisionServer`` is the bot side: it hosts any robozoo bot with the
ordinary in-process ``robozoo.bots.driver.BotDriver``, so the bot gets exactly the status, events
and protocol decoding it gets in the arena. ``build_bridge`` compiles the Java source with the
machine's ``javac`` against Debian's ``robocode.jar`` into a private working folder; ``play`` puts
the opponent there (a sample, or a robot from a jar or a class folder: ``robots.install``), runs
one battle headless (``battle.run``, with ``-DNOSECURITY=true``: Robocode's security manager blocks
sockets) and reads Robocode's own results file back as a ``BattleResult``. ``add_parser`` and
``cmd_robocode`` are the ``tournament robocode`` command.
"""
from __future__ import annotations

import hashlib
import re
import shutil
import socket
import subprocess
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Sequence

from robozoo.arena.events import BulletInfo, RoundEndedEvent
from robozoo.arena.results import BattleResult, RoundResult
from robozoo.arena.scoring import Score
from robozoo.arena.settings import DEFAULT
from robozoo.bots import protocol
from robozoo.tournament import robocode_files
from robozoo.tournament.robocode import battle
from robozoo.tournament.robocode.engine import EngineError, RealEngine, prepare_workdir
from robozoo.tournament.robocode.robots import BRIDGE_PACKAGE, RealRobot, install, parse_robot, robozoo_name

SOURCE_DIR = Path(__file__).resolve().parent / "java" / BRIDGE_PACKAGE   # package data (pyproject.toml)
CLASSES = {False: "RobozooBasicBridge", True: "RobozooBridge"}   # by the bot's ``advanced``
BUILD_TAG = b"properties-2"     # change to force a rebuild when the generated files change


# -- building the bridge robot ---------------------------------------------------------------------
def build_bridge(engine: RealEngine, wd: Path) -> None:
    """Compile the bridge into ``wd/robots/robozoo`` (again only when its source changed)."""
    sources = sorted(SOURCE_DIR.glob("*.java"))
    digest = hashlib.sha256(b"".join(p.read_bytes() for p in sources) + BUILD_TAG).hexdigest()
    out = wd / "robots" / BRIDGE_PACKAGE
    stamp = out / ".source-sha256"
    if stamp.exists() and stamp.read_text() == digest and all((out / f"{c}.class").exists() for c in CLASSES.values()):
        return
    javac = engine.javac
    if javac is None:
        raise EngineError("javac not found: the bridge robot is compiled at set-up; "
                          "`apt-get install -y default-jdk-headless` (Debian's robocode package pulls it in)")
    shutil.rmtree(out, ignore_errors=True)
    out.mkdir(parents=True)
    run = subprocess.run([javac, "-nowarn", "-encoding", "UTF-8", "-cp", str(engine.jar), "-d", str(wd / "robots"),
                          *map(str, sources)], capture_output=True, text=True)
    if run.returncode != 0:
        raise EngineError(f"javac failed on the bridge robot: {run.stderr.strip()[:400]}")
    for cls in CLASSES.values():
        (out / f"{cls}.properties").write_text(
            f"robot.classname={BRIDGE_PACKAGE}.{cls}\nrobot.name={cls}\n"
            "robot.description=a robozoo bot, played through the robozoo bot protocol\n"
            "robot.java.source.included=false\nrobocode.version=1.9.3.9\n")
    (wd / "robots" / "robot.database").unlink(missing_ok=True)    # rescan: the robot is new
    stamp.write_text(digest)


# -- the decision server -----------------------------------------------------------------------------
@dataclass
class BridgeStats:
    """What the bridge measured in one battle."""

    turns: int = 0                                      # exchanges (round + tick messages)
    rtt_ns: list[int] = field(default_factory=list)     # round trip per turn, as the Java robot saw it
    decide_ns: list[int] = field(default_factory=list)  # the bot's own time per turn (server side)
    skipped_events: int = 0                             # SkippedTurnEvents delivered (AdvancedRobot only)
    skipped_at: list[tuple[int, int, int]] = field(default_factory=list)  # (round, time after the gap, turns)
    rounds_seen: int = 0
    errors: list[str] = field(default_factory=list)

    @property
    def skipped_turns(self) -> int:
        """Turns the robot never saw (gaps in its time)."""
        return sum(n for _, _, n in self.skipped_at)

    def summary(self) -> dict:
        def pct(xs, q):
            if not xs:
                return None
            s = sorted(xs)
            return round(s[min(len(s) - 1, int(q * len(s)))] / 1000, 1)
        return {"turns": self.turns, "rounds": self.rounds_seen,
                "rtt_us_mean": round(sum(self.rtt_ns) / len(self.rtt_ns) / 1000, 1) if self.rtt_ns else None,
                "rtt_us_p50": pct(self.rtt_ns, 0.5), "rtt_us_p99": pct(self.rtt_ns, 0.99),
                "rtt_us_max": round(max(self.rtt_ns) / 1000, 1) if self.rtt_ns else None,
                "decide_us_mean": (round(sum(self.decide_ns) / len(self.decide_ns) / 1000, 1)
                                   if self.decide_ns else None),
                "skipped_turns": self.skipped_turns, "skipped_turn_events": self.skipped_events,
                "skipped_at": [list(g) for g in self.skipped_at[:20]], "errors": self.errors[:5]}


class DecisionServer:
    """Hosts one robozoo bot behind the bot protocol for one bridge robot (one TCP connection)."""

    def __init__(self, spec: str, name: str, names: dict[str, str]):
        from robozoo.bots.driver import BotDriver
        from robozoo.bots.registry import resolve
        self.cls = resolve(spec)
        self.name = name
        self.names = names                     # Robocode robot name -> robozoo name (events, bullets)
        self.advanced = bool(getattr(self.cls, "advanced", False))
        self.driver = BotDriver(self.cls, name)
        self.stats = BridgeStats()
        self.trace: list[bytes] | None = None     # every line in and out, when a list is given
        self._listener = socket.create_server(("127.0.0.1", 0))
        self._listener.settimeout(1.0)
        self.port = self._listener.getsockname()[1]
        self._stop = threading.Event()
        self._conn: socket.socket | None = None
        self._thread = threading.Thread(target=self._serve, name=f"robozoo-bridge-{name}", daemon=True)
        self._thread.start()

    def close(self) -> None:
        self._stop.set()
        if self._conn is not None:
            try:
                self._conn.shutdown(socket.SHUT_RDWR)
            except OSError:
                pass
        self._thread.join(timeout=5)
        self._listener.close()

    # names ------------------------------------------------------------------------------------------
    def _name(self, robocode_name):
        return None if robocode_name is None else robozoo_name(robocode_name, self.names)

    def _event(self, d: dict):
        e = protocol.decode_event(d)
        if hasattr(e, "name"):
            e.name = self._name(e.name)
        for f in ("bullet", "hit_bullet"):
            b = getattr(e, f, None)
            if isinstance(b, BulletInfo):
                b.owner, b.victim = self._name(b.owner), self._name(b.victim)
        return e

    def _status(self, d: dict):
        s = protocol.decode_status(d)
        s.name = self.name
        return s

    # the protocol loop --------------------------------------------------------------------------------
    def _serve(self) -> None:
        conn = None
        while not self._stop.is_set():
            try:
                conn, _ = self._listener.accept()
                break
            except socket.timeout:
                continue
        if conn is None:
            return
        conn.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
        # blocking reads: a dead robot is silent until the next round (seconds); a read timeout would
        # leave the buffered file unusable ("cannot read from timed out object"). close() shuts it down.
        conn.settimeout(None)
        self._conn = conn
        rfile, wfile = conn.makefile("rb"), conn.makefile("wb", buffering=0)
        try:
            self._loop(rfile, wfile)
        except (OSError, protocol.ProtocolError) as exc:
            self.stats.errors.append(f"{type(exc).__name__}: {exc}")
        finally:
            conn.close()

    def _readline(self, rfile) -> bytes:
        return b"" if self._stop.is_set() else rfile.readline()

    def _loop(self, rfile, wfile) -> None:
        st, drv = self.stats, self.driver
        wfile.write(protocol.dumps(protocol.hello(self.name, advanced=self.advanced)))
        in_round = False
        skipped: dict[int, int] = {}
        while True:
            line = self._readline(rfile)
            if not line:
                break
            if self.trace is not None:
                self.trace.append(line)
            msg = protocol.loads(line)
            kind = msg["type"]
            if kind == "bye":
                break
            if msg.get("rtt_ns") and kind in ("tick", "death", "round_end"):
                st.rtt_ns.append(int(msg["rtt_ns"]))
            if "skipped" in msg:      # the robot's count for this round so far
                rnd = st.rounds_seen + (kind == "round")
                new = int(msg["skipped"]) - skipped.get(rnd, 0)
                if new > 0:           # where the gap fell, to trace its cause
                    st.skipped_at.append((rnd, int(msg.get("status", {}).get("time", -1)), new))
                skipped[rnd] = int(msg["skipped"])
            t0 = time.perf_counter_ns()
            if kind == "round":
                if in_round:     # the robot died and Robocode sent it no RoundEndedEvent: end it here
                    drv.end_round(RoundEndedEvent(round=st.rounds_seen - 1))
                in_round = True
                st.rounds_seen += 1
                intent = drv.start_round(self._status(msg["status"]))
            elif kind == "tick":
                events = [self._event(e) for e in msg.get("events", [])]
                st.skipped_events += sum(1 for e in events if type(e).__name__ == "SkippedTurnEvent")
                intent = drv.step(self._status(msg["status"]), events)
            elif kind == "death":
                drv.died(self._status(msg["status"]), [self._event(e) for e in msg.get("events", [])])
                continue
            elif kind == "round_end":
                drv.end_round(self._event(msg["event"]))
                in_round = False
                continue
            else:
                continue
            st.decide_ns.append(time.perf_counter_ns() - t0)
            st.turns += 1
            reply = protocol.dumps(protocol.encode_intent(intent, drv.error if drv.crashed else None))
            if self.trace is not None:
                self.trace.append(reply)
            wfile.write(reply)
        if in_round:
            drv.end_round(RoundEndedEvent(round=st.rounds_seen - 1))


# -- one battle ---------------------------------------------------------------------------------------
@dataclass
class RealBattle:
    result: BattleResult
    stats: dict
    results_text: str
    wall_s: float


def opponent_label(opponent: RealRobot, bot_name: str) -> str:
    """The opponent's name in the tables; a robozoo bot facing the sample it ports keeps its name."""
    if opponent.label != bot_name:
        return opponent.label
    return f"{opponent.label} ({'sample' if opponent.source is None else 'real'})"


def play(engine: RealEngine, wd: Path, bot: str, opponent: RealRobot | str, rounds: int, seed: int,
         width: int = DEFAULT.width, height: int = DEFAULT.height, timeout_s: float = 1800) -> RealBattle:
    """One battle in real Robocode: robozoo ``bot`` (through the bridge) vs ``opponent``, a sample
    (``walls``, ``sample.Walls``) or a robot from a jar or a class folder (``robots.parse_robot``)."""
    from robozoo.bots.registry import bot_name
    opponent = parse_robot(opponent) if isinstance(opponent, str) else opponent
    prepare_workdir(engine, wd)
    build_bridge(engine, wd)
    install([opponent], wd)
    name = bot_name(bot)
    other = opponent_label(opponent, name)
    server = DecisionServer(bot, name, {f"{BRIDGE_PACKAGE}.{c}": name for c in CLASSES.values()}
                            | {opponent.classname: other})
    bridge_cls = f"{BRIDGE_PACKAGE}.{CLASSES[server.advanced]}*"
    tag = re.sub(r"[^\w.+-]+", "_", f"{name}-vs-{opponent.label}-r{rounds}-s{seed}")
    try:
        run = battle.run(engine, wd, [bridge_cls, opponent.selector], rounds, seed, tag=tag, width=width,
                         height=height, jvm_args=["-DNOSECURITY=true", f"-Drobozoo.bridge.port={server.port}"],
                         timeout_s=timeout_s, keep=True, comment="Battle Properties (written by tournament robocode)")
    finally:
        server.close()
    labels = {server._name(r["name"]): r for r in run.rows}
    if set(labels) != {name, other}:
        raise EngineError(f"unexpected robots in {tag}.results: {sorted(labels)} (log: {run.log})")
    stats = server.stats.summary()
    if server.stats.turns == 0:
        raise EngineError(f"the bridge robot never reached the decision server (log: {run.log})")
    return RealBattle(result=to_battle_result([name, other], [bot, opponent.spec], seed, rounds, labels,
                                              stats["skipped_turns"], name),
                      stats=stats, results_text=run.results_text, wall_s=run.wall_s)


def to_battle_result(names: Sequence[str], bots: Sequence[str], seed: int, rounds: int, rows: dict[str, dict],
                     skipped: int, bridged: str) -> BattleResult:
    """Robocode's totals (integers, as its results file rounds them) as a ``BattleResult``.

    The file has battle totals only, so the first of the ``rounds`` RoundResults carries them and
    the others are empty (round count, totals, firsts and shares are right; per-round figures are not).
    """
    first = {}
    for n in names:
        r = rows[n]
        first[n] = Score(**{k: r[k] for k in robocode_files.SCORE_KEYS})
    rr = [RoundResult(scores=first, ticks=0, survivors=[])]
    rr += [RoundResult(scores={n: Score() for n in names}, ticks=0, survivors=[]) for _ in range(rounds - 1)]
    return BattleResult(names=list(names), bots=list(bots), seed=seed, rounds=rr,
                        skipped_turns={bridged: skipped})


# -- `tournament robocode` ------------------------------------------------------------------------------
DEFAULT_WORKDIR_NAME = "robocode-bridge"


def add_parser(sub, positive_int, seed_type) -> None:
    r = sub.add_parser("robocode", help="play a robozoo bot inside the real Robocode engine",
                       description="Play a robozoo bot in Debian's real Robocode 1.9.3.9 (headless, through the "
                       "bridge robot and the bot protocol) against Robocode's own sample bots or any Robocode "
                       "robot from a jar or a folder of classes; the tables and --json document are those of "
                       "`tournament run`. The engine runs with -DNOSECURITY=true (its security manager blocks "
                       "the bridge's socket), so the opponents run unsandboxed: play only robots you trust.")
    r.add_argument("--bot", required=True, help="the robozoo bot to bridge (a registry name or path/file.py:Class)")
    r.add_argument("--opponents", required=True, metavar="A,B", help="Robocode robots, each of which gets one "
                   "battle against --bot: sample bots (corners, sample.Walls, sample.Walls 1.0) or a robot in a jar "
                   "or a folder of compiled classes (path/to/robots.jar:pkg.Bot, path/to/classes:pkg.Bot)")
    r.add_argument("--rounds", type=positive_int, default=DEFAULT.rounds, metavar="N",
                   help=f"rounds per battle (default {DEFAULT.rounds})")
    r.add_argument("--seed", type=seed_type, default=0, metavar="S",
                   help="Robocode's -DRANDOMSEED for every battle (default 0)")
    r.add_argument("--json", metavar="PATH", help="also write the leaderboard as one JSON document (schema in the "
                   "README), with the bridge's measurements under \"robocode\"")
    r.add_argument("--results", metavar="FILE", help="also write Robocode's own results files (one block per battle)")
    r.add_argument("--workdir", metavar="DIR", default=None, help="Robocode working folder (default "
                   f"runs/{DEFAULT_WORKDIR_NAME}/); the bridge robot is compiled into it")
    r.add_argument("--robocode-jar", metavar="PATH", default=None, help="robocode.jar (default Debian's "
                   "/usr/share/java/robocode.jar)")
    r.add_argument("--install", action="store_true", help="apt-get install robocode if it is missing (needs root)")


def cmd_robocode(a, argv: list[str], usage_error) -> int:
    import shlex

    from rich.console import Console

    from robozoo.arena import settings as _settings
    from robozoo.bots.registry import BotError, bot_name
    from robozoo.tournament import schedule, session, tables, views
    from robozoo.tournament.robocode.engine import find_engine

    err = Console(stderr=True)
    # robozoo names, Robocode's (sample.Walls), versioned ones (sample.Walls 1.0), PATH:pkg.Bot
    given = [x.strip() for x in a.opponents.split(",") if x.strip()]
    if not given:
        raise usage_error("--opponents names no robot (e.g. sample.Walls or path/to/robots.jar:pkg.Bot)")
    try:
        opponents = [parse_robot(g) for g in given]
    except EngineError as exc:
        raise usage_error(str(exc)) from None
    try:
        from robozoo.bots.registry import resolve
        resolve(a.bot)
    except BotError as exc:
        raise usage_error(str(exc)) from None
    try:
        engine = find_engine(a.robocode_jar, install=a.install)
    except EngineError as exc:
        raise usage_error(str(exc).replace(", or use --robozoo-only", "")) from None
    wd = Path(a.workdir) if a.workdir else _settings.runs_dir(DEFAULT_WORKDIR_NAME)
    name = bot_name(a.bot)
    results, per_battle = [], []
    for k, opp in enumerate(opponents):
        err.print(f"real Robocode: {name} vs {opp}, {a.rounds} rounds ...", markup=False,
                  highlight=False)
        try:
            rb = play(engine, wd, a.bot, opp, a.rounds, a.seed)
        except EngineError as exc:
            raise usage_error(str(exc)) from None
        labels = tuple(rb.result.names)
        spec = schedule.BattleSpec(index=k, pairing=labels, group="+".join(labels), labels=labels,
                                   bots=(a.bot, opp.spec), rep=0, seed=a.seed)
        results.append((spec, rb.result))
        per_battle.append({"bots": list(labels), "wall_s": rb.wall_s, "bridge": rb.stats,
                           "results_text": rb.results_text})
        s = rb.stats
        err.print(f"  {rb.wall_s:.1f} s, {s['turns']} turns, round trip mean {s['rtt_us_mean']} us "
                  f"(p99 {s['rtt_us_p99']} us), skipped turns {s['skipped_turns']}", markup=False, highlight=False)
    names = [name] + [n for _s, r in results for n in r.names if n != name]
    lb = tables.build("round-robin", a.rounds, a.seed, list(dict.fromkeys(names)), results)
    lb.mode = "robocode"
    lb.extra = {"command": "tournament " + " ".join(shlex.quote(x) for x in argv),
                "engine": "Robocode 1.9.3.9 (Debian package robocode), headless, -DNOSECURITY=true, "
                          "robocode.cpu.constant=1 s",
                "robocode": per_battle}
    views.show(lb)
    try:
        written = session.write_outputs(lb, json_path=a.json, results_path=a.results, battles=results)
    except OSError as exc:
        raise usage_error(f"cannot write {exc.filename or 'the outputs'}: {exc.strerror}") from None
    for p in written:
        err.print(f"wrote {p}", markup=False, highlight=False)
    return 0
