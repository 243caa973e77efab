"""Bots in other languages play sandboxed: the Node and C examples speak the bot protocol and play a
tournament under their own names, and the jail's limits let a JVM start (the fork bomb is tests/test_jail.py's).
Where the machine refuses sandboxed bots (``refusal.py``), each is checked to be refused in one line."""
import json
import shutil
import subprocess
from pathlib import Path

import pytest

from refusal import beside_twin, check_refused
from robozoo import run_battle
from robozoo.tournament.cli import main

EXAMPLES = Path(__file__).resolve().parent.parent / "examples" / "other-languages"


def _play(capsys, tmp_path, spec):
    js = tmp_path / "t.json"
    assert main(["run", "--bots", f"{spec},sittingduck", "--rounds", "1", "--db", str(tmp_path / "t.sqlite"),
                 "--json", str(js), "--out", "", "--quiet"]) == 0, capsys.readouterr().err
    return {b["name"]: b for b in json.loads(js.read_text())["bots"]}


@pytest.mark.skipif(shutil.which("node") is None, reason="node not installed (apt-get install -y nodejs)")
def test_a_node_bot_plays_sandboxed_under_its_own_name(capsys, tmp_path):
    if check_refused(f"exec:{EXAMPLES / 'protocol_bot.js'}"):
        return
    bots = _play(capsys, tmp_path, f"exec:{EXAMPLES / 'protocol_bot.js'}")
    assert bots["NodeBot"]["crashes"] == 0 and bots["NodeBot"]["total_score"] > bots["sittingduck"]["total_score"]


@pytest.mark.skipif(shutil.which("gcc") is None, reason="gcc not installed (apt-get install -y gcc)")
def test_a_c_bot_built_under_tmp_plays_sandboxed(capsys, tmp_path):
    binary = tmp_path / "cbot"                   # under /tmp: its execute bit must survive the private /tmp
    subprocess.run(["gcc", "-O2", "-o", str(binary), str(EXAMPLES / "protocol_bot.c"), "-lm"], check=True)
    if check_refused(f"exec:{binary}"):
        return
    bots = _play(capsys, tmp_path, f"exec:{binary}")
    assert bots["CBot"]["crashes"] == 0 and bots["CBot"]["total_score"] > bots["sittingduck"]["total_score"]


@pytest.mark.skipif(shutil.which("java") is None, reason="java not installed (apt-get install -y default-jdk; "
                    ".ci/run installs robocode, which brings one)")
def test_a_java_bot_plays_sandboxed(capsys, tmp_path):
    if check_refused(f"exec:{EXAMPLES / 'protocol_bot_java'}"):
        return
    res = run_battle([f"exec:{EXAMPLES / 'protocol_bot_java'}", "sittingduck"], rounds=1, seed=1)   # (the tournament: Node's and C's)
    assert res.crashes == {"protocol_bot_java": 0, "sittingduck": 0}, res.errors
    assert res.totals["protocol_bot_java"].total > res.totals["sittingduck"].total


HOARDER = '''import ctypes, os, sys
from robozoo.bots import Robot


class Hoarder(Robot):
    def run(self):
        libc = ctypes.CDLL(None, use_errno=True)
        big = libc.shmget(0, {shm_mb} << 20, 0o1600)         # IPC_PRIVATE, IPC_CREAT | 0600
        files = 0
        try:
            for i in range({files}):
                open(f"/tmp/f{{i}}", "w").close()
                files += 1
        except OSError:
            pass
        print("shm", big >= 0, "files", files, file=sys.stderr)
        while True:
            yield from self.ahead(20)
'''


def test_shared_memory_and_tmp_files_are_capped_for_the_jail(tmp_path):
    got = beside_twin(tmp_path, "Hoarder", HOARDER.format(shm_mb=256, files=20000),
                       HOARDER.format(shm_mb=1, files=100), 3)     # the twin: what a bot may do
    if got is None:
        return
    res, ref, applied = got
    assert "shm True files 100" in ref.console["hoarder"]
    words = res.console["hoarder"].split()
    assert "private-tmp" in applied and int(words[words.index("files") + 1]) < 5000   # out of inodes
    if "ipc-limits" in applied:
        assert words[words.index("shm") + 1] == "False"                 # 256 MiB of shm refused
    assert res.totals["sittingduck"] == ref.totals["sittingduck"]


PROBER = '''import ctypes, os, sys
from robozoo.bots import Robot


class Prober(Robot):
    def run(self):
        libc = ctypes.CDLL(None, use_errno=True)
        results = []
        if {probe}:
            for name, call in (("unshare", lambda: libc.unshare(0x10000000)),          # a user namespace
                               ("ptrace", lambda: libc.ptrace(0, 0, None, None)),       # PTRACE_TRACEME
                               ("keyctl", lambda: libc.syscall(250, 0, 0, 0, 0, 0))):   # SYS_keyctl
                rc = call()
                results.append(f"{{name}}={{'refused' if rc == -1 and ctypes.get_errno() == 1 else rc}}")
        results.append(f"pid={{os.getpid() > 0}}")          # what a bot does need still works
        print(" ".join(results), file=sys.stderr)
        while True:
            yield from self.ahead(20)
'''


def test_a_seccomp_filter_refuses_what_a_bot_never_needs(tmp_path):
    got = beside_twin(tmp_path, "Prober", PROBER.format(probe=True), PROBER.format(probe=False), 4)
    if got is None:
        return
    res, ref, applied = got
    assert "pid=True" in ref.console["prober"]
    assert "seccomp" in applied
    assert "unshare=refused ptrace=refused keyctl=refused pid=True" in res.console["prober"]
    assert res.totals["sittingduck"] == ref.totals["sittingduck"] and res.crashes["prober"] == 0
