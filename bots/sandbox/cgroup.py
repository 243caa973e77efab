"""One cgroup per sandbox, made, watched and removed by the parent (the tournament side).

``JailCgroup.create(name, memory_bytes, pids, cpus)`` makes a cgroup named ``name`` below this
process's own cgroup and sets its limits; the jail (``jail.py``) writes its pid into each
``join_files()`` before anything of the bot runs, so every process of the sandbox is in it and
stays in it (a bot cannot move itself: the cgroup files are root's, and outside its root). Then:

* memory: the whole jail's anonymous memory, page cache, System V and POSIX shared memory, its
  tmpfs files and the kernel memory it causes (inodes, page tables) are charged together and capped
  (``memory.max``; v1: ``memory.limit_in_bytes``, ``memory.memsw.limit_in_bytes`` and
  ``memory.kmem.limit_in_bytes`` where writable); past the cap the kernel's OOM killer kills in it;
* processes and threads, all of them together (``pids.max``): a fork bomb stops there;
* CPU: at most ``cpus`` cores at a time (``cpu.max``; v1: ``cpu.cfs_quota_us``) where the cpu
  controller is there, and ``cpu_seconds()`` (``cpu.stat``; v1: ``cpuacct.usage``), the CPU time
  of every process it ever held, which the parent compares with the battle's budget;
* ``kill()`` kills every process in it, ``remove()`` then deletes it; ``sweep(prefix)`` does both
  for the cgroups a SIGKILLed worker left.

cgroup v2 is used where this process's cgroup can hand the memory and pids controllers to a child;
otherwise cgroup v1, with a hierarchy each for memory, pids and cpuacct (and cpu, if mounted).
Without root, a cgroup delegated to the user serves (v1: this process's own cgroup in each
hierarchy, a folder the user owns; v2: its own cgroup, writable and able to hand the controllers
down, which a cgroup v2 holding processes cannot). Where neither can be had (no root, no writable
hierarchy), ``create`` raises ``CgroupUnavailable`` with one line naming what is missing: the
sandbox then refuses to run the bot.
"""
from __future__ import annotations

import os
import signal
import time
from dataclasses import dataclass, field
from pathlib import Path

CPU_PERIOD_US = 100_000            # the scheduler period of the CPU rate cap
KILL_ROUNDS = 50                   # kill passes before giving up on a cgroup that keeps forking
REMOVE_WAIT_S = 2.0                # how long remove() waits for the killed processes to leave
V1_REQUIRED = ("memory", "pids", "cpuacct")
V2_REQUIRED = ("memory", "pids")


class CgroupUnavailable(Exception):
    """No cgroup can be made for a sandbox here; the message is one line."""


def _mounts() -> list[tuple[str, str, str, set[str]]]:
    """The cgroup mounts of this mount namespace: (fstype, mount root, mount point, controllers)."""
    out = []
    try:
        lines = Path("/proc/self/mountinfo").read_text().splitlines()
    except OSError:
        return out
    for line in lines:
        left, _, right = line.partition(" - ")
        fields, rest = left.split(), right.split()
        if len(fields) < 5 or len(rest) < 3 or rest[0] not in ("cgroup", "cgroup2"):
            continue
        options = set(rest[2].split(","))
        out.append((rest[0], fields[3], fields[4].replace("\\040", " "), options))
    return out


def _own_cgroups() -> dict[str, str]:
    """This process's cgroup paths: controller name (v1) or "" (v2) -> path in its hierarchy."""
    out = {}
    try:
        lines = Path("/proc/self/cgroup").read_text().splitlines()
    except OSError:
        return out
    for line in lines:
        _, names, path = line.split(":", 2)
        for name in (names.split(",") if names else [""]):
            out[name] = path
    return out


def _inside(mount_root: str, mount_point: str, path: str) -> Path:
    """Where this process's cgroup ``path`` is under a hierarchy mounted at ``mount_point``."""
    if mount_root != "/" and (path == mount_root or path.startswith(mount_root + "/")):
        path = path[len(mount_root):]
    return Path(mount_point) / path.lstrip("/")


def _writable(d: Path) -> bool:
    return d.is_dir() and os.access(d, os.W_OK)


def _v2_base() -> Path | None:
    """This process's cgroup v2 folder, if a child of it can get the memory and pids controllers."""
    own = _own_cgroups().get("")
    for fstype, root, point, _ in _mounts():
        if fstype != "cgroup2" or own is None:
            continue
        base = _inside(root, point, own)
        try:
            have = set((base / "cgroup.controllers").read_text().split())
        except OSError:
            continue
        if not set(V2_REQUIRED) <= have or not _writable(base):
            continue
        wanted = [c for c in ("memory", "pids", "cpu") if c in have]
        try:
            enabled = set((base / "cgroup.subtree_control").read_text().split())
            missing = [c for c in wanted if c not in enabled]
            if missing:
                (base / "cgroup.subtree_control").write_text(" ".join("+" + c for c in missing))
        except OSError:
            continue           # (a cgroup that holds processes cannot hand controllers down)
        return base
    return None


def _v1_bases() -> dict[str, Path]:
    """This process's cgroup v1 folder in each writable hierarchy: controller -> folder."""
    own = _own_cgroups()
    out = {}
    for fstype, root, point, options in _mounts():
        if fstype != "cgroup":
            continue
        for c in ("memory", "pids", "cpuacct", "cpu"):
            if c in options and c in own:
                base = _inside(root, point, own[c])
                if _writable(base):
                    out[c] = base
    return out


def _unavailable_reason(v1: dict[str, Path]) -> str:
    if os.geteuid() != 0:
        return "it needs root (or a cgroup delegated to this user) to make a cgroup"
    lacking = [c for c in V1_REQUIRED if c not in v1]
    return (f"no writable cgroup v2 with the memory and pids controllers, and no writable cgroup v1 "
            f"hierarchy for {', '.join(lacking)}")


@dataclass
class JailCgroup:
    """A sandbox's cgroup: v2 (one folder) or v1 (a folder in each hierarchy, by controller)."""

    version: int
    dirs: dict[str, Path]                 # "memory", "pids", "cpuacct", "cpu" (v2: all one folder)
    applied: list[str] = field(default_factory=list)

    @classmethod
    def create(cls, name: str, memory_bytes: int, pids: int, cpus: float | None) -> "JailCgroup":
        base = _v2_base()
        if base is not None:
            return cls._create_v2(base / name, memory_bytes, pids, cpus)
        v1 = _v1_bases()
        if all(c in v1 for c in V1_REQUIRED):
            return cls._create_v1({c: d / name for c, d in v1.items()}, memory_bytes, pids, cpus)
        raise CgroupUnavailable(_unavailable_reason(v1))

    @classmethod
    def _create_v2(cls, d: Path, memory_bytes: int, pids: int, cpus: float | None) -> "JailCgroup":
        cg = cls(2, {c: d for c in ("memory", "pids", "cpuacct", "cpu")})
        try:
            d.mkdir()
            _write(d / "memory.max", memory_bytes)
            _write(d / "pids.max", pids)
        except OSError as exc:
            cg.remove()
            raise CgroupUnavailable(f"cannot set up the cgroup {d} ({exc.strerror})") from None
        cg.applied += ["cgroup-v2", "cgroup-memory", "cgroup-pids", "cgroup-cpu-time"]
        _try_write(d / "memory.swap.max", 0)
        if cpus and _try_write(d / "cpu.max", f"{int(cpus * CPU_PERIOD_US)} {CPU_PERIOD_US}"):
            cg.applied.append("cgroup-cpu-rate")
        return cg

    @classmethod
    def _create_v1(cls, dirs: dict[str, Path], memory_bytes: int, pids: int, cpus: float | None) -> "JailCgroup":
        cg = cls(1, {})
        try:
            for c, d in dirs.items():
                d.mkdir()
                cg.dirs[c] = d
            mem = dirs["memory"]
            _write(mem / "memory.limit_in_bytes", memory_bytes)
            _write(dirs["pids"] / "pids.max", pids)
        except OSError as exc:
            cg.remove()
            raise CgroupUnavailable(f"cannot set up the cgroup {exc.filename} ({exc.strerror})") from None
        _try_write(mem / "memory.memsw.limit_in_bytes", memory_bytes)     # (no swap to get round it)
        _try_write(mem / "memory.kmem.limit_in_bytes", memory_bytes)      # (charged to the cap anyway)
        cg.applied += ["cgroup-v1", "cgroup-memory", "cgroup-pids", "cgroup-cpu-time"]
        if cpus and "cpu" in dirs and _try_write(dirs["cpu"] / "cpu.cfs_period_us", CPU_PERIOD_US) \
                and _try_write(dirs["cpu"] / "cpu.cfs_quota_us", int(cpus * CPU_PERIOD_US)):
            cg.applied.append("cgroup-cpu-rate")
        return cg

    def join_files(self) -> list[str]:
        """The ``cgroup.procs`` files a process writes its pid into to enter this cgroup."""
        return sorted({str(d / "cgroup.procs") for d in self.dirs.values()})

    def cpu_seconds(self) -> float:
        """CPU time used by every process this cgroup ever held, in seconds (0 if unreadable)."""
        try:
            if self.version == 2:
                for line in (self.dirs["cpuacct"] / "cpu.stat").read_text().splitlines():
                    key, _, value = line.partition(" ")
                    if key == "usage_usec":
                        return int(value) / 1e6
                return 0.0
            return int((self.dirs["cpuacct"] / "cpuacct.usage").read_text()) / 1e9
        except (OSError, ValueError):
            return 0.0

    def oom_kills(self) -> int:
        """How many of its processes the kernel killed for memory."""
        name = "memory.events" if self.version == 2 else "memory.oom_control"
        try:
            for line in (self.dirs["memory"] / name).read_text().splitlines():
                key, _, value = line.partition(" ")
                if key == "oom_kill":
                    return int(value)
        except (OSError, ValueError):
            pass
        return 0

    def pids(self) -> list[int]:
        out = set()
        for d in set(self.dirs.values()):
            try:
                out.update(int(p) for p in (d / "cgroup.procs").read_text().split())
            except (OSError, ValueError):
                pass
        return sorted(out)

    def kill(self) -> None:
        """SIGKILL every process in it (again, until none is left: a fork can race a pass)."""
        for d in set(self.dirs.values()):
            _try_write(d / "cgroup.kill", 1)          # (v2, Linux 5.14+: all at once)
        for _ in range(KILL_ROUNDS):
            pids = self.pids()
            if not pids:
                return
            for pid in pids:
                try:
                    os.kill(pid, signal.SIGKILL)
                except (ProcessLookupError, PermissionError):
                    pass
            time.sleep(0.001)

    def remove(self) -> bool:
        """Kill what is left in it and delete it; False if a folder could not be removed."""
        self.kill()
        deadline = time.monotonic() + REMOVE_WAIT_S
        left = sorted(set(self.dirs.values()))
        while left:
            left = [d for d in left if not _rmdir(d)]
            if not left or time.monotonic() > deadline:
                break
            time.sleep(0.005)
        return not left


def _write(path: Path, value) -> None:
    with open(path, "w") as f:
        f.write(str(value))


def _try_write(path: Path, value) -> bool:
    try:
        _write(path, value)
        return True
    except OSError:
        return False


def _rmdir(d: Path) -> bool:
    try:
        d.rmdir()
        return True
    except FileNotFoundError:
        return True
    except OSError:
        return False


def sweep(prefix: str) -> int:
    """Kill and remove the cgroups below this process's own whose names start with ``prefix``
    (those of a worker that was SIGKILLed). Returns how many were removed."""
    found: dict[str, dict[str, Path]] = {}
    base = _v2_base()
    if base is not None:
        for d in base.glob(f"{prefix}*"):
            found.setdefault(d.name, {c: d for c in ("memory", "pids", "cpuacct", "cpu")})
        version = 2
    else:
        for c, b in _v1_bases().items():
            for d in b.glob(f"{prefix}*"):
                found.setdefault(d.name, {})[c] = d
        version = 1
    return sum(JailCgroup(version, dirs).remove() for dirs in found.values())
