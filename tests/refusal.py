"""What the hostile-bot tests check where this machine cannot give a sandboxed bot its full jail.

``REFUSED`` is ``robozoo.bots.sandbox.unavailable()``: None where the jail can be had (root, or a
user with unprivileged user namespaces and a delegated cgroup), else the one line every sandboxed
bot is refused with (as for an unprivileged user with no cgroup of its own). There, an attack
cannot be played at all, so instead of the attack each test checks ``check_refused``: the bot is
refused in that one line, none of its code runs (not even at import), a battle plays it disabled
beside the in-process bots, and its benign twin, trusted by its exact spec, plays in-process.
CI runs these tests both as root and as an unprivileged user (``.ci/unprivileged``).
"""
from __future__ import annotations

from pathlib import Path

from robozoo.bots import sandbox
from robozoo.bots.battle import run_battle
from robozoo.bots.registry import bot_name

REFUSED = sandbox.unavailable()

MARKED = """from pathlib import Path
Path({marker!r}).write_text("its code ran")
from robozoo.bots import Robot


class Marked(Robot):
    def run(self):
        while True:
            yield from self.ahead(10)
"""


def check_refused(*specs: str, trusted: str | None = None, tmp_path: Path | None = None) -> bool:
    """Where the machine refuses sandboxed bots, check that it refuses each of ``specs`` in one
    line, for the reason of ``REFUSED``; that a battle plays each disabled while the built-in bot
    beside it plays; with ``tmp_path``, that a bot's module never runs (one that would leave a
    marker there leaves none); and that ``trusted`` (a benign twin), trusted by its exact spec,
    plays in-process without a crash. Returns whether the machine refuses (False: nothing was
    checked, and the caller's own checks apply)."""
    if not REFUSED:
        return False
    assert "\n" not in REFUSED and REFUSED.startswith("refusing to run a sandboxed bot"), REFUSED
    assert "--trusted" in REFUSED
    for spec in specs:
        try:
            sandbox.check(spec)
        except sandbox.SandboxError as exc:
            line = str(exc)
            assert "\n" not in line and line.split(":")[0] == REFUSED.split(":")[0], (spec, line)
        else:
            raise AssertionError(f"{spec} was played though the machine refuses sandboxed bots")
        result = run_battle([spec, "sittingduck"], rounds=1, seed=1)
        name = next(n for n in result.crashes if n != "sittingduck")
        assert result.crashes[name] == 1 and result.crashes["sittingduck"] == 0     # disabled, the other played
    if tmp_path is not None:
        marker = tmp_path / "refused-bot-ran"
        bot = tmp_path / "refused_marked.py"
        bot.write_text(MARKED.format(marker=str(marker)))
        result = run_battle([f"{bot}:Marked", "sittingduck"], rounds=1, seed=1)
        assert result.crashes["marked"] == 1 and not marker.exists()             # never run weaker
    if trusted is not None:
        result = run_battle([trusted, "sittingduck"], rounds=1, seed=1, trusted=[trusted])
        assert result.crashes[bot_name(trusted)] == 0                               # in-process bots play
    return True


def played_in_jail(bots: list[str], **kw):
    """``run_battle(bots, **kw)`` and what the jail applied to its one sandboxed bot in that very
    battle (the ``applied`` list of its sandbox's report; [] where it never started)."""
    started = []
    controller_for = sandbox.controller_for

    def recording(*a, **k):
        c = controller_for(*a, **k)
        started.append(c)
        return c
    sandbox.controller_for = recording
    try:
        result = run_battle(bots, **kw)
    finally:
        sandbox.controller_for = controller_for
    assert len(started) == 1, started
    return result, list((started[0].jail or {}).get("applied", []))


def beside_twin(tmp_path: Path, cls: str, attack: str, twin: str, seed: int, limits=None):
    """The attacking bot and its benign twin, each a file plugin against SittingDuck (sandboxed),
    one round each: (attack's result, twin's result, what the jail applied in the twin's battle);
    None where the machine refuses sandboxed bots (both refused in one line, checked)."""
    for name, source in (("attack", attack), ("twin", twin)):
        (tmp_path / f"{name}.py").write_text(source)
    if check_refused(f"{tmp_path / 'attack.py'}:{cls}", f"{tmp_path / 'twin.py'}:{cls}", tmp_path=tmp_path):
        return None
    res = run_battle([f"{tmp_path / 'attack.py'}:{cls}", "sittingduck"], rounds=1, seed=seed, limits=limits)
    ref, applied = played_in_jail([f"{tmp_path / 'twin.py'}:{cls}", "sittingduck"], rounds=1, seed=seed, limits=limits)
    return res, ref, applied
