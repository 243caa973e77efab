"""The core install (no extras) runs a tournament: torch, matplotlib and ray are only in extras.

The check runs in a fresh interpreter where importing torch, matplotlib or ray fails, as it
would without ``[dqn]``, ``[plots]`` and ``[ray]``.
"""
import subprocess
import sys
import tomllib
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

BLOCK = """
import sys, importlib.abc
class Block(importlib.abc.MetaPathFinder):
    def find_spec(self, name, path=None, target=None):
        if name.split('.')[0] in ('torch', 'matplotlib', 'ray'):
            raise ImportError(f'No module named {name!r} (blocked: not in the core install)')
        return None
sys.meta_path.insert(0, Block())
"""


def test_extras_hold_the_heavy_packages():
    meta = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    core = " ".join(meta["dependencies"])
    for heavy in ("torch", "matplotlib", "ray"):
        assert heavy not in core
    extras = meta["optional-dependencies"]
    assert any(d.startswith("torch") for d in extras["dqn"])
    assert any(d.startswith("matplotlib") for d in extras["plots"])
    assert any(d.startswith("ray") for d in extras["ray"])
    assert any(d.startswith("stable-baselines3") for d in extras["rl"])      # the RL recipes and examples
    assert any(d.startswith("pygame") for d in extras["human"])              # render_mode="human"
    for heavy in ("stable-baselines3", "pygame"):
        assert heavy not in core
    assert any(d.startswith("robozoo[") and all(x in d for x in ("dqn", "plots", "rl", "human"))
               for d in extras["dev"])


def test_a_tournament_runs_without_the_extras(tmp_path):
    code = BLOCK + f"""
from robozoo.tournament.cli import main
rc = main(["run", "--bots", "corners,walls", "--rounds", "1", "--workers", "1", "--quiet",
           "--db", {str(tmp_path / 't.sqlite')!r}, "--out", {str(tmp_path / 'tables')!r}])
assert rc == 0, rc
assert 'torch' not in sys.modules and 'matplotlib' not in sys.modules
print("ok")
"""
    proc = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0 and "ok" in proc.stdout, proc.stderr[-2000:]
    assert (tmp_path / "tables").is_dir()


def test_default_outputs_go_to_runs_not_the_source_tree(tmp_path):
    code = """
from robozoo.tournament.cli import main
assert main(["run", "--bots", "corners,walls", "--rounds", "1", "--workers", "1", "--quiet"]) == 0
"""
    proc = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr[-2000:]
    assert (tmp_path / "runs" / "tournaments.sqlite").is_file()
    assert list((tmp_path / "runs" / "tables").glob("*.md"))
    assert not (tmp_path / "leaderboards").exists()
    other = tmp_path / "elsewhere"
    proc = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, capture_output=True, text=True, timeout=300,
                          env={**__import__("os").environ, "ROBOZOO_RUNS": str(other)})
    assert proc.returncode == 0, proc.stderr[-2000:]
    assert (other / "tournaments.sqlite").is_file()
