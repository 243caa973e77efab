"""Debian's real Robocode engine: find it, prepare a working folder, build its command line.

Robocode 1.9 headless, as its own documentation gives it: Java 17 needs ``--add-opens`` for the jar
URL handler, the CPU constant is pinned so that a loaded machine skips no turns, and
``-tps 10000`` runs unthrottled. ``robozoo.tournament.robocode.battle`` runs a battle with it.
"""
from __future__ import annotations

import os
import shutil
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Sequence

ADD_OPENS = "--add-opens=java.base/sun.net.www.protocol.jar=ALL-UNNAMED"
INSTALL_HINT = "apt-get install -y robocode"


class EngineError(Exception):
    """A problem the user can fix; the CLIs print it as one line."""


@dataclass(frozen=True)
class RealEngine:
    java: str
    jar: Path              # /usr/share/java/robocode.jar
    data: Path             # /usr/share/games/robocode (robots/, config/, battles/)

    @property
    def javac(self) -> str | None:
        """The ``javac`` next to ``java`` (or on PATH); None when only a JRE is installed."""
        here = Path(os.path.realpath(self.java)).with_name("javac")
        return str(here) if here.exists() else shutil.which("javac")


def find_engine(jar: str | None = None, java: str | None = None, install: bool = False) -> RealEngine:
    """Locate Java and Debian's robocode (installing it with apt-get when ``install``)."""
    jar_path = Path(jar or "/usr/share/java/robocode.jar")
    data = Path("/usr/share/games/robocode")
    java_bin = java or shutil.which("java")
    if (not jar_path.exists() or java_bin is None) and install:
        if shutil.which("apt-get") is None:
            raise EngineError("real Robocode not found and apt-get is unavailable: install Robocode 1.9.3.9 "
                              "and pass --robocode-jar PATH")
        print("installing Debian's robocode (apt-get install -y robocode) ...", file=sys.stderr)
        env = dict(os.environ, DEBIAN_FRONTEND="noninteractive")
        for cmd in (["apt-get", "update", "-qq"], ["apt-get", "install", "-y", "-qq", "robocode"]):
            if subprocess.run(cmd, env=env, stdout=subprocess.DEVNULL).returncode != 0:
                raise EngineError(f"`{' '.join(cmd)}` failed: install robocode by hand (needs root), "
                                  "or use --robozoo-only with the cached real results")
        java_bin = java or shutil.which("java")
    if not jar_path.exists():
        raise EngineError(f"real Robocode not found ({jar_path} missing): run `{INSTALL_HINT}` "
                          "(or pass --install / --robocode-jar PATH), or use --robozoo-only")
    if java_bin is None:
        raise EngineError("java not found on PATH: `apt-get install default-jre-headless`, or pass --java PATH")
    if not (data / "robots" / "sample").is_dir():
        raise EngineError(f"Robocode's sample robots not found under {data}/robots: reinstall the robocode package")
    return RealEngine(java=java_bin, jar=jar_path, data=data)


# Per-turn CPU budget written into the working dir's config. Robocode measures ~4 ms on this machine;
# under load a robot thread that is merely not scheduled in time then skips turns and acts on stale
# state, which made same-seed runs differ. 1 s is never reached by the sample robots, so every run is
# the unloaded-machine battle (the engine does not wait longer than a robot actually takes).
CPU_CONSTANT_NS = 1_000_000_000


def prepare_workdir(engine: RealEngine, wd: Path, cpu_constant_ns: int = CPU_CONSTANT_NS) -> Path:
    """A writable Robocode working dir (robots, config, battles copied once; CPU budget pinned)."""
    wd.mkdir(parents=True, exist_ok=True)
    for sub in ("robots", "config", "battles"):
        if not (wd / sub).exists():
            shutil.copytree(engine.data / sub, wd / sub)
    props = wd / "config" / "robocode.properties"
    lines = [ln for ln in (props.read_text().splitlines() if props.exists() else [])
             if not ln.startswith(("robocode.cpu.constant=", "robocode.options.battle.desiredTPS="))]
    lines += [f"robocode.cpu.constant={cpu_constant_ns}", "robocode.options.battle.desiredTPS=10000"]
    props.write_text("\n".join(lines) + "\n")
    return wd


def java_command(engine: RealEngine, wd: Path, battle: Path, results: Path, seed: int,
                 record_xml: Path | None = None, jvm_args: Sequence[str] = ()) -> list[str]:
    """The headless command line (Robocode's -battle -nodisplay -nosound -tps -results); ``jvm_args`` go before the class."""
    cmd = [engine.java, "-Xmx512M", "-Djava.awt.headless=true", ADD_OPENS, *jvm_args,
           f"-DWORKINGDIRECTORY={wd}", f"-DRANDOMSEED={seed}", "-cp", str(engine.jar), "robocode.Robocode",
           "-battle", str(battle), "-nodisplay", "-nosound", "-tps", "10000", "-results", str(results)]
    if record_xml is not None:
        cmd += ["-recordXML", str(record_xml)]
    return cmd
