"""The jail's root (issue 26, item 1), each attack beside its benign twin: the twin is the
attacking bot without the attack, played the same way, and shows that what a bot legitimately does
still works: a bot reads nothing of the host (its /etc, the checkout, a tournament database, the
home folder, another bot's file) and reaches no host unix socket; the twin reads its own files and
the standard library.
"""
import json
import os
import shutil
import socket
import sqlite3
import tempfile
import textwrap
from pathlib import Path

import pytest

from robozoo import run_battle
from robozoo.bots import sandbox

ROOT = Path(__file__).resolve().parent.parent
HOME = Path(os.path.expanduser("~"))


def _beside_twin(tmp_path, cls: str, attack: str, twin: str, seed: int, limits=None):
    """The attacking bot and its benign twin, each a file plugin against SittingDuck (sandboxed):
    (attack's result, twin's result, what the jail applied)."""
    results = []
    for name, source in (("attack", attack), ("twin", twin)):
        path = tmp_path / f"{name}.py"
        path.write_text(source)
        results.append(run_battle([f"{path}:{cls}", "sittingduck"], rounds=1, seed=seed, limits=limits))
    applied = sandbox.check(f"{tmp_path / 'twin.py'}:{cls}")["jail"]["applied"]
    return results[0], results[1], applied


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
    res, ref, applied = _beside_twin(tmp_path, "Reader", attack, twin, 6)
    assert _report(ref, "reader")["own"] is True                       # the twin's legitimate reads work
    seen = _report(res, "reader")
    assert seen["own"] is True
    for s in servers:
        with pytest.raises(OSError):
            s.accept()                                                # no host socket was reached
    assert not (host_dir / "pwned").exists() and not Path(f"{bots_dir}/pwned").exists()
    assert set(seen["writes"].values()) == {"refused"}
    assert res.totals["sittingduck"] == ref.totals["sittingduck"] and res.crashes["reader"] == 0
    if "new-root" not in applied:                                     # (not root: no jail root here)
        return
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
    are not there; its twin only lists its own folder."""
    probe = tmp_path / "probe.sh"
    probe.write_text(textwrap.dedent(f"""\
        #!/bin/sh
        ls /tmp/sandbox >&2
        cat /etc/hostname {ROOT}/README.md {host_dir}/other_bot.py >&2 2>/dev/null && echo READ-HOST >&2
        echo '{{"type": "hello", "protocol": 1, "name": "Probe", "version": "1"}}'
        while read line; do echo '{{"type": "intent"}}'; done
    """))
    probe.chmod(0o755)
    res = run_battle([f"exec:{probe}", "sittingduck"], rounds=1, seed=1)
    console = next(text for name, text in res.console.items() if "probe" in name.lower())
    assert "probe.sh" in console                                      # its own copy is there
    if "new-root" in sandbox.check(f"exec:{probe}")["jail"]["applied"]:
        assert "READ-HOST" not in console
