"""The layers run one way: tools > tournament > agents > bots > arena (import-linter contract)."""
import shutil
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def test_import_contract_holds():
    exe = shutil.which("lint-imports") or str(Path(sys.executable).with_name("lint-imports"))
    out = subprocess.run([exe, "--no-cache"], cwd=ROOT, capture_output=True, text=True)
    assert out.returncode == 0, out.stdout + out.stderr
    assert "1 kept, 0 broken" in out.stdout


def test_the_arena_runs_without_the_bots_layer():
    code = ("import sys, arena, arena.battle, arena.pettingzoo_env; "
            "assert not any(m == 'bots' or m.startswith(('bots.', 'agents', 'tournament')) for m in sys.modules), "
            "sorted(m for m in sys.modules if m.startswith(('bots', 'agents', 'tournament')))")
    subprocess.run([sys.executable, "-c", code], cwd=ROOT, check=True)
