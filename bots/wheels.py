"""Bots from a wheel that is never installed into the tournament's environment.

``--bots wheel:PATH.whl`` (its one bot), ``wheel:PATH.whl:NAME`` (one of several) and
``wheel:DIR`` / ``wheel:DIR:NAME`` (a source tree with a ``pyproject.toml`` or ``setup.py``)
name the bots a package declares in the ``robozoo.bots`` entry-point group, as an installed plugin
package does, without installing it where the tournament runs:

* a wheel is installed into a folder of its own, ``<cache>/<hash>/site`` (``<cache>`` is
  ``$ROBOZOO_WHEEL_CACHE`` or ``runs/wheels``; the hash is the wheel file's sha256; the ``<hash>``
  folder is mode 0700), made once and reused, laid out as ``pip install --no-deps --target`` did
  (packages at its top, scripts in ``bin``). It is unpacked in this process by the PyPA
  ``installer`` library (about 20 ms, where a pip subprocess took 0.8 s): installing a wheel is only
  unpacking a zip, so none of its code runs, nothing of it is imported and nothing is added to this
  process's import path. Every member's path is checked here first (relative, no ``..``, no link,
  inside the folder wherever its scheme puts it; the installer checks again), the wheel's tags must
  fit this Python (as pip's), no bytecode is compiled and no ``.pth`` file is processed;
* a source tree is first copied (links kept as links, never followed) into
  ``<cache>/<hash>/src`` (the hash covers every file of the tree) and built into a wheel by
  ``pip wheel`` **inside a sandbox** (``robozoo.bots.sandbox.build_wheel``): its ``setup.py``
  and build backend are the bot's code, so they run in the jail like the bot itself (pip stays
  there: building is running code, unpacking the built wheel is not);
* the bot's folder is bound read-only into the bot's jail (``robozoo.bots.sandbox``), put first on
  the import path there, and the entry point is loaded there (``robozoo.bots.sandbox_runner``).
  Its ``.pth`` files never run: the folder is never a site folder, neither here nor in the jail.

The bot's identity (``fingerprint``, part of a tournament's id) is the wheel file's hash (a source
tree's: the hash of all its files). A wheel bot always runs sandboxed: ``--no-isolate`` does not
cover it, and ``--trusted`` plays it in-process only when named exactly (the same ``wheel:`` spec:
same file, same ``NAME``). Everything here reads files only; nothing of the wheel is imported.
"""
from __future__ import annotations

import os
import stat
import sys
from dataclasses import dataclass
from pathlib import Path

# configparser, hashlib, shutil, tempfile, zipfile, installer, packaging and importlib.metadata are
# imported where they are used: a sandboxed bot's runner imports this module at every start (SITE_PREFIX,
# site_bots), and they would cost it about 60 ms
TYPE_CHECKING = False          # (typing's costs an import)
if TYPE_CHECKING:
    from importlib import metadata

PREFIX = "wheel:"
SITE_PREFIX = "wheel-site:"      # the runner's spec inside the jail: wheel-site:FOLDER:NAME
CACHE_ENV = "ROBOZOO_WHEEL_CACHE"
GROUP = "robozoo.bots"
SOURCE_MARKERS = ("pyproject.toml", "setup.py")
COMPLETE = ".robozoo-complete"   # the mark of a folder made to the end
MAX_SOURCE_FILES = 5000          # a source tree larger than this is refused (a wheel bot, not a repo)


class WheelError(Exception):
    """A wheel bot that cannot be installed or named; the message is one line with the fix."""


@dataclass(frozen=True)
class Installed:
    site: Path                  # the bot's own folder (pip --target), read-only in its jail
    digest: str                 # sha256 of the wheel file (of every file of a source tree)
    bots: dict[str, str]        # its robozoo.bots entry points: name (lower case) -> "module:Class"


def is_wheel_spec(spec: object) -> bool:
    return isinstance(spec, str) and spec.strip().startswith(PREFIX)


def parse(spec: str) -> tuple[Path, str | None]:
    """(the wheel file or source folder, the bot's NAME or None) of ``wheel:PATH[:NAME]``."""
    body = spec.strip()[len(PREFIX):].strip()
    if not body:
        raise WheelError("give wheel:path/to/package.whl (or wheel:path/to/source-folder), "
                         "optionally :NAME for one of its bots")
    head, sep, tail = body.rpartition(":")
    if sep and tail and "/" not in tail and (head.endswith(".whl") or Path(head).expanduser().is_dir()):
        return Path(head).expanduser(), tail.strip().lower()
    return Path(body).expanduser(), None


def canonical(spec: str) -> str:
    """The spec with an absolute path (how workers and ``--trusted`` compare it)."""
    path, name = parse(spec)
    return f"{PREFIX}{path.resolve()}" + (f":{name}" if name else "")


def same(spec: str, other: str) -> bool:
    """Whether two wheel specs name the same bot exactly: the same file and the same NAME."""
    if not (is_wheel_spec(spec) and is_wheel_spec(other)):
        return False
    try:
        return canonical(spec) == canonical(other)
    except WheelError:
        return False


# -- reading, never running ------------------------------------------------------------------------
def _parse_entry_points(text: str) -> dict[str, str]:
    import configparser
    cp = configparser.ConfigParser(delimiters=("=",), interpolation=None)
    cp.optionxform = str
    try:
        cp.read_string(text)
    except configparser.Error:
        return {}
    if not cp.has_section(GROUP):
        return {}
    return {k.strip().lower(): v.strip() for k, v in cp.items(GROUP)}


def wheel_bots(path: Path) -> dict[str, str]:
    """The ``robozoo.bots`` entry points a wheel file declares, read from the zip ({} if none)."""
    import zipfile
    try:
        with zipfile.ZipFile(path) as z:
            names = [n for n in z.namelist() if n.count("/") == 1 and n.endswith(".dist-info/entry_points.txt")]
            if len(names) != 1:
                return {}
            return _parse_entry_points(z.read(names[0]).decode("utf-8", "replace"))
    except (OSError, zipfile.BadZipFile, KeyError):
        return {}


def site_bots(site: str | os.PathLike) -> dict[str, metadata.EntryPoint]:
    """The ``robozoo.bots`` entry points of the distributions in an installed folder (metadata
    files only: nothing is imported)."""
    from importlib import metadata
    out = {}
    for dist in metadata.distributions(path=[str(site)]):
        for ep in dist.entry_points:
            if ep.group == GROUP:
                out.setdefault(ep.name.lower(), ep)
    return out


def bot_name(spec: str) -> str:
    """The bot's robot name, found without installing anything: NAME, the wheel's one bot, or the
    file's (folder's) name."""
    try:
        path, name = parse(spec)
    except WheelError:
        return "wheel"
    if name:
        return name
    bots = wheel_bots(path) if path.suffix == ".whl" else source_bots(path)
    if len(bots) == 1:
        return next(iter(bots))
    return (path.name.split("-", 1)[0] if path.suffix == ".whl" else path.name).lower() or "wheel"


def source_bots(folder: Path) -> dict[str, str]:
    """The ``robozoo.bots`` entry points a source tree's ``pyproject.toml`` declares statically
    ({} if none, or where they are written by its ``setup.py``: that is code, and not run here)."""
    try:
        import tomllib
    except ImportError:            # (Python 3.10)
        return {}
    try:
        with open(folder / "pyproject.toml", "rb") as f:
            doc = tomllib.load(f)
    except (OSError, ValueError):
        return {}
    try:
        table = doc["project"]["entry-points"][GROUP]
    except (KeyError, TypeError):
        return {}
    return {str(k).lower(): str(v) for k, v in table.items()} if isinstance(table, dict) else {}


def _tree_files(folder: Path) -> list[Path]:
    """Every file and link of a source tree (links not followed), sorted; its VCS folder, caches and
    earlier build outputs (top-level ``build``/``dist``, ``*.egg-info``) left out."""
    out = []
    for root, dirs, files in os.walk(folder):
        links = [d for d in dirs if os.path.islink(os.path.join(root, d))]
        skip = {".git", "__pycache__", *links, *(("build", "dist") if Path(root) == folder else ())}
        dirs[:] = sorted(d for d in dirs if d not in skip and not d.endswith(".egg-info"))
        out += [Path(root, f) for f in sorted(files + links) if not f.endswith(".pyc")]
        if len(out) > MAX_SOURCE_FILES:
            raise WheelError(f"source folder '{folder}' has more than {MAX_SOURCE_FILES} files: "
                             f"build a wheel (pip wheel --no-deps) and give wheel:PATH.whl")
    return out


def _digest_tree(folder: Path) -> str:
    import hashlib
    h = hashlib.sha256()
    for p in _tree_files(folder):
        h.update(str(p.relative_to(folder)).encode() + b"\0")
        if p.is_symlink():
            h.update(b"link:" + os.readlink(p).encode())
        else:
            h.update(_digest_file(p).encode())
    return h.hexdigest()


def _digest_file(path: Path) -> str:
    import hashlib
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def fingerprint(spec: str) -> str:
    """The bot's identity: the wheel file's sha256 (a source tree's: of all its files), short."""
    try:
        path, _ = parse(spec)
        if path.is_dir():
            return _digest_tree(path)[:16]
        return _digest_file(path)[:16]
    except (OSError, WheelError):
        return "missing"


# -- installing, into the bot's own folder ------------------------------------------------------------
def cache_dir() -> Path:
    from robozoo.arena.settings import runs_dir
    base = os.environ.get(CACHE_ENV)
    return (Path(base).expanduser() if base else runs_dir("wheels")).absolute()


def _private_dir(path: Path) -> Path:
    """``path`` made (with its missing parents) mode 0700; an existing one is tightened to 0700."""
    path.mkdir(mode=0o700, parents=True, exist_ok=True)
    if stat.S_IMODE(path.stat().st_mode) != 0o700:
        path.chmod(0o700)
    return path


def _readable_by_the_jail(folder: Path) -> None:
    """Folders 0755 and files 0644 (0755 if executable): the jail's own uid reads them; the 0700
    folder above keeps every other user of the host out."""
    for root, dirs, files in os.walk(folder):
        os.chmod(root, 0o755)
        for f in files:
            p = os.path.join(root, f)
            if not os.path.islink(p):
                os.chmod(p, 0o755 if os.stat(p).st_mode & 0o100 else 0o644)


def _last_line(text: str) -> str:
    """The last line of a tool's output, control characters made ``?`` (it may name the bot's files)."""
    lines = [ln.strip() for ln in text.splitlines() if ln.strip()]
    return "".join(c if c.isprintable() else "?" for c in lines[-1])[:300] if lines else "no output"


def _schemes(target: Path) -> dict[str, str]:
    """Where each part of a wheel goes, all inside ``target`` (as pip's ``--target`` put them): the
    packages and ``NAME.data/data`` in it, scripts in ``bin``, headers in ``include``."""
    return {"purelib": str(target), "platlib": str(target), "data": str(target),
            "scripts": str(target / "bin"), "headers": str(target / "include")}


def _checked_members(z, wheel: Path, target: Path) -> None:
    """Every member of the wheel's zip, checked here before anything is written: a relative POSIX
    path with no ``..``, no empty or ``.`` part, no backslash or NUL, not a link, that lands inside
    ``target`` where its scheme puts it (``NAME.data/<scheme>/...``: ``_schemes``; the rest in
    ``target``)."""
    schemes = _schemes(target)
    for info in z.infolist():
        name = info.filename
        parts = name.rstrip("/").split("/")
        why = ("an absolute path" if name.startswith("/") else
               "a backslash or NUL" if "\\" in name or "\0" in name else
               "a '..', '.' or empty part" if any(p in ("", ".", "..") for p in parts) else
               "a link" if stat.S_ISLNK(info.external_attr >> 16) else None)
        if why is None:
            base, rest = str(target), parts
            if len(parts) > 2 and parts[0].endswith(".data") and parts[1] in schemes:
                base, rest = schemes[parts[1]], parts[2:]
            path = os.path.normpath(os.path.join(base, *rest))
            if os.path.commonpath([path, str(target)]) != str(target) or path == str(target):
                why = "a path outside its folder"
        if why:
            raise WheelError(f"refusing to install '{wheel}': its file {_last_line(name)!r} has {why}")


def _unpack_wheel(wheel: Path, target: Path) -> None:
    """Install the wheel's files into ``target`` in this process, with the PyPA ``installer``
    library: it only unpacks the zip (no code of the wheel runs, nothing is imported, no bytecode
    is compiled, no ``.pth`` file is processed), after every member's path is checked here
    (``_checked_members``) and the wheel's tags are checked against this Python's, as pip did."""
    import zipfile

    from installer import install as unpack
    from installer.destinations import SchemeDictionaryDestination
    from installer.sources import WheelFile
    from packaging.tags import sys_tags
    from packaging.utils import InvalidWheelFilename, parse_wheel_filename
    try:
        tags = parse_wheel_filename(wheel.name)[3]
    except InvalidWheelFilename as exc:
        raise WheelError(f"'{wheel}' is not a wheel's file name: {exc}") from None
    if not tags & set(sys_tags()):
        raise WheelError(f"'{wheel}' is not a supported wheel on this platform "
                         f"(tags {', '.join(sorted(map(str, tags)))})")
    target.mkdir(mode=0o700)
    try:
        with zipfile.ZipFile(wheel) as z:
            _checked_members(z, wheel, target)
            dest = SchemeDictionaryDestination(_schemes(target), interpreter=sys.executable, script_kind="posix")
            unpack(WheelFile(z), dest, {"INSTALLER": b"robozoo\n"})
    except WheelError:
        raise
    except (OSError, zipfile.BadZipFile) as exc:
        raise WheelError(f"cannot install '{wheel}': {_last_line(str(exc))}") from None
    except Exception as exc:       # the installer's own refusals (a bad RECORD, WHEEL or .data folder)
        raise WheelError(f"cannot install '{wheel}': {_last_line(f'{type(exc).__name__}: {exc}')}") from None


def _move_into_place(made: Path, final: Path) -> None:
    """Rename a finished folder into place; where another process got there first with a complete
    one, keep it (a broken one, from a process killed midway, is replaced)."""
    import shutil
    try:
        os.rename(made, final)
    except OSError:
        if not (final / COMPLETE).is_file():
            shutil.rmtree(final, ignore_errors=True)
            os.rename(made, final)


def _made_once(home: Path, name: str, make) -> Path:
    """``home/name``, made once: ``make(folder)`` fills a temporary folder, made readable by the
    jail, marked complete and renamed into place (so two workers making it at once leave one
    complete copy); an earlier complete one is reused."""
    import shutil
    import tempfile
    final = home / name
    if (final / COMPLETE).is_file():
        return final
    tmp = Path(tempfile.mkdtemp(prefix=f".{name}-", dir=home))
    try:
        made = tmp / name
        make(made)
        _readable_by_the_jail(made)
        (made / COMPLETE).write_text("")
        _move_into_place(made, final)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    return final


def _install_once(home: Path, wheel: Path) -> Path:
    """``home/site``: the wheel installed there, made once."""
    return _made_once(home, "site", lambda made: _unpack_wheel(wheel, made))


def _copy_source(folder: Path, home: Path) -> Path:
    """A copy of a source tree the jail may read (links kept as links: never followed here)."""
    import shutil

    def copy(made: Path) -> None:
        for p in _tree_files(folder):
            dest = made / p.relative_to(folder)
            dest.parent.mkdir(parents=True, exist_ok=True)
            if p.is_symlink():
                os.symlink(os.readlink(p), dest)
            elif p.is_file():
                shutil.copyfile(p, dest)
        made.mkdir(exist_ok=True)
    return _made_once(home, "src", copy)


def _built_wheel(folder: Path, home: Path, limits=None) -> Path:
    """The wheel of a source tree, built once in a sandbox (its build code is the bot's code)."""
    dist = home / "dist"
    found = sorted(dist.glob("*.whl")) if (dist / COMPLETE).is_file() else []
    if found:
        return found[0]
    if not any((folder / m).is_file() for m in SOURCE_MARKERS):
        raise WheelError(f"'{folder}' is neither a wheel (.whl) nor a source folder with a "
                         f"pyproject.toml or setup.py")
    src = _copy_source(folder, home)
    from robozoo.bots import sandbox

    def build(made: Path) -> None:
        try:
            name, data = sandbox.build_wheel(src, limits)
        except sandbox.SandboxError as exc:
            raise WheelError(f"cannot build a wheel of '{folder}' in its sandbox: {exc}") from None
        made.mkdir()
        (made / name).write_bytes(data)
    return sorted(_made_once(home, "dist", build).glob("*.whl"))[0]


def install(spec: str, limits=None) -> Installed:
    """The bot's own folder for a ``wheel:`` spec, installed on first use (see the module docstring)."""
    path = parse(spec)[0].absolute()
    if not path.exists():
        raise WheelError(f"wheel '{path}' does not exist: give wheel:path/to/package.whl or wheel:path/to/source-folder")
    try:
        if path.is_dir():
            digest = _digest_tree(path)
            home = _private_dir(_private_dir(cache_dir()) / digest[:32])
            wheel = _built_wheel(path, home, limits)
        else:
            if path.suffix != ".whl":
                raise WheelError(f"'{path}' is not a wheel (a .whl file) nor a source folder")
            digest = _digest_file(path)
            home = _private_dir(_private_dir(cache_dir()) / digest[:32])
            wheel = path
        site = _install_once(home, wheel)
    except OSError as exc:
        raise WheelError(f"cannot install the wheel bot '{path}' ({exc.strerror or exc}: "
                         f"{exc.filename or cache_dir()})") from None
    bots = {name: ep.value for name, ep in site_bots(site).items()}
    return Installed(site, digest, bots)


def choose(spec: str, inst: Installed) -> str:
    """The bot a spec names among the wheel's (one line listing them when it is unclear)."""
    path, name = parse(spec)
    listed = ", ".join(sorted(inst.bots)) or "none"
    if not inst.bots:
        raise WheelError(f"wheel '{path}' declares no bots: add a [project.entry-points.\"{GROUP}\"] table")
    if name is None:
        if len(inst.bots) > 1:
            raise WheelError(f"wheel '{path}' has {len(inst.bots)} bots ({listed}): give wheel:{path}:NAME")
        return next(iter(inst.bots))
    if name not in inst.bots:
        raise WheelError(f"wheel '{path}' has no bot '{name}'; its bots: {listed}")
    return name


def prepare(spec: str, limits=None) -> tuple[Installed, str]:
    """(the installed folder, the chosen bot's name) of a ``wheel:`` spec; WheelError otherwise."""
    inst = install(spec, limits)
    return inst, choose(spec, inst)
