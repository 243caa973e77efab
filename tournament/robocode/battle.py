"""One battle in real Robocode: write its ``.battle`` file, run the engine headless, read what it wrote.

``run`` is the one place a real battle is run: ``tournament robocode`` (``bridge.play``) and the
research tools (``tools.fidelity``, ``tools.golden``, ``tools.replay_real``, ``tools.bench``) call
it. It writes ``TAG.battle`` in the working folder (``robozoo.tournament.robocode_files.battle_text``),
runs the command line of ``engine.java_command``, and gives back Robocode's ``-results`` file
(``RealRun.rows``: ``robocode_files.parse_results``) and, when asked, the ``-recordXML`` record.
A battle that did not run (a robot Robocode cannot load, no results file, no record, a timeout) is
an ``EngineError`` naming its log.

The record: ``read_ticks_per_round`` reads its header, ``iter_turns`` streams its ``<turn>``
elements and ``read_turn`` reads one as plain numbers (headings in radians, as recorded).
"""
from __future__ import annotations

import re
import resource
import subprocess
import time
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path
from typing import Callable, Iterator, Sequence

from robozoo.arena.settings import DEFAULT
from robozoo.tournament import robocode_files
from robozoo.tournament.robocode.engine import EngineError, RealEngine, java_command
from robozoo.tournament.robocode.robots import robozoo_name

# a robot's score attributes in the record -> robozoo's Score fields (the record has no per-round
# last-survivor bonus)
RECORD_SCORES = {"currentSurvivalScore": "survival", "currentBulletDamageScore": "bullet_damage",
                 "currentBulletKillBonus": "bullet_kill_bonus", "currentRammingDamageScore": "ram_damage",
                 "currentRammingKillBonus": "ram_kill_bonus"}
# what Robocode prints when a selected robot is not there or is no robot (the battle runs without it)
_NOT_LOADED = re.compile(r"^Can't (find|load) '.*$", re.M)


@dataclass
class RealRun:
    """What one real battle left: its results file's text, its record (when asked), its log."""

    tag: str
    results_text: str
    record: Path | None       # the -recordXML file; the caller reads and deletes it
    log: Path
    wall_s: float             # the whole process: JVM, engine and robot loading, the battle
    cpu_s: float              # user + system seconds of the process

    @property
    def rows(self) -> list[dict]:
        """The results file's robot rows, in rank order (``robocode_files.parse_results``)."""
        try:
            return robocode_files.parse_results(self.results_text)
        except robocode_files.RobocodeFileError as exc:
            raise EngineError(f"{exc} (log: {self.log})") from None


def _child_cpu() -> float:
    """CPU seconds (user + sys) used by finished child processes so far."""
    ru = resource.getrusage(resource.RUSAGE_CHILDREN)
    return ru.ru_utime + ru.ru_stime


def run(engine: RealEngine, wd: Path, robots: Sequence[str], rounds: int, seed: int, *, tag: str,
        width: int = DEFAULT.width, height: int = DEFAULT.height,
        positions: str | Sequence[Sequence[float]] | None = None, record: bool = False,
        jvm_args: Sequence[str] = (), timeout_s: float = 1800, keep: bool = False,
        comment: str = "Battle Properties (written by robozoo)") -> RealRun:
    """Play ``robots`` (Robocode names as a battle file selects them: ``sample.Walls``, ``my.Bot*``)
    for ``rounds`` rounds with ``-DRANDOMSEED=seed`` in the prepared working folder ``wd``.

    ``positions`` is Robocode's initialPositions (text or (x, y, heading) triples); ``record`` asks
    for ``-recordXML``; ``jvm_args`` go to the JVM (``-DNOSECURITY=true``, ``-D...``). The
    ``TAG.battle``, ``TAG.results`` and ``TAG.log`` files are deleted afterwards unless ``keep``
    (the log stays whenever the battle fails).
    """
    battle, results, log = wd / f"{tag}.battle", wd / f"{tag}.results", wd / f"{tag}.log"
    xml = wd / f"{tag}.xml" if record else None
    battle.write_text(robocode_files.battle_text(list(robots), rounds, width, height, positions=positions,
                                                 comment=comment))
    for p in (results, xml):
        if p is not None:
            p.unlink(missing_ok=True)
    cmd = java_command(engine, wd, battle, results, seed, xml, jvm_args=jvm_args)
    t0, c0 = time.perf_counter(), _child_cpu()
    with open(log, "w") as lf:
        try:
            subprocess.run(cmd, stdout=lf, stderr=subprocess.STDOUT, timeout=timeout_s, check=False)
        except subprocess.TimeoutExpired:
            raise EngineError(f"real Robocode battle {tag} ran over {timeout_s:.0f} s (log: {log})") from None
    wall, cpu = time.perf_counter() - t0, _child_cpu() - c0
    text = log.read_text(errors="replace")
    missing = _NOT_LOADED.search(text)
    if missing:      # Robocode plays on without the robot: that is no battle of these robots
        raise EngineError(f"real Robocode: {missing.group(0).strip()} (log: {log})")
    if not results.exists():  # the engine exits 0 even when it could not run the battle
        tail = text.strip().splitlines()[-3:]
        raise EngineError(f"real Robocode wrote no results for {tag} (log {log}: {' | '.join(tail)})")
    if xml is not None and not xml.exists():
        raise EngineError(f"real Robocode wrote no record for {tag} (log: {log})")
    out = RealRun(tag=tag, results_text=results.read_text(), record=xml, log=log, wall_s=round(wall, 2),
                  cpu_s=round(cpu, 2))
    if not keep:
        for p in (battle, results, log):
            p.unlink(missing_ok=True)
    return out


# ------------------------------------------------------------------------------------------------
# The -recordXML record
# ------------------------------------------------------------------------------------------------

def read_ticks_per_round(xml_path: Path) -> list[int]:
    """Ticks of each round from the ``<recordInfo>`` header of a record (read only the head;
    the count includes each round's turn 0)."""
    ticks: list[int] = []
    with open(xml_path, encoding="utf-8") as f:
        for line in f:
            m = re.search(r'<turns value="(\d+)"', line)
            if m:
                ticks.append(int(m.group(1)))
            if "</recordInfo>" in line:
                break
    return ticks


def iter_turns(xml_path: Path) -> Iterator[ET.Element]:
    """Every ``<turn>`` element of a record, streaming (each is cleared once the caller moves on)."""
    for _, el in ET.iterparse(xml_path, events=("end",)):
        if el.tag == "turn":
            yield el
            el.clear()


def read_turn(el: ET.Element, name_of: Callable[[str], str] = robozoo_name) -> dict:
    """One ``<turn>``: its round and turn, every robot (by ``name_of`` its Robocode name: x, y,
    headings in radians, velocity, energy, gun heat, state, the round's score components) and
    every bullet (id, owner, state, power, x, y)."""
    robots, ids = {}, {}
    for r in el.iter("robot"):
        name = name_of(r.get("name"))
        ids[r.get("id")] = name
        score = r.find("score")
        robots[name] = {
            "x": float(r.get("x")), "y": float(r.get("y")),
            "heading": float(r.get("bodyHeading")), "gun_heading": float(r.get("gunHeading")),
            "radar_heading": float(r.get("radarHeading")),
            "velocity": float(r.get("velocity")), "energy": float(r.get("energy")),
            "gun_heat": float(r.get("gunHeat")), "state": r.get("state"),
            "score": {f: float(score.get(a)) for a, f in RECORD_SCORES.items()} if score is not None else {},
        }
    bullets = [{"id": b.get("id"), "owner": ids.get(b.get("id", "").split("-")[0]), "state": b.get("state"),
                "power": float(b.get("power")), "x": float(b.get("x")), "y": float(b.get("y"))}
               for b in el.iter("bullet")]
    return {"round": int(el.get("round")), "turn": int(el.get("turn")), "robots": robots, "bullets": bullets}
