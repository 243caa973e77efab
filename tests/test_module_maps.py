"""Each package's docstring is its module map: it names every module and subpackage in it."""
import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
_SKIP = ("build", "tests", "examples", "runs")
PACKAGES = sorted(p.parent for top in ROOT.iterdir()       # the top level first: .venv is not walked
                  if top.is_dir() and not top.name.startswith(".") and top.name not in _SKIP
                  for p in top.glob("**/__init__.py")
                  if not any(part.startswith(".") or part in _SKIP for part in p.relative_to(ROOT).parts))


@pytest.mark.parametrize("package", PACKAGES, ids=lambda p: str(p.relative_to(ROOT)))
def test_the_package_docstring_names_all_its_modules(package):
    doc = ast.get_docstring(ast.parse((package / "__init__.py").read_text())) or ""
    modules = [p.stem for p in package.glob("*.py") if p.stem != "__init__"]
    modules += [p.name for p in package.iterdir() if (p / "__init__.py").exists()]
    missing = sorted(m for m in modules if not any(f in doc for f in (f"``{m}``", f"{m}.py", f".{m}", f"{m}/")))
    assert not missing, f"{package.relative_to(ROOT)}/__init__.py's docstring does not name: {', '.join(missing)}"
