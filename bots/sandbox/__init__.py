"""Untrusted bots in their own process, behind the bot protocol (``robozoo.bots.protocol``).

``SandboxController`` is an ``robozoo.arena.controller.Controller``: the engine sees one more robot
controller, while the bot's code runs in a child process started through ``jail.py`` (namespaces,
a root built of only what the bot needs, its own uid, a private tmpfs, rlimits, seccomp: see there
and the README's "Isolation" section), inside a cgroup this process makes for it, owns and removes
(``cgroup.py``: memory, processes and CPU capped for the whole jail). The child holds no reference
to any engine or tournament object: it gets the robot's status and events as JSON and answers with
its intent, which the engine checks like every other input.

Where no cgroup can be had, or the jail cannot build every part of itself (``jail.REQUIRED``: as
root, or rootless in unprivileged user namespaces with a delegated cgroup), a sandboxed bot is
refused (``SandboxError``, one line; ``unavailable()`` says whether this machine refuses them),
never run in a weaker jail.

Whatever the child does (raise, hang, print garbage, flood, exit, get killed by a limit) costs
only its own robot: the controller marks it crashed (the robot is disabled), kills the process,
and the battle goes on. A bot whose own code raised is disabled for the round, as in-process; a
bot whose process is gone, hung or broke the protocol stays disabled for the rest of the battle.

Two kinds of sandboxed bots:

* ``plugin_command(spec)``: a file or entry-point plugin written against ``bots.Robot``, or a
  ``wheel:`` bot (``robozoo.bots.wheels``: its installed folder bound read-only into the jail),
  played by ``robozoo.bots.sandbox_runner`` (the ordinary ``BotDriver``) inside the sandbox;
* ``exec_command(spec)``: ``exec:PATH`` (``exec:path/to/bot.py`` or any executable), a program
  that speaks the protocol itself.
"""
from __future__ import annotations

import importlib.util
import json
import marshal
import os
import select
import signal
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Sequence

from robozoo.arena.commands import Intent
from robozoo.arena.events import Event, RoundEndedEvent
from robozoo.arena.status import RobotStatus
from robozoo.arena.settings import HANG_TIMEOUT_S
from robozoo.bots import protocol, wheels
from robozoo.bots.sandbox.cgroup import CgroupUnavailable, JailCgroup, sweep as sweep_cgroups

JAIL = Path(__file__).resolve().parent / "jail.py"
# ``python -I -S -c _RUN_CACHED SCRIPT ARGS...`` runs SCRIPT as ``python -I -S SCRIPT ARGS...`` does (as
# __main__, with sys.argv[0] the script), from its bytecode cached in __pycache__ (written on first
# use where it can be, checked against the source as for every import) instead of compiling it at
# every start: about 9 ms of each start for jail.py
_RUN_CACHED = """\
import sys
from importlib.machinery import SourceFileLoader
sys.argv.pop(0)
exec(SourceFileLoader("__main__", sys.argv[0]).get_code("__main__"),
     {"__name__": "__main__", "__file__": sys.argv[0], "__builtins__": __builtins__})
"""
EXEC_PREFIX = "exec:"
_IDLE = Intent()
SANDBOX_PREFIX = "robozoo-sandbox-"
# the import packages robozoo gives bots, bound read-only in the jail (in a checkout installed
# editable they are folders of the checkout: those folders are bound, never the checkout)
ROBOZOO_PACKAGES = ("robozoo", "robozoo.arena", "robozoo.bots", "robozoo.agents", "robozoo.tournament")
CPU_CHECK_EVERY_S = 0.1       # how often the jail's total CPU time is read while it plays
NO_CGROUP_FIX = ("run the tournament as root on Linux with the memory, pids and cpuacct cgroup "
                 "controllers mounted writable (cgroup v2, or v1 under /sys/fs/cgroup), or as a user given a "
                 "delegated cgroup, or trust the bot with --trusted to play it unsandboxed")
NO_JAIL_FIX = ("run the tournament as root, or as a user where unprivileged user namespaces are allowed "
               "(and libseccomp is installed), or trust the bot with --trusted to play it unsandboxed")


@dataclass(frozen=True)
class Limits:
    """What a sandboxed bot may use (see ``jail.py`` for how each is enforced)."""

    cpu_s: int = 900                  # CPU seconds for the whole battle, all its processes together
                                      # (the cgroup's total, read by the parent) and each (RLIMIT_CPU)
    cpus: float = 1.0                 # cores it may use at a time (the cgroup's CPU rate, where there)
    memory_mb: int = 2048             # memory of the whole jail (cgroup): its processes, shared memory,
                                      # tmpfs files and the kernel memory they cost, together
    address_space_mb: int = 2048      # address space of each process (RLIMIT_AS)
    file_mb: int = 16                 # size of any file it writes, its log included (RLIMIT_FSIZE)
    disk_mb: int = 64                 # its private /tmp (tmpfs size; root only)
    nofile: int = 64                  # open files (RLIMIT_NOFILE)
    nproc: int = 64                   # processes and threads of the jail (cgroup) and of its uid (root
                                      # only): enough for a Node or JVM runtime to start, few enough that
                                      # a fork bomb stops at 64
    start_timeout_s: float = 20.0     # time to import and answer the hello


DEFAULT_LIMITS = Limits()


class SandboxError(Exception):
    """The sandboxed bot could not be started; the message is one line."""


def _no_cgroup(exc: Exception) -> str:
    return (f"refusing to run a sandboxed bot without a cgroup to cap its memory, processes "
            f"and CPU: {exc}; {NO_CGROUP_FIX}")


def _no_jail(why: str) -> str:
    text = " ".join(str(why).split())[:300]
    return f"refusing to run a sandboxed bot without its full jail: {text}; {NO_JAIL_FIX}"


_PROBE = "import os; os.write(1, b'{\"type\": \"hello\", \"protocol\": 1, \"name\": \"probe\"}\\n')"


def unavailable() -> str | None:
    """Why this machine refuses every sandboxed bot (the one line each refusal gives), or None where
    the full jail can be had: starts one sandbox (a program that only says hello) and closes it."""
    c = SandboxController([sys.executable, "-I", "-S", "-c", _PROBE], "probe", None, 10.0,
                          Limits(start_timeout_s=10.0))
    try:
        return c.dead
    finally:
        c.close()


class _OverBudget(Exception):
    """The jail's processes together used more CPU than the battle allows; the message says how much."""


def is_exec_spec(spec: str) -> bool:
    return isinstance(spec, str) and spec.startswith(EXEC_PREFIX)


def exec_path(spec: str) -> Path:
    return Path(spec[len(EXEC_PREFIX):].strip())


def _package_dirs() -> list[str]:
    """The folders of robozoo's import packages (``ROBOZOO_PACKAGES``)."""
    out = []
    for name in ROBOZOO_PACKAGES:
        spec = importlib.util.find_spec(name)
        if spec is not None and spec.submodule_search_locations:
            out += [os.path.abspath(p) for p in spec.submodule_search_locations]
    return out


def _package_map() -> dict[str, str]:
    """Each of robozoo's import packages -> its folder (the first of ``_package_dirs``'s for it):
    how the sandbox runner finds them without an editable install's finder."""
    out = {}
    for name in ROBOZOO_PACKAGES:
        spec = importlib.util.find_spec(name)
        if spec is not None and spec.submodule_search_locations:
            out[name] = os.path.abspath(list(spec.submodule_search_locations)[0])
    return out


def _checkout() -> str | None:
    """The source tree robozoo runs from (an editable install), or None when it is installed."""
    spec = importlib.util.find_spec("robozoo")
    if spec is None or not spec.submodule_search_locations:
        return None
    top = os.path.dirname(os.path.abspath(list(spec.submodule_search_locations)[0]))
    return top if any(os.path.exists(os.path.join(top, f)) for f in ("setup.py", "pyproject.toml")) else None


def _interpreter_paths() -> list[str]:
    """The Python installation; in a virtual environment also its pyvenv.cfg, its interpreter's
    folder and its site-packages."""
    out = [os.path.abspath(p) for p in (sys.base_prefix, sys.base_exec_prefix)]
    if sys.prefix != sys.base_prefix:
        import site
        out += [os.path.join(sys.prefix, "pyvenv.cfg"), os.path.dirname(os.path.abspath(sys.executable))]
        out += [os.path.abspath(p) for p in site.getsitepackages()]
    return out


def _is_inside(path: str, folder: str) -> bool:
    return path == folder or path.startswith(folder.rstrip(os.sep) + os.sep)


def _cwd() -> str | None:
    try:
        return os.getcwd()
    except OSError:          # (a folder deleted under this process)
        return None


def _installed_import_paths(checkout: str | None) -> list[str]:
    """The entries of the import path that hold installed code: site folders and PYTHONPATH's
    (plugins installed with ``pip --target``), never the checkout nor a folder holding it, the home
    or the current folder (a script's folder and pytest's test folders are left out too)."""
    wanted = {os.path.abspath(p) for p in os.environ.get("PYTHONPATH", "").split(os.pathsep) if p}
    out = []
    for p in sys.path:
        if not p or not os.path.exists(p):
            continue
        p = os.path.abspath(p)
        if p not in wanted and os.path.basename(p) not in ("site-packages", "dist-packages"):
            continue
        private = [d for d in (checkout, os.path.expanduser("~"), _cwd()) if d]
        if any(_is_inside(d, p) for d in private) or (checkout and _is_inside(p, checkout)):
            continue
        out.append(p)
    return out


def _runtime_paths() -> list[str]:
    """What the jail binds read-only for a bot: the interpreter, its installed packages, robozoo's
    package folders (``jail.py`` adds /usr, a minimal /etc and /dev)."""
    return sorted(set(_interpreter_paths() + _package_dirs() + _installed_import_paths(_checkout())))


def _base_env() -> dict[str, str]:
    return {"PATH": "/usr/local/bin:/usr/bin:/bin", "LANG": "C.UTF-8", "PYTHONHASHSEED": "0",
            "PYTHONDONTWRITEBYTECODE": "1", "PYTHONUNBUFFERED": "1", "OPENBLAS_NUM_THREADS": "1",
            "OMP_NUM_THREADS": "1", "MKL_NUM_THREADS": "1", "NUMEXPR_NUM_THREADS": "1"}


WHEEL_SITE = "site"          # where a wheel bot's installed folder is bound in its working folder


def plugin_command(spec: str, check: bool = False) -> tuple[list[str], dict[str, str]]:
    """(command, files to copy in) that play a ``bots.Robot`` plugin inside the sandbox (a folder
    in the files is bound read-only instead of copied: a ``wheel:`` bot's installed folder)."""
    copy_in: dict[str, str] = {}
    target = spec
    if wheels.is_wheel_spec(spec):
        try:
            inst, name = wheels.prepare(spec)
        except wheels.WheelError as exc:
            raise SandboxError(str(exc)) from None
        copy_in[WHEEL_SITE] = str(inst.site)
        target = f"{wheels.SITE_PREFIX}{{workdir}}/{WHEEL_SITE}:{name}"
    elif ":" in spec and spec.split(":", 1)[0].endswith(".py"):
        path, cls = spec.rsplit(":", 1)
        src = Path(path).resolve()
        copy_in[src.name] = str(src)
        target = f"{{workdir}}/{src.name}:{cls}"
    # -I: no user site, no PYTHON* variables, no cwd on the path; the parent's import path is
    # handed over explicitly (plugins installed with --target/PYTHONPATH are found as here). -S:
    # no site, whose .pth files would run an editable install's finder (importlib.metadata and
    # more, ~25 ms each start); _BOOT maps robozoo's packages onto their folders instead
    cmd = [sys.executable, "-I", "-S", "-c", _BOOT, json.dumps([[p for p in sys.path if p], _package_map()]), target]
    return cmd + (["--check"] if check else []), copy_in


# the runner's start: the parent's import path; robozoo's packages found where the parent has them
# (folders the jail binds: ``_package_dirs``), consulted after the path as an editable install's
# finder is; and what site does besides its .pth files (-S leaves it out): the builtins exit(),
# quit(), help(), copyright, credits, license, and sitecustomize
_BOOT = """\
import sys, json, site
from importlib.util import spec_from_file_location
sys.path[:], _packages = json.loads(sys.argv.pop(1))
class _RobozooPackages:
    @staticmethod
    def find_spec(name, path=None, target=None):
        folder = _packages.get(name)
        if folder is not None:
            return spec_from_file_location(name, folder + "/__init__.py", submodule_search_locations=[folder])
sys.meta_path.append(_RobozooPackages)
site.setquit(); site.setcopyright(); site.sethelper(); site.execsitecustomize()
from robozoo.bots.sandbox_runner import run
run(sys.argv[1:])
"""


def exec_command(spec: str) -> tuple[list[str], dict[str, str]]:
    """(command, files to copy in) for ``exec:PATH``: a program that speaks the protocol."""
    src = exec_path(spec).resolve()
    if not src.is_file():
        raise SandboxError(f"protocol bot '{src}' does not exist: give exec:path/to/program")
    if src.suffix == ".py":
        return [sys.executable, "-I", f"{{workdir}}/{src.name}"], {src.name: str(src)}
    return [f"{{workdir}}/{src.name}"], {src.name: str(src)}


class _Channel:
    """The protocol pipe to one child: lines out, lines in, each with a deadline."""

    def __init__(self, proc: subprocess.Popen, watch=lambda: None):
        self.proc = proc
        self.out_fd = proc.stdin.fileno()
        self.in_fd = proc.stdout.fileno()
        os.set_blocking(self.out_fd, False)
        os.set_blocking(self.in_fd, False)
        self.buf = bytearray()
        self.watch = watch          # called while waiting, at least every CPU_CHECK_EVERY_S (may raise)

    def send(self, data: bytes, deadline: float) -> None:
        view = memoryview(data)
        while view:
            try:
                n = os.write(self.out_fd, view)
                view = view[n:]
                continue
            except BlockingIOError:
                pass
            except (BrokenPipeError, OSError):
                raise protocol.ProtocolError("the bot's process closed its input (it exited)") from None
            left = deadline - time.monotonic()
            if left <= 0:
                raise TimeoutError
            select.select([], [self.out_fd], [], min(left, CPU_CHECK_EVERY_S))
            self.watch()

    def _fill(self, deadline: float) -> None:
        """Read what the bot has written, waiting for it up to the deadline."""
        while True:
            try:
                chunk = os.read(self.in_fd, 1 << 16)
            except BlockingIOError:       # nothing yet: wait for it, up to the deadline
                left = deadline - time.monotonic()
                if left <= 0:
                    raise TimeoutError from None
                select.select([self.in_fd], [], [], min(left, CPU_CHECK_EVERY_S))
                self.watch()
                continue
            except OSError:
                chunk = b""
            if not chunk:
                raise protocol.ProtocolError("the bot's process exited")
            self.buf += chunk
            return

    def receive(self, deadline: float) -> bytes:
        """The next line (JSON lines)."""
        while True:
            nl = self.buf.find(b"\n")
            if nl >= 0:
                line = bytes(self.buf[:nl])
                del self.buf[:nl + 1]
                return line
            if len(self.buf) > protocol.MAX_LINE:
                raise protocol.ProtocolError(f"a line over {protocol.MAX_LINE} bytes (output flood)")
            self._fill(deadline)

    def receive_exactly(self, n: int, deadline: float) -> bytes:
        """The next ``n`` bytes (the compact wire's answers)."""
        while len(self.buf) < n:
            self._fill(deadline)
        out = bytes(self.buf[:n])
        del self.buf[:n]
        return out


class SandboxController:
    """A robot controller whose bot runs in a sandboxed child process (see the module docstring).

    ``reply_timeout_s`` is how long the bot may take to answer one round start or tick; past it,
    the bot is treated as hung (disabled, process killed). ``name`` is the robot's name in the
    battle; the bot's own name and version come from its hello (``bot_name``, ``bot_version``).
    """

    def __init__(self, command: Sequence[str], name: str, copy_in: dict[str, str] | None = None,
                 reply_timeout_s: float = HANG_TIMEOUT_S, limits: Limits = DEFAULT_LIMITS,
                 expose: Sequence[str] = ()):
        self.name = name
        self.reply_timeout_s = reply_timeout_s
        self.limits = limits
        self.crashed = False
        self.error: str | None = None
        self.errors: list[str] = []           # one line per crash (robozoo.bots.console)
        self.dead: str | None = None          # why the process is gone for the rest of the battle
        self.advanced = False
        self.bot_name = name
        self.bot_version = ""
        self.jail: dict = {}
        self.hello: dict = {}
        self._status: RobotStatus | None = None
        self._last: Intent | None = None
        # named by the process that owns it, so its parent can sweep it if that process is SIGKILLed
        self._tmp = tempfile.TemporaryDirectory(prefix=f"{SANDBOX_PREFIX}{os.getpid()}-")
        self._log_path = Path(self._tmp.name) / "stderr.log"
        self.proc: subprocess.Popen | None = None
        self._chan: _Channel | None = None
        self._compact = False        # the compact wire (robozoo.bots.protocol), when the bot's hello asks for it
        self._cgroup: JailCgroup | None = None
        self._next_cpu_check = 0.0
        if not command:
            self._die("no program to start")
            return
        try:
            self._start(list(command), dict(copy_in or {}), list(expose))
        except SandboxError as exc:
            self._die(str(exc))

    # -- process ----------------------------------------------------------------------------------
    def _make_cgroup(self) -> dict:
        """The sandbox's cgroup (refused, in one line, where none can be had); how the jail joins it."""
        lim = self.limits
        try:
            self._cgroup = JailCgroup.create(Path(self._tmp.name).name, lim.memory_mb << 20, lim.nproc, lim.cpus)
        except CgroupUnavailable as exc:
            raise SandboxError(_no_cgroup(exc)) from None
        return {"join": self._cgroup.join_files(), "applied": self._cgroup.applied}

    def _start(self, command: list[str], copy_in: dict[str, str], expose: list[str]) -> None:
        lim = self.limits
        os.chmod(self._tmp.name, 0o755)
        cfg = {"copy_in": copy_in, "expose": expose or _runtime_paths(), "disk_mb": lim.disk_mb,
               "root_dir": self._tmp.name, "fallback_dir": self._tmp.name, "env": _base_env(),
               "cgroup": self._make_cgroup(),
               "limits": {"cpu_s": lim.cpu_s, "as_bytes": lim.address_space_mb << 20,
                          "fsize_bytes": lim.file_mb << 20, "nofile": lim.nofile, "core": 0, "nproc": lim.nproc}}
        log = open(self._log_path, "wb")
        try:
            # the configuration as marshal bytes: the jail reads them without importing json (see there)
            self.proc = subprocess.Popen([sys.executable, "-I", "-S", "-c", _RUN_CACHED, str(JAIL),
                                          "marshal:" + marshal.dumps(cfg).hex(), "--", *command],
                                         stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=log,
                                         close_fds=True, start_new_session=True, cwd=self._tmp.name)
        except OSError as exc:
            raise SandboxError(f"cannot start the sandbox ({exc.strerror})") from None
        finally:
            log.close()
        (Path(self._tmp.name) / "jail.pid").write_text(str(self.proc.pid))
        self._chan = _Channel(self.proc, self._check_cpu)
        deadline = time.monotonic() + lim.start_timeout_s
        try:
            self.jail = protocol.loads(self._chan.receive(deadline))
            if self.jail.get("type") != "jail":
                raise protocol.ProtocolError("the sandbox did not start")
            if self.jail.get("refused"):
                raise SandboxError(_no_jail(self.jail["refused"]))
            if "cgroup-memory" not in self.jail.get("applied", []):
                raise protocol.ProtocolError("the sandbox did not enter its cgroup")
            msg = protocol.loads(self._chan.receive(deadline))
            self.hello = msg
            self._renames = {f"{self.jail.get('workdir', '')}/{name}": src for name, src in copy_in.items()}
            if msg.get("error"):
                why = str(msg["error"])
                for name, src in copy_in.items():    # name the user's file, not the sandbox's copy
                    why = why.replace(f"{self.jail.get('workdir', '')}/{name}", src)
                raise SandboxError(why[:400])
            self.bot_name, self.bot_version, self.advanced = protocol.check_hello(msg)
            self._compact = msg.get("wire") == protocol.COMPACT_WIRE     # robozoo's own runner
        except TimeoutError:
            raise SandboxError(f"it did not start within {lim.start_timeout_s:g} s (it hangs at import?)") from None
        except _OverBudget as exc:
            raise SandboxError(f"it did not start: {exc}") from None
        except protocol.ProtocolError as exc:
            raise SandboxError(f"it did not start: {exc}{self._why_gone()}") from None

    def _check_cpu(self) -> None:
        """Raise _OverBudget once the jail's processes together used more than the battle's CPU
        seconds (read from its cgroup at most every CPU_CHECK_EVERY_S)."""
        now = time.monotonic()
        if self._cgroup is None or now < self._next_cpu_check:
            return
        self._next_cpu_check = now + CPU_CHECK_EVERY_S
        used = self._cgroup.cpu_seconds()
        if used > self.limits.cpu_s:
            raise _OverBudget(f"used {used:.1f} s of CPU, over the {self.limits.cpu_s} s its processes "
                              f"may use together in a battle")

    def _why_gone(self) -> str:
        """Why the process is gone, as a suffix: killed for memory, or its log's last line."""
        if self._cgroup is not None and self._cgroup.oom_kills():
            return f" (killed for memory: the jail may hold {self.limits.memory_mb} MiB in all)"
        return self._log_tail()

    def _log_tail(self) -> str:
        time.sleep(0.05)
        try:
            lines = [ln for ln in self._log_path.read_text(errors="replace").splitlines() if ln.strip()]
        except OSError:
            return ""
        return f" ({lines[-1].strip()[:200]})" if lines else ""

    def _kill(self) -> None:
        p = self.proc
        if p is None:
            return
        if self._cgroup is not None:
            self._cgroup.kill()             # every process of the jail, wherever it went
        if p.poll() is None:
            try:
                os.killpg(p.pid, signal.SIGKILL)
            except (ProcessLookupError, PermissionError):
                pass
            try:
                p.kill()
            except ProcessLookupError:
                pass
        try:
            p.wait(timeout=5)
        except subprocess.TimeoutExpired:
            pass
        for f in (p.stdin, p.stdout):
            try:
                f.close()
            except OSError:
                pass

    @property
    def console(self) -> "_LogConsole":
        """The bot's console: its sandbox log (prints, warnings, tracebacks), read back bounded."""
        return _LogConsole(self._log_path, getattr(self, "_renames", {}))

    def _die(self, why: str) -> Intent:
        """The process is gone for the rest of the battle; the robot is disabled."""
        if self.dead is None and self._chan is not None:
            self.errors.append(why)
        self.dead = self.dead or why
        self.crashed = True
        self.error = self.error or why
        self._kill()
        return _IDLE

    def close(self) -> None:
        """End the battle for this bot: say bye, then make sure the process and its files are gone."""
        if self.proc is not None and self.dead is None and self.proc.poll() is None:
            try:
                bye = protocol.compact_message(protocol.KIND_BYE) if self._compact else protocol.dumps({"type": "bye"})
                self._chan.send(bye, time.monotonic() + 0.5)
                self.proc.wait(timeout=0.5)
            except (TimeoutError, _OverBudget, protocol.ProtocolError, subprocess.TimeoutExpired, OSError):
                pass
        self._kill()
        self._remove_cgroup()
        self._tmp.cleanup()

    def _remove_cgroup(self) -> None:
        if self._cgroup is not None:
            self._cgroup.remove()
            self._cgroup = None

    def __del__(self) -> None:
        try:
            self._kill()
            self._remove_cgroup()
        except Exception:
            pass

    # -- the Controller protocol -----------------------------------------------------------------
    def _ask(self, msg: dict | bytes, status: RobotStatus) -> Intent:
        """Send a round start or a tick (a JSON message, or bytes of the compact wire) and read the intent."""
        deadline = time.monotonic() + self.reply_timeout_s
        try:
            self._check_cpu()
            if self._compact:
                self._chan.send(msg, deadline)
                intent, crashed, text_len = protocol.read_compact_intent(
                    self._chan.receive_exactly(protocol.INTENT_STRUCT.size, deadline))
                reply = {"crashed": (self._chan.receive_exactly(text_len, deadline).decode("utf-8", "replace")
                                     or "crashed")} if crashed else {}
            else:
                self._chan.send(protocol.dumps(msg), deadline)
                reply = protocol.loads(self._chan.receive(deadline))
                if reply.get("type") != "intent":
                    raise protocol.ProtocolError(f"expected an intent, got {reply.get('type')!r:.40}")
                intent = protocol.decode_intent(reply, status, self._last)
        except TimeoutError:
            return self._die(f"hung: no answer within {self.reply_timeout_s:g} s")
        except _OverBudget as exc:
            return self._die(str(exc))
        except protocol.ProtocolError as exc:
            return self._die(f"{exc}{self._why_gone()}")
        self._last = intent
        crashed = reply.get("crashed")
        if crashed:
            self.crashed = True
            self.error = str(crashed)[:300]
            self.errors.append(self.error)
            return _IDLE
        return intent

    def _tell(self, msg: dict | bytes) -> None:
        try:
            self._chan.send(msg if self._compact else protocol.dumps(msg), time.monotonic() + self.reply_timeout_s)
        except TimeoutError:
            self._die(f"hung: not reading its input for {self.reply_timeout_s:g} s")
        except _OverBudget as exc:
            self._die(str(exc))
        except protocol.ProtocolError as exc:
            self._die(str(exc))

    def start_round(self, status: RobotStatus) -> Intent:
        if self.dead is not None:
            self.crashed, self.error = True, self.dead
            return _IDLE
        self.crashed, self.error = False, None
        self._last = None
        if self._compact:
            return self._ask(protocol.compact_message(protocol.KIND_ROUND, status), status)
        return self._ask({"type": "round", "status": protocol.encode_status(status)}, status)

    def step(self, status: RobotStatus, events: Sequence[Event]) -> Intent:
        if self.crashed:
            return _IDLE
        if self._compact:
            return self._ask(protocol.compact_message(protocol.KIND_TICK, status, events), status)
        return self._ask({"type": "tick", "status": protocol.encode_status(status),
                          "events": [protocol.encode_event(e) for e in events]}, status)

    def died(self, status: RobotStatus, events: Sequence[Event]) -> None:
        if not self.crashed:
            self._tell(protocol.compact_message(protocol.KIND_DEATH, status, events) if self._compact else
                       {"type": "death", "status": protocol.encode_status(status),
                        "events": [protocol.encode_event(e) for e in events]})

    def end_round(self, event: RoundEndedEvent) -> None:
        if self.dead is None:
            self._tell(protocol.compact_message(protocol.KIND_ROUND_END, event=event) if self._compact else
                       {"type": "round_end", "event": protocol.encode_event(event)})


def sweep(owner_pid: int) -> int:
    """After the process ``owner_pid`` died without cleaning up (SIGKILL, a battle timeout): kill
    what is left of its sandboxes (every process of each jail's cgroup, and each jail's process
    group), remove their cgroups and delete their folders (logs included). Returns how many
    sandbox folders were swept."""
    import shutil
    sweep_cgroups(f"{SANDBOX_PREFIX}{int(owner_pid)}-")
    swept = 0
    for folder in Path(tempfile.gettempdir()).glob(f"{SANDBOX_PREFIX}{int(owner_pid)}-*"):
        try:
            pid = int((folder / "jail.pid").read_text())
            os.killpg(pid, signal.SIGKILL)
        except (OSError, ValueError, ProcessLookupError, PermissionError):
            pass
        shutil.rmtree(folder, ignore_errors=True)
        swept += 1
    return swept


class _LogConsole:
    """A sandbox log as a console: its first and last ``LIMIT / 2`` characters (``robozoo.bots.console``)."""

    def __init__(self, path: Path, renames: dict | None = None):
        self.path = path
        self.renames = renames or {}       # the sandbox's copies -> the user's files, in tracebacks

    def text(self) -> str:
        text = self._read()
        for copy, src in self.renames.items():
            text = text.replace(copy, src)
        return text

    def _read(self) -> str:
        from robozoo.bots.console import LIMIT
        half = LIMIT // 2
        try:
            with open(self.path, "rb") as f:
                size = os.fstat(f.fileno()).st_size
                if size <= LIMIT:
                    return f.read().decode("utf-8", "replace")
                head = f.read(half).decode("utf-8", "replace")
                f.seek(size - half)
                tail = f.read(half).decode("utf-8", "replace")
        except OSError:
            return ""
        return f"{head}\n[... {size - 2 * half} bytes dropped ...]\n{tail}"


def controller_for(spec: str, name: str, reply_timeout_s: float = HANG_TIMEOUT_S,
                   limits: Limits = DEFAULT_LIMITS) -> SandboxController:
    """The sandboxed controller of a plugin spec (file, entry point) or an ``exec:`` program."""
    try:
        if is_exec_spec(spec):
            cmd, copy_in = exec_command(spec)
            return SandboxController(cmd, name, copy_in, reply_timeout_s, limits)
        cmd, copy_in = plugin_command(spec)
    except SandboxError as exc:
        c = SandboxController([], name)   # never started: disabled for the whole battle
        c.dead = c.error = str(exc)
        return c
    return SandboxController(cmd, name, copy_in, reply_timeout_s, limits)


def check(spec: str, limits: Limits = DEFAULT_LIMITS) -> dict:
    """Import and build a plugin inside a sandbox, without importing it here.

    Returns its hello (``name``, ``version``, ``advanced``) and the sandbox report (``jail``);
    raises SandboxError (one line) if it cannot be imported, built, or started in time.
    """
    if is_exec_spec(spec):
        cmd, copy_in = exec_command(spec)
    else:
        cmd, copy_in = plugin_command(spec, check=True)
    c = SandboxController(cmd, "check", copy_in, limits.start_timeout_s, limits)
    try:
        if c.dead is not None:
            raise SandboxError(c.dead)
        return {**c.hello, "jail": c.jail}
    finally:
        c.close()


BUILD_TIMEOUT_S = 180.0        # time to build a source tree's wheel in its sandbox
MAX_WHEEL_BYTES = 64 << 20     # (its private /tmp holds the build anyway)
_BUILD = r"""
import base64, glob, hashlib, json, os, shutil, subprocess, sys
def send(msg):
    data = memoryview((json.dumps(msg) + "\n").encode())
    while data:
        data = data[os.write(1, data):]
src, out = sys.argv[1], os.path.join(os.environ["TMPDIR"], "build")
shutil.copytree(src, out + "/src", symlinks=True)
r = subprocess.run([sys.executable, "-I", "-m", "pip", "wheel", "--isolated", "--no-deps", "--no-build-isolation",
                    "--no-index", "--no-cache-dir", "--disable-pip-version-check", "--quiet", "-w", out + "/dist",
                    out + "/src"], stdin=subprocess.DEVNULL, capture_output=True, text=True)
sys.stderr.write(r.stdout + r.stderr)
found = sorted(glob.glob(out + "/dist/*.whl"))
if r.returncode != 0 or len(found) != 1:
    last = [l for l in (r.stderr + r.stdout).splitlines() if l.strip()][-1:] or ["no wheel"]
    send({"type": "hello", "protocol": 1, "name": "build", "error": "pip wheel failed: " + last[0].strip()[:300]})
    sys.exit(0)
data = open(found[0], "rb").read()
send({"type": "hello", "protocol": 1, "name": "build", "version": "1"})
for i in range(0, len(data), 1 << 19):
    send({"type": "chunk", "data": base64.b64encode(data[i:i + (1 << 19)]).decode()})
send({"type": "end", "name": os.path.basename(found[0]), "sha256": hashlib.sha256(data).hexdigest()})
"""


def build_wheel(src: Path, limits: Limits | None = None) -> tuple[str, bytes]:
    """Build the wheel of a source tree inside a sandbox (``pip wheel --no-deps
    --no-build-isolation --no-index``: its ``setup.py`` and build backend are the bot's code, so
    they run jailed, with no network); returns (the wheel's file name, its bytes). The folder is
    bound read-only and copied inside the jail before the build. SandboxError (one line) if it
    cannot be built."""
    import base64
    import hashlib
    from dataclasses import replace
    lim = limits or replace(DEFAULT_LIMITS, start_timeout_s=BUILD_TIMEOUT_S)
    c = SandboxController([sys.executable, "-I", "-c", _BUILD, "{workdir}/src"], "build", {"src": str(src)},
                          lim.start_timeout_s, lim)
    try:
        if c.dead is not None:
            raise SandboxError(c.dead)
        deadline = time.monotonic() + lim.start_timeout_s
        data = bytearray()
        while True:
            msg = protocol.loads(c._chan.receive(deadline))
            if msg["type"] == "chunk":
                data += base64.b64decode(str(msg.get("data", "")), validate=True)
                if len(data) > MAX_WHEEL_BYTES:
                    raise SandboxError(f"its wheel is over {MAX_WHEEL_BYTES >> 20} MiB")
                continue
            if msg["type"] != "end":
                raise protocol.ProtocolError(f"unexpected {msg['type']!r:.40} message")
            name = str(msg.get("name", ""))
            if not name.endswith(".whl") or "/" in name or name.startswith(".") or not name.isprintable():
                raise protocol.ProtocolError("the built wheel has no usable file name")
            if hashlib.sha256(data).hexdigest() != msg.get("sha256"):
                raise protocol.ProtocolError("the built wheel arrived damaged")
            return name, bytes(data)
    except TimeoutError:
        raise SandboxError(f"the build did not finish within {lim.start_timeout_s:g} s") from None
    except (_OverBudget, ValueError) as exc:
        raise SandboxError(f"the build failed: {exc}") from None
    except protocol.ProtocolError as exc:
        raise SandboxError(f"the build failed: {exc}{c._why_gone()}") from None
    finally:
        c.close()


def describe_jail(report: dict) -> str:
    """One line: what the sandbox enforces on this machine, and what it could not."""
    applied = [a for a in report.get("applied", []) if not a.startswith("exposed:")]
    line = "sandbox: " + ", ".join(applied)
    if report.get("missing"):
        line += "; not available here: " + ", ".join(report["missing"])
    return line


__all__ = ["SandboxController", "Limits", "DEFAULT_LIMITS", "SandboxError", "controller_for", "check",
           "is_exec_spec", "describe_jail", "build_wheel", "unavailable"]
