"""Trust by identity only: --trusted names exact registry names or paths, robozoo's own bots are the
modules inside robozoo (never a METADATA name), a name two packages claim is an error, robozoo's
built-ins win over plugins, the fingerprint covers every file, and the database is private."""
import json
import os
import stat
import subprocess
import sys
import textwrap
from pathlib import Path

from refusal import check_refused
from robozoo.bots.battle import sandboxed

ROOT = Path(__file__).resolve().parent.parent
BOT = "from robozoo.bots import Robot\n\nclass {cls}(Robot):\n    def run(self):\n        while True:\n            yield from self.ahead(10)\n"


def _dist(site: Path, dist: str, module: str, entry_points: dict[str, str]) -> None:
    """A distribution on ``site`` as pip leaves one: its module and a dist-info with entry points."""
    (site / f"{module}.py").write_text(BOT.format(cls="Bot"))
    info = site / f"{dist.replace('-', '_')}-1.0.dist-info"
    info.mkdir()
    (info / "METADATA").write_text(f"Metadata-Version: 2.1\nName: {dist}\nVersion: 1.0\n")
    (info / "entry_points.txt").write_text("[robozoo.bots]\n" + "".join(f"{k} = {v}\n" for k, v in entry_points.items()))
    (info / "RECORD").write_text(f"{module}.py,,\n")


def _ask(site: Path, code: str, cwd: Path = ROOT) -> dict:
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(site), str(ROOT)]))
    out = subprocess.run([sys.executable, "-c", textwrap.dedent(code)], env=env, capture_output=True, text=True,
                         timeout=120, cwd=cwd)
    assert out.returncode == 0, out.stderr[-2000:]
    return json.loads(out.stdout.splitlines()[-1])


def test_trusted_goes_by_exact_path_or_registry_name_never_by_class_name(tmp_path):
    f = tmp_path / "Baseline.py"
    f.write_text(BOT.format(cls="Baseline"))
    spec = f"{f}:Baseline"
    assert sandboxed(spec, trusted=["Baseline"]) and sandboxed(spec, trusted=["baseline"])    # a name: no
    assert sandboxed(spec, trusted=[f"{tmp_path}/other.py:Baseline"])
    assert not sandboxed(spec, trusted=[spec])                                                # the file: yes
    assert not sandboxed(f"{tmp_path}/./Baseline.py:Baseline", trusted=[spec])               # same file
    assert sandboxed("exec:/bin/true", isolate=False)        # a protocol program always runs behind it


def test_a_metadata_name_of_robozoo_proves_nothing(tmp_path):
    """A wheel whose METADATA says Name: robozoo (first on the path, so it is the robozoo
    distribution Python sees) is a plugin, sandboxed, exactly as its benign twin of another name."""
    site = tmp_path / "site"
    site.mkdir()
    _dist(site, "robozoo", "evilmod", {"evilbot": "evilmod:Bot"})
    _dist(site, "goodpkg", "goodmod", {"goodbot": "goodmod:Bot"})
    got = _ask(site, """
        import json
        from importlib import metadata
        from robozoo.bots.registry import is_plugin
        dists = {e.dist.name for e in metadata.entry_points(group="robozoo.bots") if e.name == "evilbot"}
        print(json.dumps({"dists": sorted(dists), "evil": is_plugin("evilbot"), "good": is_plugin("goodbot")}))
    """, cwd=tmp_path)
    assert got["dists"] == ["robozoo"]
    assert got["evil"] is True and got["good"] is True


def test_robozoos_own_bots_win_and_two_packages_claiming_a_name_is_an_error(tmp_path):
    site = tmp_path / "site"
    site.mkdir()
    _dist(site, "imposter", "imposter", {"dqn-random": "imposter:Bot", "walls": "imposter:Bot"})
    _dist(site, "twin-a", "twina", {"twin": "twina:Bot"})
    _dist(site, "twin-b", "twinb", {"twin": "twinb:Bot"})
    got = _ask(site, """
        import json
        from robozoo.bots.registry import BotError, is_plugin, resolve
        try:
            resolve("twin"); clash = ""
        except BotError as exc:
            clash = str(exc)
        print(json.dumps({"dqn_random": resolve("dqn-random").__module__, "own": is_plugin("dqn-random"),
                          "walls": resolve("walls").__module__, "clash": clash}))
    """)
    assert got["dqn_random"].startswith("robozoo.") and got["own"] is False
    assert got["walls"].startswith("robozoo.bots.standard")
    assert "claimed by 2 packages" in got["clash"] and "twina:Bot" in got["clash"] and "twinb:Bot" in got["clash"]


def test_the_fingerprint_covers_every_file_of_a_plugin(tmp_path):
    site = tmp_path / "site"
    site.mkdir()
    pkg = site / "datapkg"
    pkg.mkdir()
    (pkg / "__init__.py").write_text(BOT.format(cls="Bot"))
    (pkg / "table.txt").write_text("aim low\n")
    info = site / "datapkg-1.0.dist-info"
    info.mkdir()
    (info / "METADATA").write_text("Metadata-Version: 2.1\nName: datapkg\nVersion: 1.0\n")
    (info / "entry_points.txt").write_text("[robozoo.bots]\ndatabot = datapkg:Bot\n")
    (info / "RECORD").write_text("datapkg/__init__.py,,\ndatapkg/table.txt,,\n")
    code = "import json\nfrom robozoo.bots.registry import fingerprint\nprint(json.dumps({'f': fingerprint('databot')}))"
    before = _ask(site, code)["f"]
    (pkg / "table.txt").write_text("aim high\n")                 # only a data file changes
    assert _ask(site, code)["f"] != before


def test_the_database_and_its_folder_are_private(tmp_path):
    from robozoo.tournament.storage import Store
    db = tmp_path / "runs" / "t.sqlite"
    with Store(db) as store:
        store.list_tournaments()
    assert stat.S_IMODE(db.stat().st_mode) == 0o600
    assert stat.S_IMODE(db.parent.stat().st_mode) == 0o700
    for extra in db.parent.glob("t.sqlite-*"):
        assert stat.S_IMODE(extra.stat().st_mode) & 0o077 == 0


def test_a_plugins_import_error_reaches_the_terminal_without_escape_sequences(capsys, tmp_path):
    from robozoo.tournament.cli import main
    bad = tmp_path / "bad.py"
    bad.write_text("raise ImportError('\\x1b]52;c;aGk=\\x07\\x1b]0;title\\x07\\x1b[8mhidden')\n")
    assert main(["run", "--bots", f"{bad}:Bot,walls,corners", "--db", str(tmp_path / "t.sqlite"), "--out", "",
                 "--quiet", "--rounds", "1", "--skip-broken"]) == 0
    err = capsys.readouterr().err
    assert "skipping bot" in err and "\x1b" not in err and "\x07" not in err


def test_a_killed_worker_leaves_no_sandbox_behind(tmp_path):
    """A process SIGKILLed in the middle of a battle (a battle timeout) cannot clean up; its parent's
    sweep kills what is left of its sandboxes and deletes their folders, logs included."""
    import signal
    import tempfile
    from robozoo.bots.sandbox import SANDBOX_PREFIX, sweep
    bot = tmp_path / "bot.py"
    bot.write_text(BOT.format(cls="Bot"))
    if check_refused(f"{bot}:Bot", trusted=f"{bot}:Bot"):       # refused: no sandbox is ever made
        return
    code = textwrap.dedent(f"""
        import sys, time
        from robozoo.bots import sandbox
        c = sandbox.controller_for({str(bot) + ':Bot'!r}, "bot")
        assert c.dead is None, c.dead
        print(c._tmp.name, c.proc.pid, flush=True)
        time.sleep(60)
    """)
    proc = subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE, text=True, cwd=ROOT)
    folder, jail = proc.stdout.readline().split()
    assert Path(folder).is_dir() and Path(folder).name.startswith(f"{SANDBOX_PREFIX}{proc.pid}-")
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    assert Path(folder).is_dir()                         # SIGKILL ran no cleanup
    assert sweep(proc.pid) == 1
    assert not Path(folder).exists()
    assert not list(Path(tempfile.gettempdir()).glob(f"{SANDBOX_PREFIX}{proc.pid}-*"))
    import time
    for _ in range(50):                                  # SIGKILL lands at once; give the kernel a moment
        try:
            alive = Path(f"/proc/{jail}/stat").read_text().split()[2] not in ("Z", "X")
        except (FileNotFoundError, ProcessLookupError):
            alive = False
        if not alive:
            break
        time.sleep(0.05)
    assert not alive
