"""The layers run one way: tools > tournament > agents > bots > arena (import-linter contract),
and the distribution installs one import package, ``robozoo``."""
import shutil
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
ROOMS = ("arena", "bots", "agents", "tournament")


def _installed_layout(dest: Path) -> Path:
    """The source tree as it installs (robozoo/arena, robozoo/bots, ... beside tools/): the
    repository maps its rooms onto robozoo.* with package directories, which grimp (the
    import-linter's graph) cannot follow, so it reads a copy laid out as site-packages is."""
    ignore = shutil.ignore_patterns("__pycache__", "*.so", "_native", "*.pt", "*.npz", "*.png", "*.gif")
    shutil.copytree(ROOT / "robozoo", dest / "robozoo", ignore=ignore)
    for room in ROOMS:
        shutil.copytree(ROOT / room, dest / "robozoo" / room, ignore=ignore)
    shutil.copytree(ROOT / "tools", dest / "tools", ignore=ignore)
    shutil.copy(ROOT / "pyproject.toml", dest / "pyproject.toml")
    return dest


def test_import_contract_holds(tmp_path):
    tree = _installed_layout(tmp_path / "tree")
    exe = shutil.which("lint-imports") or str(Path(sys.executable).with_name("lint-imports"))
    out = subprocess.run([exe, "--no-cache"], cwd=tree, capture_output=True, text=True)
    assert out.returncode == 0, out.stdout + out.stderr
    assert "1 kept, 0 broken" in out.stdout


def test_the_arena_runs_without_the_bots_layer():
    code = ("import sys, robozoo.arena, robozoo.arena.battle, robozoo.arena.pettingzoo_env; "
            "up = ('robozoo.bots', 'robozoo.agents', 'robozoo.tournament'); "
            "assert not any(m.startswith(up) for m in sys.modules), sorted(m for m in sys.modules if m.startswith(up))")
    subprocess.run([sys.executable, "-c", code], cwd=ROOT, check=True)


def test_one_import_package_and_no_top_level_rooms(monkeypatch):
    """setup.py maps every package under robozoo, and no code imports a room by its bare name."""
    import re
    import runpy
    import setuptools
    monkeypatch.setenv("ROBOZOO_BUILD_NATIVE", "0")
    seen = {}
    real_setup = setuptools.setup
    setuptools.setup = lambda **kw: seen.update(kw)
    try:
        runpy.run_path(str(ROOT / "setup.py"), run_name="robozoo_setup_probe",
                       init_globals={"__file__": str(ROOT / "setup.py")})
    finally:
        setuptools.setup = real_setup
    assert seen["packages"] and all(p == "robozoo" or p.startswith("robozoo.") for p in seen["packages"])
    assert {f"robozoo.{r}" for r in ROOMS} <= set(seen["packages"])
    bare = re.compile(r"^\s*(from|import) (arena|bots|agents|tournament)\b", re.M)
    offenders = [str(p.relative_to(ROOT)) for d in (*ROOMS, "robozoo", "tools", "tests", "examples")
                 for p in (ROOT / d).rglob("*.py") if bare.search(p.read_text())]
    assert not offenders, f"bare room imports (write robozoo.<room>): {offenders}"
