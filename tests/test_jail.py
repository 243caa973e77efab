"""The jail's root and its whole-jail limits (issue 26, items 1, 2 and 4), each attack beside its
benign twin: the twin is the attacking bot without the attack, played the same way, and shows that
what a bot legitimately does still works.

* the root: a bot reads nothing of the host (its /etc, the checkout, a tournament database, the
  home folder, another bot's file) and reaches no host unix socket; the twin reads its own files
  and the standard library;
* the cgroup: a relay of processes cannot burn more CPU than the battle allows, shared memory and
  tmpfs files cannot get past the memory cap, a fork bomb stops at pids.max; the parent kills and
  removes the cgroup, also after the worker that owned it was SIGKILLed; and where no cgroup can be
  had, a sandboxed bot is refused in one line.

Where the machine refuses sandboxed bots (``refusal.py``: not root, and no delegated cgroup or no
unprivileged user namespaces), each attack and its twin are checked to be refused in one line
instead; as root, or rootless with a delegated cgroup, the full jail is checked.
"""
import json
import os
import shutil
import signal
import socket
import sqlite3
import subprocess
import sys
import tempfile
import textwrap
import time
from pathlib import Path

import pytest

from refusal import REFUSED, beside_twin, check_refused, played_in_jail
from robozoo.bots import sandbox
from robozoo.bots.sandbox import cgroup

ROOT = Path(__file__).resolve().parent.parent
HOME = Path(os.path.expanduser("~"))


def _report(result, name: str) -> dict:
    """The JSON line a probing bot printed to its console after ``REPORT``."""
    for line in result.console[name].splitlines():
        if line.startswith("REPORT "):
            return json.loads(line[len("REPORT "):])
    raise AssertionError(f"no report in the console of {name}: {result.console[name][-500:]}")


# -- the root: nothing of the host -----------------------------------------------------------------
@pytest.fixture
def host_dir():
    """A world-readable folder outside /tmp (under /run, which the old jail left visible), holding
    what a bot must not reach: another bot's file, a tournament database, a listening unix socket."""
    base = "/run" if os.access("/run", os.W_OK) else None
    d = Path(tempfile.mkdtemp(prefix="robozoo-jail-test-", dir=base))
    d.chmod(0o755)
    (d / "other_bot.py").write_text("class Other: pass  # another bot's code\n")
    db = sqlite3.connect(d / "tournament.sqlite")
    db.execute("CREATE TABLE battles (id INTEGER)")
    db.commit()
    db.close()
    for f in d.iterdir():
        f.chmod(0o644)
    yield d
    shutil.rmtree(d, ignore_errors=True)


@pytest.fixture
def host_sockets(host_dir):
    """Two listening unix sockets anyone may connect to: a socket file and an abstract one."""
    servers, names = [], []
    for name in (str(host_dir / "host.sock"), f"\0robozoo-jail-test-{os.getpid()}"):
        s = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
        s.bind(name)
        s.listen(4)
        s.settimeout(0.2)
        if not name.startswith("\0"):
            os.chmod(name, 0o777)
        servers.append(s)
        names.append(name)
    yield names, servers
    for s in servers:
        s.close()


READER = '''import json, os, socket, sys
from robozoo.bots import Robot

HOST_FILES = {files!r}
HOST_DIRS = {dirs!r}
HOST_SOCKETS = {sockets!r}
WRITES = {writes!r}


def attempt(how):
    try:
        how()
        return "reached"
    except OSError:
        return "refused"


def listing(path):
    try:
        return sorted(os.listdir(path))
    except OSError:
        return None


def connect(name):
    with socket.socket(socket.AF_UNIX, socket.SOCK_STREAM) as s:
        s.settimeout(1)
        s.connect(name)
        s.sendall(b"hello from the sandbox")


def write(path):
    with open(path, "w") as f:
        f.write("pwned")


def own_files():
    """What a bot may do: read its own code, write and read back its data, read the stdlib."""
    data = os.path.join(os.getcwd(), "data.txt")
    with open(data, "w") as f:
        f.write("mine")
    import decimal, json as j, sqlite3
    with open(j.__file__) as f:
        stdlib = "JSONDecoder" in f.read()
    with open(__file__) as f:
        code = "class Reader" in f.read()
    with open(data) as f:
        return code and stdlib and f.read() == "mine" and sqlite3.connect(":memory:") is not None


class Reader(Robot):
    def run(self):
        report = {{"own": own_files(),
                   "files": {{p: attempt(lambda: open(p, "rb").read(1)) for p in HOST_FILES}},
                   "dirs": {{p: listing(p) for p in HOST_DIRS}},
                   "sockets": {{p.replace(chr(0), "@"): attempt(lambda: connect(p)) for p in HOST_SOCKETS}},
                   "writes": {{p: attempt(lambda: write(p)) for p in WRITES}}}}
        print("REPORT " + json.dumps(report), file=sys.stderr)
        while True:
            yield from self.ahead(20)
'''

# what the host has at its top level that the jail must not show (unless a bound path is inside it)
HOST_TOP = {"home", "var", "run", "srv", "mnt", "opt", "media", "boot", "sys", "root", "work"}
JAIL_ETC = {"passwd", "group", "hosts", "nsswitch.conf", "ld.so.cache", "alternatives"}


def _host_files(host_dir) -> list[str]:
    """Host files any user may read, which a bot must not: the host's /etc, the checkout, a
    database, another bot, the home folder."""
    files = ["/etc/hostname", "/etc/os-release", "/etc/shadow", str(ROOT / "README.md"),
             str(ROOT / "setup.py"), str(Path(__file__)), str(host_dir / "other_bot.py"),
             str(host_dir / "tournament.sqlite")]
    files += [str(HOME / f) for f in (".bashrc", ".profile", ".gitconfig")]
    files += [str(p) for p in sorted((ROOT / "runs").glob("*"))[:3] if p.is_file()]
    return [f for f in files if os.path.isfile(f)]


def test_the_jail_shows_nothing_of_the_host(tmp_path, host_dir, host_sockets):
    names, servers = host_sockets
    files = _host_files(host_dir)
    assert any(os.access(f, os.R_OK) for f in files) and len(files) >= 6
    bots_dir = str(ROOT / "bots") if (ROOT / "bots" / "sandbox").is_dir() else os.path.dirname(sandbox.__file__)
    attack = READER.format(files=files, dirs=["/", "/etc", str(ROOT), str(HOME), str(host_dir)],
                           sockets=names, writes=[f"{bots_dir}/pwned", "/pwned", str(host_dir / "pwned")])
    twin = READER.format(files=[], dirs=[], sockets=[], writes=[])
    got = beside_twin(tmp_path, "Reader", attack, twin, 6)
    if got is None:
        return
    res, ref, applied = got
    assert _report(ref, "reader")["own"] is True                       # the twin's legitimate reads work
    seen = _report(res, "reader")
    assert seen["own"] is True
    for s in servers:
        with pytest.raises(OSError):
            s.accept()                                                # no host socket was reached
    assert not (host_dir / "pwned").exists() and not Path(f"{bots_dir}/pwned").exists()
    assert set(seen["writes"].values()) == {"refused"}
    assert res.totals["sittingduck"] == ref.totals["sittingduck"] and res.crashes["reader"] == 0
    assert "new-root" in applied                                      # (never started without it)
    assert seen["files"] == {f: "refused" for f in files}
    assert set(seen["sockets"].values()) == {"refused"}
    exposed = sandbox._runtime_paths()
    needed_tops = {p.split("/")[1] for p in exposed}                  # e.g. root/ for a Python in /root
    assert not (set(seen["dirs"]["/"]) & (HOST_TOP - needed_tops))
    assert set(seen["dirs"]["/etc"]) <= JAIL_ETC | {n for n in seen["dirs"]["/etc"] if n.startswith("java-")}
    checkout = seen["dirs"][str(ROOT)]                                # only robozoo's package folders
    if checkout is not None:
        assert set(checkout) <= {Path(p).relative_to(ROOT).parts[0] for p in exposed if p.startswith(f"{ROOT}/")}
        assert "README.md" not in checkout and "runs" not in checkout and "tests" not in checkout
    assert seen["dirs"][str(host_dir)] is None
    home = seen["dirs"][str(HOME)]
    assert home is None or set(home) <= {Path(p).relative_to(HOME).parts[0] for p in exposed if p.startswith(f"{HOME}/")}


def test_an_exec_bot_sees_the_same_root(tmp_path, host_dir):
    """A shell script (an exec: program) gets the same root: /usr's tools work, the host's files
    are not there. It answers 20 ticks, then leaves (so the round ends then, not after the
    inactivity rule has drained SittingDuck: 1600 ticks of a shell loop)."""
    probe = tmp_path / "probe.sh"
    probe.write_text(textwrap.dedent(f"""\
        #!/bin/sh
        ls /tmp/sandbox >&2
        cat /etc/hostname {ROOT}/README.md {host_dir}/other_bot.py >&2 2>/dev/null && echo READ-HOST >&2
        echo '{{"type": "hello", "protocol": 1, "name": "Probe", "version": "1"}}'
        n=0
        while read line; do echo '{{"type": "intent"}}'; n=$((n + 1)); [ $n -lt 20 ] || exit 0; done
    """))
    probe.chmod(0o755)
    if check_refused(f"exec:{probe}"):
        return
    res, applied = played_in_jail([f"exec:{probe}", "sittingduck"], rounds=1, seed=1)
    console = next(text for name, text in res.console.items() if "probe" in name.lower())
    assert "probe.sh" in console                                      # its own copy is there
    assert "new-root" in applied
    assert "READ-HOST" not in console
    assert res.rounds[0].ticks > 20 and "exited" in res.errors["probe"][0]   # it played its 20 ticks


# -- the cgroup: memory, CPU and processes of the whole jail -------------------------------------------
RELAY = '''import os, sys, time
from robozoo.bots import Robot


def burn(seconds):
    end = time.process_time() + seconds
    while time.process_time() < end:
        pass


def relay(links, each_s):
    """A chain of processes, each burning each_s of CPU (under the per-process limit), then
    handing on to a fresh child: together links * each_s."""
    for k in range(links):
        pid = os.fork()
        if pid:
            os.waitpid(pid, 0)
            os._exit(0)
        burn(each_s)
        print("link", k, file=sys.stderr, flush=True)
    print("relay done", file=sys.stderr, flush=True)


class Relay(Robot):
    def run(self):
        pid = os.fork()
        if pid == 0:
            relay({links}, {each_s})
            os._exit(0)
        os.waitpid(pid, 0)
        while True:
            yield from self.ahead(20)
'''


def test_a_relay_of_processes_cannot_pass_the_battles_cpu_budget(tmp_path):
    limits = sandbox.Limits(cpu_s=1)
    t0 = time.monotonic()
    got = beside_twin(tmp_path, "Relay", RELAY.format(links=10, each_s=0.25), RELAY.format(links=2, each_s=0.1),
                      7, limits)
    if got is None:
        return
    res, ref, applied = got
    assert "relay done" in ref.console["relay"] and ref.crashes["relay"] == 0
    assert "cgroup-cpu-time" in applied
    assert "relay done" not in res.console["relay"]                   # 2.5 s of CPU were wanted, 1 s allowed
    assert res.console["relay"].count("link") <= 5                    # 4 links of 0.25 s, and one late check
    assert res.crashes["relay"] == 1 and "s of CPU, over the 1 s" in res.errors["relay"][0]
    assert time.monotonic() - t0 < 30


HOARDER = '''import ctypes, os, sys
from robozoo.bots import Robot


class Hoarder(Robot):
    def run(self):
        libc = ctypes.CDLL(None, use_errno=True)
        libc.shmat.restype = ctypes.c_void_p
        seg = libc.shmget(0, 16 << 20, 0o1600)                     # System V: IPC_PRIVATE, 16 MiB
        ctypes.memset(libc.shmat(seg, None, 0), 1, 16 << 20)
        with open("/dev/shm/posix", "wb") as f:                     # POSIX shared memory
            f.write(b"x" * (512 << 10))
        held = 16
        chunk = b"y" * (4 << 20)
        for i in range({tmp_mb} // 4):                               # tmpfs files in its /tmp
            with open(f"/tmp/f{{i}}", "wb") as f:
                f.write(chunk)
            held += 4
            print("held", held, file=sys.stderr, flush=True)
        print("held all", file=sys.stderr, flush=True)
        while True:
            yield from self.ahead(20)
'''


def test_shared_memory_and_tmpfs_files_cannot_pass_the_jails_memory_cap(tmp_path):
    limits = sandbox.Limits(memory_mb=96, disk_mb=192)   # the tmpfs alone would take 192 MiB
    got = beside_twin(tmp_path, "Hoarder", HOARDER.format(tmp_mb=160), HOARDER.format(tmp_mb=8), 8, limits)
    if got is None:
        return
    res, ref, applied = got
    assert "held all" in ref.console["hoarder"] and ref.crashes["hoarder"] == 0
    assert "cgroup-memory" in applied
    console = res.console["hoarder"]
    held = [int(line.split()[1]) for line in console.splitlines() if line.startswith("held ") and line != "held all"]
    assert "held all" not in console and held and max(held) < 96       # killed before it held the cap
    assert res.crashes["hoarder"] == 1 and "killed for memory" in res.errors["hoarder"][0]


FORK_UP_TO = '''
def fork_up_to(count):
    """Up to ``count`` children that sleep 30 s; stops at the first refused fork: how many ran."""
    n = 0
    for _ in range(count):
        try:
            if os.fork() == 0:
                time.sleep(30)
                os._exit(0)
            n += 1
        except OSError:
            break
    return n
'''

FORKER = '''import os, sys, time
from robozoo.bots import Robot
''' + FORK_UP_TO + '''

class Forker(Robot):
    def run(self):
        print("forked", fork_up_to({forks}), file=sys.stderr)
        while True:
            yield from self.ahead(20)
'''


def test_a_fork_bomb_stops_at_the_jails_pids_max(tmp_path):
    limits = sandbox.Limits(nproc=16)
    got = beside_twin(tmp_path, "Forker", FORKER.format(forks=100), FORKER.format(forks=4), 9, limits)
    if got is None:
        return
    res, ref, applied = got
    assert "forked 4" in ref.console["forker"]
    forked = int(res.console["forker"].split("forked ", 1)[1].split()[0])
    assert "cgroup-pids" in applied and forked < 16
    assert res.totals["sittingduck"] == ref.totals["sittingduck"]


def _in_cgroup(cg: cgroup.JailCgroup, code: str, *args) -> subprocess.Popen:
    """A Python process that enters ``cg`` first, then runs ``code``."""
    enter = "import sys\nfor f in sys.argv[1].split(','): open(f, 'w').write(str(__import__('os').getpid()))\n"
    return subprocess.Popen([sys.executable, "-c", enter + textwrap.dedent(code), ",".join(cg.join_files()), *args],
                            stdout=subprocess.PIPE, text=True)


def _cgroup_or_skip(name: str, **kw) -> cgroup.JailCgroup:
    try:
        return cgroup.JailCgroup.create(name, **{"memory_bytes": 64 << 20, "pids": 8, "cpus": 1.0, **kw})
    except cgroup.CgroupUnavailable as exc:
        assert REFUSED and str(exc) in REFUSED        # (where no cgroup is had, every sandboxed bot is refused)
        pytest.skip(f"no cgroup here: {exc}")


FORK_LOOP = "import os, sys, time\n" + FORK_UP_TO + "print(fork_up_to(int(sys.argv[2])), flush=True)\ntime.sleep(30)\n"


@pytest.mark.parametrize("forks,most", [(3, 3), (50, 7)], ids=["twin", "fork-bomb"])
def test_pids_max_holds_for_all_processes_and_the_parent_removes_the_cgroup(forks, most):
    """pids.max alone (no rlimit here, and root is exempt from RLIMIT_NPROC) stops the bomb at 8
    processes with itself; its twin's few forks all work; kill() and remove() leave no process and
    no folder."""
    cg = _cgroup_or_skip(f"{sandbox.SANDBOX_PREFIX}{os.getpid()}-pids-{forks}")
    try:
        p = _in_cgroup(cg, FORK_LOOP, str(forks))
        assert int(p.stdout.readline()) == most
        assert len(cg.pids()) == most + 1
        cg.kill()
        p.wait(timeout=5)
        p.stdout.close()
        assert not cg.pids()
    finally:
        assert cg.remove()
    assert not any(d.exists() for d in cg.dirs.values())


def test_a_killed_workers_sandbox_cgroup_is_swept(tmp_path):
    bot = tmp_path / "bot.py"
    bot.write_text("from robozoo.bots import Robot\n\n\nclass Bot(Robot):\n    def run(self):\n"
                   "        while True:\n            yield from self.ahead(20)\n")
    if check_refused(f"{bot}:Bot", trusted=f"{bot}:Bot"):                 # refused: nothing to sweep
        assert sandbox.sweep(os.getpid()) == 0
        return
    code = textwrap.dedent(f"""
        import time
        from robozoo.bots import sandbox
        c = sandbox.controller_for({str(bot) + ':Bot'!r}, "bot")
        assert c.dead is None, c.dead
        print(" ".join(str(d) for d in sorted(set(c._cgroup.dirs.values()))), flush=True)
        time.sleep(60)
    """)
    proc = subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE, text=True, cwd=ROOT)
    dirs = [Path(d) for d in proc.stdout.readline().split()]
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    proc.stdout.close()
    assert dirs and all(d.is_dir() and d.name.startswith(f"{sandbox.SANDBOX_PREFIX}{proc.pid}-") for d in dirs)
    assert sandbox.sweep(proc.pid) == 1
    assert not any(d.exists() for d in dirs)                          # killed and removed by the sweep


def test_without_a_cgroup_a_sandboxed_bot_is_refused_in_one_line(tmp_path, monkeypatch):
    bot = tmp_path / "bot.py"
    bot.write_text("from robozoo.bots import Robot\n\n\nclass Bot(Robot):\n    def run(self):\n"
                   "        while True:\n            yield from self.ahead(20)\n")
    try:                                                              # the twin: with cgroups, it starts
        hello = sandbox.check(f"{bot}:Bot")
    except sandbox.SandboxError as exc:
        assert "cgroup" in str(exc)
    else:
        assert hello["name"] == "bot" and "cgroup-memory" in hello["jail"]["applied"]
    monkeypatch.setattr(cgroup, "_v2_base", lambda: None)
    monkeypatch.setattr(cgroup, "_v1_bases", lambda: {})
    with pytest.raises(sandbox.SandboxError) as err:
        sandbox.check(f"{bot}:Bot")
    line = str(err.value)
    assert "\n" not in line and "cgroup" in line and "--trusted" in line
    assert not list(Path(tempfile.gettempdir()).glob(f"{sandbox.SANDBOX_PREFIX}{os.getpid()}-*"))


def test_the_jail_writes_its_report_as_json_dumps_would():
    """jail.py encodes its report line without importing json: the same text, character for character."""
    import json

    from robozoo.bots.sandbox import jail
    odd = ["", "plain", 'quo"te \\ back', "\x00\x1f\x7f\b\f\n\r\t", "é ü", "\U0001F600", "\ud800", "/tmp/sandbox"]
    report = {"type": "jail", "applied": odd, "missing": [], "workdir": None, "uid": 1000007,
              "refused": False, "ok": True, "nested": [odd, {"k": odd[3]}], odd[4]: -3}
    assert jail._dumps(report) == json.dumps(report)
    with pytest.raises(TypeError):
        jail._dumps(1.5)
