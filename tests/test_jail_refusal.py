"""Never weaker (issue 26, item 8): where the jail cannot build every part of itself, it refuses
before any of the bot's code runs, and the bot is refused in one line; a bot that starts has
every part. Beside its twin: the same bot in a jail that can be built plays."""
import json
import subprocess
import sys
import textwrap

from robozoo.bots import sandbox
from robozoo.bots.sandbox import jail

BOT = """from pathlib import Path
try:                                   # (a host path: reached only by a bot run without its jail)
    Path({marker!r}).write_text("ran")
except OSError:
    pass
from robozoo.bots import Robot


class Bot(Robot):
    def run(self):
        while True:
            yield from self.ahead(10)
"""

# jail.py, started under a seccomp filter that refuses namespaces (unshare, mount, ...), as a
# container without the privilege to make them would: it cannot build its root
NO_NAMESPACES = textwrap.dedent("""
    import sys
    sys.path.insert(0, {folder!r})
    import jail
    jail._prctl(jail.PR_SET_NO_NEW_PRIVS, 1)
    assert jail._seccomp(jail._seccomp_library())
    sys.argv[0] = jail.__file__
    sys.exit(jail.main(sys.argv[1:]))
""")


def _start(tmp_path, monkeypatch=None):
    marker = tmp_path / "bot-ran"
    bot = tmp_path / "bot.py"
    bot.write_text(BOT.format(marker=str(marker)))
    if monkeypatch is not None:
        wrapper = tmp_path / "no_namespaces.py"
        wrapper.write_text(NO_NAMESPACES.format(folder=str(sandbox.JAIL.parent)))
        monkeypatch.setattr(sandbox, "JAIL", wrapper)
    cmd, copy_in = sandbox.plugin_command(f"{bot}:Bot")
    c = sandbox.SandboxController(cmd, "bot", copy_in)
    try:
        return c.dead, dict(c.jail), marker.exists()
    finally:
        c.close()


def test_a_jail_that_cannot_be_built_refuses_before_the_bot_runs(tmp_path, monkeypatch):
    (tmp_path / "twin").mkdir()
    twin_dead, twin_jail, twin_ran = _start(tmp_path / "twin")
    refused = sandbox.unavailable()
    if refused is None:                                       # the twin: started, in the full jail
        assert twin_dead is None and not twin_ran
        assert set(jail.REQUIRED) <= set(twin_jail["applied"])
    else:
        assert twin_dead == refused and not twin_ran
    dead, report, ran = _start(tmp_path, monkeypatch)
    assert not ran                                            # none of its code ran outside a jail
    assert dead is not None and "\n" not in dead and dead.startswith("refusing to run a sandboxed bot")
    if refused is None:                                       # refused by the jail itself, naming why
        assert "without its full jail: namespaces (" in dead and "Operation not permitted" in dead
        assert report.get("refused") and report.get("workdir") is None
    assert "--trusted" in dead


def test_the_jail_refuses_what_lacks_a_required_part(tmp_path):
    """jail.py alone: with no cgroup to enter (none in its configuration), it reports what it
    lacks and exits before it starts the command, as root or not."""
    marker = tmp_path / "ran"
    cfg = {"copy_in": {}, "expose": [], "root_dir": str(tmp_path), "fallback_dir": str(tmp_path), "env": {},
           "limits": {}}
    out = subprocess.run([sys.executable, "-I", "-S", str(sandbox.JAIL), json.dumps(cfg), "--", "/bin/sh", "-c",
                          f"echo ran > {marker}"], capture_output=True, text=True, timeout=30, cwd=tmp_path)
    report = json.loads(out.stdout.splitlines()[0])
    assert out.returncode == 112 and not marker.exists()
    assert report["type"] == "jail" and report["workdir"] is None
    assert "cgroup-memory" in report["refused"] or "namespaces" in report["refused"]
