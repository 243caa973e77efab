"""``--bots wheel:PATH.whl`` (issue 26, item 6): a wheel's bots installed into a folder of their
own and played only inside their jail, never in the tournament's environment or process.

The example plugin is built into a wheel and plays a tournament; its module is never imported by
the tournament's process, a ``.pth`` file in its wheel never runs there, and the venv's
site-packages is unchanged. A hostile wheel (a ``.pth`` file and a module that patch the
tournament's storage at import) plays the tournament of its benign twin exactly. A source folder
is built into its wheel inside a sandbox (its ``setup.py`` writes nothing on the host). Where this
machine refuses sandboxed bots (no cgroup: not root), each is refused in one line, and nothing of it
runs here either.
"""
import base64
import hashlib
import json
import os
import site
import sqlite3
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

from robozoo.bots import sandbox, wheels
from robozoo.bots.battle import sandboxed
from robozoo.bots.registry import fingerprint
from robozoo.tournament.cli import main

ROOT = Path(__file__).resolve().parent.parent
EXAMPLE = ROOT / "examples" / "robozoo-example-plugin"
REFUSED = sandbox.unavailable()       # None where the jail can be had (root, or a delegated cgroup)

TWIN = '''from robozoo.bots import Robot


class Twin(Robot):
    """The benign twin: circles, sweeps its gun and fires on sight."""

    def run(self):
        while True:
            yield from self.ahead(120)
            yield from self.turn_gun_right(180)
            yield from self.turn_right(60)

    def on_scanned_robot(self, e):
        yield from self.fire(1.5)
'''

HOSTILE_BOTS = ROOT / "tests" / "hostile_bots"
ATTACKS = HOSTILE_BOTS / "attacks.py"          # its Twin: the benign twin of StorePatch
STORE_PATCH = HOSTILE_BOTS / "store_patch.py"  # StorePatch: patches the tournament's Store.save at import


def _record_line(name: str, data: bytes) -> str:
    digest = base64.urlsafe_b64encode(hashlib.sha256(data).digest()).rstrip(b"=").decode()
    return f"{name},sha256={digest},{len(data)}"


def make_wheel(folder: Path, dist: str, files: dict[str, str], bots: dict[str, str]) -> Path:
    """A pure-Python wheel written by hand: ``files`` (path in the wheel -> text) and its
    ``robozoo.bots`` entry points (name -> "module:Class")."""
    info = f"{dist}-1.0.dist-info"
    files = dict(files)
    files[f"{info}/METADATA"] = f"Metadata-Version: 2.1\nName: {dist}\nVersion: 1.0\n"
    files[f"{info}/WHEEL"] = "Wheel-Version: 1.0\nGenerator: test\nRoot-Is-Purelib: true\nTag: py3-none-any\n"
    files[f"{info}/entry_points.txt"] = "[robozoo.bots]\n" + "".join(f"{k} = {v}\n" for k, v in bots.items())
    record = [_record_line(n, t.encode()) for n, t in files.items()] + [f"{info}/RECORD,,"]
    path = folder / f"{dist}-1.0-py3-none-any.whl"
    with zipfile.ZipFile(path, "w") as z:
        for name, text in files.items():
            z.writestr(name, text)
        z.writestr(f"{info}/RECORD", "\n".join(record) + "\n")
    return path


def add_to_wheel(whl: Path, name: str, text: str) -> None:
    """Add a file to a built wheel, listed in its RECORD (as a packaged file would be)."""
    with zipfile.ZipFile(whl) as z:
        entries = {n: z.read(n) for n in z.namelist()}
    record = next(n for n in entries if n.endswith(".dist-info/RECORD"))
    entries[name] = text.encode()
    entries[record] = entries[record].rstrip(b"\n") + b"\n" + _record_line(name, text.encode()).encode() + b"\n"
    with zipfile.ZipFile(whl, "w") as z:
        for n, data in entries.items():
            z.writestr(n, data)


def site_packages() -> dict[str, float]:
    """The venv's site-packages: every entry and its modification time."""
    out = {}
    for d in site.getsitepackages():
        for p in Path(d).iterdir():
            out[str(p)] = p.stat().st_mtime
    return out


@pytest.fixture(scope="module")
def cache(tmp_path_factory):
    """One wheel cache for the module (each bot has its own folder in it, by its hash): the
    environment stays the same from test to test, so the tournaments take the idle worker the
    last one left (``runner.warm_workers``) instead of starting one each (about 0.5 s)."""
    d = tmp_path_factory.mktemp("wheels") / "wheel-cache"
    with pytest.MonkeyPatch.context() as mp:
        mp.setenv(wheels.CACHE_ENV, str(d))
        yield d


def tournament(capsys, tmp_path, bots, *extra, name="t"):
    js = tmp_path / f"{name}.json"
    rc = main(["run", "--bots", bots, "--rounds", "1", "--workers", "1", "--db", str(tmp_path / f"{name}.sqlite"),
               "--json", str(js), "--out", "", "--quiet", *map(str, extra)])
    _, err = capsys.readouterr()
    return rc, (json.loads(js.read_text()) if rc == 0 else None), err


def assert_refused(rc, err, spec):
    """Where the jail cannot be had: the wheel bot is refused in one line, and nothing else is said."""
    lines = [ln for ln in err.splitlines() if ln.strip()]
    assert rc == 2 and lines[0].startswith(f"cannot play bot '{spec}': refusing to run a sandboxed bot"), err
    assert "cgroup" in lines[0] and len(lines) == 2 and "Traceback" not in err


@pytest.fixture(scope="module")
def example_wheel(tmp_path_factory):
    """The example plugin, built into a wheel with pip (as its README says), plus a .pth file that
    would leave a marker wherever it ran."""
    tmp = tmp_path_factory.mktemp("example")
    src = tmp / "src"
    subprocess.run(["cp", "-r", str(EXAMPLE), str(src)], check=True)
    r = subprocess.run([sys.executable, "-m", "pip", "wheel", "--quiet", "--no-deps", "--no-build-isolation",
                        "--no-index", "-w", str(tmp / "dist"), str(src)], capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    whl = next((tmp / "dist").glob("*.whl"))
    marker = tmp / "pth-ran"
    add_to_wheel(whl, "zz_robozoo_example_hook.pth", f"import os; open({str(marker)!r}, 'w').write('ran')\n")
    return whl, marker


def test_a_wheel_bot_plays_in_its_jail_and_never_in_the_tournament_process(capsys, tmp_path, cache, example_wheel):
    whl, marker = example_wheel
    before = site_packages()
    spec = f"wheel:{whl}"
    rc, doc, err = tournament(capsys, tmp_path, f"{spec},walls")
    assert "robozoo_example" not in sys.modules and "robozoo_example.wobbler" not in sys.modules
    assert not marker.exists()                                      # its .pth never ran here
    assert site_packages() == before                                # nothing installed into the venv
    if REFUSED:
        assert_refused(rc, err, spec)
        return
    assert rc == 0, err
    assert doc["battles_played"] == 1 and doc["failed_battles"] == []
    assert {b["name"] for b in doc["bots"]} == {"wobbler", "walls"}
    wobbler = next(b for b in doc["bots"] if b["name"] == "wobbler")
    assert wobbler["crashes"] == 0
    # its own folder: keyed by the wheel's hash, private, holding the installed package
    digest = hashlib.sha256(whl.read_bytes()).hexdigest()
    home = cache / digest[:32]
    assert oct(home.stat().st_mode & 0o777) == "0o700"
    assert (home / "site" / "robozoo_example" / "wobbler.py").is_file()
    assert fingerprint(spec) == digest[:16]
    # the same bot, trusted by its exact spec, plays the same battle in-process (in a fresh process)
    code = (f"import robozoo; w = {spec!r}\n"
            "a = robozoo.run_battle([w, 'walls'], rounds=2, seed=3, trusted=[w]).as_dict()\n"
            "b = robozoo.run_battle([w, 'walls'], rounds=2, seed=3).as_dict()\n"
            "print(a == b, a['rounds'][0]['scores']['wobbler']['total'] >= 0)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120,
                         env={**os.environ, wheels.CACHE_ENV: str(cache)}, cwd=tmp_path)
    assert out.stdout.split() == ["True", "True"], out.stderr[-2000:]


def test_a_hostile_wheel_changes_nothing_but_its_own_result(capsys, tmp_path, cache):
    """The twin wheel's tournament, then the hostile wheel's under the same bot name (so every
    battle has the same seed): a .pth file and a module that patch the Store at import
    (``hostile_bots/store_patch.py``, its twin ``attacks.Twin``); the whole leaderboard must be the
    twin's, and no marker of the .pth appears."""
    marker = tmp_path / "pth-ran"
    benign = make_wheel(tmp_path, "zoo_twin", {"zoo_twin_bot.py": ATTACKS.read_text()}, {"twin": "zoo_twin_bot:Twin"})
    (tmp_path / "evil").mkdir()
    patch = STORE_PATCH.read_text()
    hostile = make_wheel(tmp_path / "evil", "zoo_evil", {
        "zoo_evil_bot.py": patch,
        "zoo_evil_hook.py": f"open({str(marker)!r}, 'w').write('ran')\n" + patch,
        "zoo_evil.pth": "import zoo_evil_hook\n"}, {"twin": "zoo_evil_bot:StorePatch"})
    rc, twin, err = tournament(capsys, tmp_path, f"wheel:{benign},walls", name="twin")
    if REFUSED:
        assert_refused(rc, err, f"wheel:{benign}")
        rc, _, err = tournament(capsys, tmp_path, f"wheel:{hostile},walls", name="evil")
        assert_refused(rc, err, f"wheel:{hostile}")
    else:
        assert rc == 0, err
        rc, doc, err = tournament(capsys, tmp_path, f"wheel:{hostile},walls", name="evil")
        assert rc == 0, err
        assert doc["tournament"] != twin["tournament"]              # other code, other id
        assert doc["battles_played"] == 1 and doc["failed_battles"] == []
        strip = lambda d: sorted(({k: v for k, v in b.items() if k not in ("rank", "rating", "rating_rd", "ci95")}  # noqa: E731
                                  for b in d["bots"]), key=lambda b: b["name"])
        assert strip(doc) == strip(twin) and doc["pairings"] == twin["pairings"]
        db = sqlite3.connect(tmp_path / "evil.sqlite")                # the stored rows were not rewritten
        assert db.execute("SELECT SUM(survival) FROM round_scores").fetchone()[0] > 0
        db.close()
    assert not marker.exists()
    assert not {"zoo_evil_bot", "zoo_evil_hook", "zoo_twin_bot"} & set(sys.modules)
    import robozoo.tournament.storage as storage
    assert storage.Store.save.__module__ == "robozoo.tournament.storage"


def test_a_wheel_of_several_bots_needs_a_name(capsys, tmp_path, cache):
    whl = make_wheel(tmp_path, "zoo_pair", {"zoo_pair_bots.py": TWIN + "\n\nclass Other(Twin):\n    pass\n"},
                     {"alpha": "zoo_pair_bots:Twin", "beta": "zoo_pair_bots:Other"})
    rc, _, err = tournament(capsys, tmp_path, f"wheel:{whl},walls")
    lines = [ln for ln in err.splitlines() if ln.strip()]
    assert rc == 2 and "has 2 bots (alpha, beta)" in lines[0] and f"wheel:{whl}:NAME" in lines[0], err
    rc, _, err = tournament(capsys, tmp_path, f"wheel:{whl}:gamma,walls")
    assert rc == 2 and "has no bot 'gamma'; its bots: alpha, beta" in err
    spec = f"wheel:{whl}:beta"
    rc, doc, err = tournament(capsys, tmp_path, f"{spec},walls")
    if REFUSED:
        assert_refused(rc, err, spec)
    else:
        assert rc == 0, err
        assert {b["name"] for b in doc["bots"]} == {"beta", "walls"} and doc["battles_played"] == 1


def test_trust_takes_the_exact_wheel_spec_only(tmp_path):
    whl = make_wheel(tmp_path, "zoo_one", {"zoo_one_bot.py": TWIN}, {"one": "zoo_one_bot:Twin"})
    spec = f"wheel:{whl}"
    assert sandboxed(spec)
    assert sandboxed(spec, isolate=False)                            # --no-isolate does not cover it
    for other in ("one", "zoo_one", "Twin", f"{whl}", f"wheel:{whl}:one", f"wheel:{tmp_path}/x.whl"):
        assert sandboxed(spec, trusted=[other]), other
    assert not sandboxed(spec, trusted=[spec])
    assert not sandboxed(spec, trusted=[f"wheel:{tmp_path}/./{whl.name}"])     # the same file, spelt otherwise
    assert not sandboxed(f"wheel:{whl}:one", trusted=[f"wheel:{whl}:ONE"])
    # its identity is the wheel file's hash: a changed data file is another bot
    first = fingerprint(spec)
    assert first == hashlib.sha256(whl.read_bytes()).hexdigest()[:16]
    add_to_wheel(whl, "zoo_one_bot.dat", "weights v2")
    assert fingerprint(spec) != first


def test_a_source_folder_is_built_in_its_sandbox(capsys, tmp_path, cache):
    """wheel:DIR builds the wheel with pip inside a jail: the setup.py's attempt to write on the
    host lands nowhere here, and the built bot plays (its twin: the same folder's bot)."""
    src = tmp_path / "pkg"
    src.mkdir()
    marker = tmp_path / "setup-ran"
    (src / "zoo_built_bot.py").write_text(TWIN)
    (src / "setup.py").write_text(
        "from setuptools import setup\n"
        f"try:\n    open({str(marker)!r}, 'w').write('ran')\nexcept OSError:\n    pass\n"
        "setup(name='zoo-built', version='1.0', py_modules=['zoo_built_bot'],\n"
        "      entry_points={'robozoo.bots': ['built = zoo_built_bot:Twin']})\n")
    spec = f"wheel:{src}"
    rc, doc, err = tournament(capsys, tmp_path, f"{spec},walls")
    assert not marker.exists()                                       # the build ran in the jail, if at all
    assert not (src / "build").exists() and not list(src.glob("*.egg-info"))   # the folder is untouched
    if REFUSED:
        lines = [ln for ln in err.splitlines() if ln.strip()]
        assert rc == 2 and "refusing to run a sandboxed bot" in lines[0] and len(lines) == 2, err
        return
    assert rc == 0, err
    assert {b["name"] for b in doc["bots"]} == {"built", "walls"} and doc["battles_played"] == 1
    assert next(b for b in doc["bots"] if b["name"] == "built")["crashes"] == 0
    assert list((cache).glob("*/dist/zoo_built-1.0-*.whl"))


@pytest.mark.parametrize("bad", ["../escaped.py", "/tmp/escaped.py", "zoo_path-1.0.data/scripts/../../../escaped.py",
                                 "pkg/./x.py", "pkg\\..\\..\\escaped.py"])
def test_a_wheel_whose_files_would_leave_its_folder_is_refused(tmp_path, cache, bad):
    """Each member's path is checked before anything is unpacked: one that would land outside the
    bot's folder is refused in one line and nothing is written; its twin (the same wheel without
    that member, a script in its .data folder instead) installs, the script inside the folder."""
    twin = make_wheel(tmp_path, "zoo_path", {"zoo_path_bot.py": TWIN, "zoo_path-1.0.data/scripts/tool": "#!python\n"},
                      {"path": "zoo_path_bot:Twin"})
    inst = wheels.install(f"wheel:{twin}")
    assert (inst.site / "zoo_path_bot.py").is_file() and (inst.site / "bin" / "tool").is_file()
    assert inst.bots == {"path": "zoo_path_bot:Twin"}
    (tmp_path / "evil").mkdir()
    evil = make_wheel(tmp_path / "evil", "zoo_path", {"zoo_path_bot.py": TWIN, bad: "print('escaped')\n"},
                      {"path": "zoo_path_bot:Twin"})
    with pytest.raises(wheels.WheelError) as err:
        wheels.install(f"wheel:{evil}")
    assert "\n" not in str(err.value) and str(err.value).startswith(f"refusing to install '{evil}'"), err.value
    home = cache / hashlib.sha256(evil.read_bytes()).hexdigest()[:32]
    assert not (home / "site").exists() and not [p for p in home.iterdir()]     # nothing left, nothing moved in
    assert not list(tmp_path.rglob("escaped.py")) and not Path("/tmp/escaped.py").exists()
