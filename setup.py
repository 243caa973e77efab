"""The build: the robozoo import package mapped onto the repository's rooms, and the native core.

Packages. The repository keeps ``arena/``, ``bots/``, ``agents/`` and ``tournament/`` at its top
level; they install as ``robozoo.arena``, ``robozoo.bots``, ``robozoo.agents`` and
``robozoo.tournament`` beside ``robozoo/__init__.py``, and nothing else lands at the top of
site-packages. (Everything else about the distribution is in ``pyproject.toml``.)

The native core. The tick's modules, ``arena/rules.py``, ``arena/geometry.py`` and
``arena/engine.py``, are the one source of the rules. Cython compiles those very files, typed by
the ``.pxd`` beside each, into ``robozoo.arena._native``: the build copies them into
``build/native/`` and points their imports of each other at the compiled package, nothing more.
The Python modules stay the reference (``ROBOZOO_ENGINE=python``), and ``tests/test_native.py``
proves the two bit-identical. Compiled without fast-math and without FMA contraction, so every
double is the one Python computes. ``ROBOZOO_BUILD_NATIVE=0``, or no Cython, skips the core: robozoo
then runs the Python engine and says so in one line (``robozoo.arena.engines``). Building it needs
a C compiler.

Bytecode. An editable install leaves the modules in the checkout, where nothing byte-compiles
them (pip does so only for the files it copies), and where ``PYTHONDONTWRITEBYTECODE`` is set no
process ever writes their caches: then every process, every sandboxed bot's among them (its jail
is read-only), compiles each module it imports again. The editable build byte-compiles them once,
as a regular install does; a module edited later is compiled again by whatever imports it.
"""
import os
import re
import shutil
from pathlib import Path

from setuptools import find_packages, setup
from setuptools.command.build_py import build_py

ROOT = Path(__file__).resolve().parent
ROOMS = ("arena", "bots", "agents", "tournament")
def _compiled() -> tuple:
    """The arena modules compiled into robozoo.arena._native: ``robozoo.arena.engines.COMPILED``."""
    import ast
    tree = ast.parse((ROOT / "arena" / "engines.py").read_text())
    for node in tree.body:
        if isinstance(node, ast.Assign) and getattr(node.targets[0], "id", None) == "COMPILED":
            return tuple(ast.literal_eval(node.value))
    raise RuntimeError("arena/engines.py defines no COMPILED")


NATIVE = _compiled()
BUILD = Path("build") / "native"
# Exact IEEE doubles: no fast-math, no FMA contraction, and no vectorizing, because Debian's GCC 12.2
# SLP-vectorizes (double)(float)(c - 18) + 18 into c - 18 + 18, dropping the float rounding of
# Robocode's hit boxes (tests/test_native.py caught it; -fno-tree-vectorize keeps the rounding).
CFLAGS = ["-O2", "-ffp-contract=off", "-fno-fast-math", "-fexcess-precision=standard", "-fno-tree-vectorize"]

package_dir = {"robozoo": "robozoo"}
packages = ["robozoo"]
for room in ROOMS:
    package_dir[f"robozoo.{room}"] = room
    packages += [f"robozoo.{room}"] + [f"robozoo.{room}.{sub}" for sub in find_packages(room)]


def native_source(text: str) -> str:
    """A tick module's source with its imports of the other tick modules pointed at the compiled
    ones (``from robozoo.arena import rules`` -> ``from robozoo.arena._native import rules``)."""
    def split(m: re.Match) -> str:
        indent, kind, names = m.group(1), m.group(2), [n.strip() for n in m.group(3).split(",")]
        ours = [n for n in names if n.split(" as ")[0] in NATIVE]
        rest = [n for n in names if n not in ours]
        lines = [f"{indent}from robozoo.arena {kind} {', '.join(rest)}"] if rest else []
        if ours:
            lines.append(f"{indent}from robozoo.arena._native {kind} {', '.join(ours)}")
        return "\n".join(lines)
    text = re.sub(r"^(\s*)from robozoo\.arena (import|cimport) ([\w, ]+)$", split, text, flags=re.M)
    for name in NATIVE:
        text = re.sub(rf"^(\s*)from robozoo\.arena\.{name} (import|cimport) ",
                      rf"\1from robozoo.arena._native.{name} \2 ", text, flags=re.M)
    return text


def native_extensions():
    if os.environ.get("ROBOZOO_BUILD_NATIVE", "1") == "0":
        return []
    try:
        from Cython.Build import cythonize
        from setuptools import Extension
    except ImportError:
        print("robozoo: Cython is not installed, so the native core is not built (the Python engine runs)")
        return []
    out = ROOT / BUILD / "robozoo" / "arena" / "_native"
    out.mkdir(parents=True, exist_ok=True)
    (ROOT / "arena" / "_native").mkdir(exist_ok=True)   # where an editable install puts the built core
    for d in (ROOT / BUILD / "robozoo", ROOT / BUILD / "robozoo" / "arena", out):
        (d / "__init__.pxd").touch()
    for pxd in (ROOT / "arena").glob("*.pxd"):     # cimported as they are (libm.pxd: C's own functions)
        if pxd.stem not in NATIVE:
            shutil.copy(pxd, ROOT / BUILD / "robozoo" / "arena" / pxd.name)
    exts = []
    for name in NATIVE:
        for suffix in (".py", ".pxd"):
            src = ROOT / "arena" / f"{name}{suffix}"
            if src.exists():
                text = native_source(src.read_text())
                dst = out / f"{name}{suffix}"
                if not dst.exists() or dst.read_text() != text:
                    dst.write_text(text)
        exts.append(Extension(f"robozoo.arena._native.{name}", [str(BUILD / "robozoo" / "arena" / "_native" / f"{name}.py")],
                              extra_compile_args=CFLAGS))
    # the vector env's batched lanes: a C core (arena/native_lanes.h) behind a Cython face
    lanes = ROOT / BUILD / "robozoo" / "arena"
    for name in ("native_lanes.pyx", "native_lanes.h"):
        src, dst = ROOT / "arena" / name, lanes / name
        if not dst.exists() or dst.read_text() != src.read_text():
            shutil.copy(src, dst)
    exts.append(Extension("robozoo.arena.native_lanes", [str(BUILD / "robozoo" / "arena" / "native_lanes.pyx")],
                          include_dirs=[str(BUILD / "robozoo" / "arena")], extra_compile_args=CFLAGS + ["-fno-math-errno", "-fopenmp"],
                          extra_link_args=["-fopenmp"],
                          depends=[str(BUILD / "robozoo" / "arena" / "native_lanes.h")]))
    return cythonize(exts, include_path=[str(BUILD)], language_level=3, quiet=True,
                     compiler_directives={"binding": False, "embedsignature": False})


class BuildPy(build_py):
    """build_py, and in an editable install the checkout's modules byte-compiled where they are."""

    def run(self):
        super().run()
        if getattr(self, "editable_mode", False):
            import compileall
            for room in ("robozoo", *ROOMS):
                compileall.compile_dir(str(ROOT / room), quiet=1)


setup(packages=packages, package_dir=package_dir, ext_modules=native_extensions(), cmdclass={"build_py": BuildPy})
