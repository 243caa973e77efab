"""Put this process in a sandbox, then exec the bot: ``python -I -S jail.py CONFIG -- CMD...``.

``CONFIG`` is a JSON object, or the same as ``marshal:`` and the hex of its ``marshal`` bytes (how
``robozoo.bots.sandbox`` passes it: reading it imports no ``json`` and ``re``, about 13 ms of each
start; it runs this same interpreter). ``robozoo.bots.sandbox`` runs this script from its cached
bytecode (``_RUN_CACHED``), the same code without compiling it at each start.

Standard library only, and nothing of robozoo: it runs before the bot with the same standard
input and output (the protocol pipe), builds the jail, writes one JSON line
``{"type": "jail", "applied": [...], "missing": [...], "workdir": ...}`` to standard output, and
execs ``CMD`` (``{workdir}`` in it is replaced by the working folder). Where any part of
``REQUIRED`` cannot be had (no cgroup, no namespaces, no new root, no seccomp, ...), it writes the
line with ``"refused"`` (why) instead and exits before ``CMD`` runs: a bot is never run in a
weaker jail.

First, as root or not, it writes its pid into the cgroup the parent made for it
(``CONFIG["cgroup"]``, see ``cgroup.py``), so every process of the sandbox is in that cgroup:
memory (anonymous, shared, tmpfs and kernel memory together), processes and CPU capped for the
whole jail, and the parent can kill it all. It refuses to go on if it cannot.

As root, and without root where unprivileged user namespaces are allowed (the same jail; below):
  * new mount, PID, network, IPC and UTS namespaces: the bot sees only a down loopback device
    (no network, no abstract unix sockets of the host), only its own processes, and its own
    hostname (``sandbox``);
  * a root built from nothing (a tmpfs, then ``pivot_root``; the host's root is detached, not
    just hidden), read-only, holding only:
      - ``/usr`` bound read-only (the runtimes and their shared libraries: Python's, Node's, the
        JVM's, a C program's; distribution files, no host state), and ``/bin``, ``/sbin``,
        ``/lib*`` as the same links into it (or bound read-only where they are folders);
      - ``CONFIG["expose"]``, each bound read-only at its own path: the Python installation, the
        virtual environment's ``pyvenv.cfg``, interpreter and site-packages, robozoo's package
        folders (chosen by the parent: never a whole checkout or home folder);
      - ``/etc`` with ``passwd``, ``group``, ``hosts`` and ``nsswitch.conf`` written for the
        jail, and the host's ``ld.so.cache``, ``alternatives`` (links into /usr) and
        ``java-*`` (the JVM's configuration) read-only; nothing else of the host's /etc;
      - ``/dev`` with ``null``, ``zero``, ``full``, ``random``, ``urandom``, the ``fd`` and
        ``std*`` links, and a private ``/dev/shm`` (1 MiB, 64 files);
      - a fresh ``/proc`` (its PID namespace's processes only), no ``/sys``;
      - a private ``/tmp`` capped in bytes (``disk_mb``) and files (``TMP_INODES``), holding its
        working folder ``/tmp/sandbox``, where the bot's files are copied in (and a folder of
        ``CONFIG["copy_in"]``, a wheel bot's installed package, is bound read-only);
    so no checkout, ``runs/``, home, ``/var``, ``/run``, other bot or host socket file is there;
  * in its IPC namespace, System V IPC capped (``IPC_LIMITS``);
  * a fresh uid/gid of its own (``UID_BASE`` + the jail's pid: no two live sandboxes share one)
    with no supplementary groups and ``no_new_privs``: it can write only its tmpfs folders;
  * rlimits: CPU seconds (each process), address space, file size, open files, processes of its
    uid, no core files;
  * a seccomp filter refusing ``DENIED_SYSCALLS`` with EPERM;
  * killed with its parent (``PR_SET_PDEATHSIG``); when its PID namespace's first process dies,
    the kernel kills every process left in it.
Without root (rootless): the namespaces above are made inside a new user namespace whose root is
the tournament's uid, which builds the same root, IPC limits and hostname; then the bot gets a
user namespace nested in that one, where it is ``UID_BASE`` + the jail's pid (its root mapped to
it), so it holds no capability over its mount, IPC, network or PID namespace (they belong to the
namespace above) nor, once it execs, in its own. It is the tournament's uid on the host (the only
id an unprivileged process may map), keeps that user's supplementary groups (setgroups is refused
in a user namespace), and has no RLIMIT_NPROC (the uid is shared; the cgroup's ``pids.max``
holds); everything else is as above. The cgroup must be delegated to the user (``cgroup.py``).
"""
from __future__ import annotations

import ctypes
import marshal
import os
from _json import encode_basestring_ascii
import resource
import sys

CLONE_NEWNS, CLONE_NEWUTS, CLONE_NEWIPC = 0x00020000, 0x04000000, 0x08000000
CLONE_NEWUSER, CLONE_NEWPID, CLONE_NEWNET = 0x10000000, 0x20000000, 0x40000000
MS_RDONLY, MS_NOSUID, MS_NODEV, MS_NOEXEC, MS_REMOUNT = 1, 2, 4, 8, 32
MS_NOATIME, MS_NODIRATIME, MS_BIND, MS_MOVE, MS_REC = 1024, 2048, 4096, 8192, 16384
MS_PRIVATE, MS_RELATIME = 1 << 18, 1 << 21
MNT_DETACH = 2
PR_SET_PDEATHSIG, PR_SET_NO_NEW_PRIVS = 1, 38
SYS_PIVOT_ROOT = {"x86_64": 155, "aarch64": 41}     # elsewhere: move the new root onto / and chroot
SIGKILL = 9           # on every Linux (the signal module would import enum, as json would re: each jail pays)
UID_BASE = 1_000_000
HOSTNAME = "sandbox"
WORKDIR = "/tmp/sandbox"

_libc = ctypes.CDLL(None, use_errno=True)

# -- the new root ------------------------------------------------------------------------------
ROOT_TMPFS = "mode=0755,size=1m,nr_inodes=1024"      # folders, mount points and /etc's few files
DEV_TMPFS = "mode=0755,size=64k,nr_inodes=64"
SHM_TMPFS = "mode=1777,size=1m,nr_inodes=64"          # POSIX shared memory and semaphores
TMP_INODES = 4096          # files and folders a bot may make in its /tmp
SYSTEM_TREE = "/usr"       # bound read-only whole: the runtimes and every shared library
TOP_LEVEL_LINKS = ("/bin", "/sbin", "/lib", "/lib32", "/lib64", "/libx32")   # links into /usr (merged /usr)
ETC_FROM_HOST = ("/etc/ld.so.cache", "/etc/alternatives", "/etc/java-*")     # read-only, where present
                                                  # (a name, or a prefix and ``*``: ``_host_etc``)
DEVICES = ("null", "zero", "full", "random", "urandom")
DEV_LINKS = {"fd": "/proc/self/fd", "stdin": "/proc/self/fd/0", "stdout": "/proc/self/fd/1",
             "stderr": "/proc/self/fd/2"}
NOT_EXPOSABLE = ("/proc", "/dev", "/sys", "/etc")   # never bound from the host (nor what is under them)
# System V IPC inside the jail's own IPC namespace (the host's limits are unlimited): shared memory
# at most 16 MiB in all, a few segments and queues; the memory cap cannot be got round through shm
IPC_LIMITS = {"kernel/shmmax": 16 << 20, "kernel/shmall": (16 << 20) // 4096, "kernel/shmmni": 8,
              "kernel/msgmni": 8, "kernel/msgmax": 8192, "kernel/msgmnb": 16384, "kernel/sem": "32 256 32 8"}


def _check(rc: int, what: str) -> None:
    if rc != 0:
        e = ctypes.get_errno()
        raise OSError(e, f"{what}: {os.strerror(e)}")


def _unshare(flags: int) -> None:
    _check(_libc.unshare(ctypes.c_int(flags)), "unshare")


def _mount(src: str, target: str, fstype: str | None, flags: int, data: str | None = None) -> None:
    _check(_libc.mount(src.encode(), target.encode(), fstype.encode() if fstype else None,
                       ctypes.c_ulong(flags), data.encode() if data else None), f"mount {target}")


def _prctl(option: int, arg: int) -> None:
    _check(_libc.prctl(option, ctypes.c_ulong(arg), 0, 0, 0), "prctl")


def _under(path: str, folder: str) -> bool:
    return path == folder or path.startswith(folder.rstrip("/") + "/")


def _mountpoint(target: str, is_dir: bool) -> None:
    """An empty folder (or file) to mount on, with its missing parents (0755, root's)."""
    if is_dir:
        os.makedirs(target, mode=0o755, exist_ok=True)
        return
    os.makedirs(os.path.dirname(target), mode=0o755, exist_ok=True)
    if not os.path.lexists(target):
        open(target, "w").close()


def _kept_flags(src: str) -> int:
    """The flags of the mount under ``src`` that a read-only remount of its bind must keep."""
    f = os.statvfs(src).f_flag
    kept = f & (MS_NOEXEC | MS_NOATIME | MS_NODIRATIME)
    return kept | (MS_RELATIME if f & os.ST_RELATIME else 0)


def _bind(src: str, target: str, read_only: bool = True, flags: int = MS_NOSUID | MS_NODEV) -> None:
    """Bind ``src`` (alone, without the mounts under it) at ``target``, then remount it with
    ``flags`` (read-only unless told): a bind mount takes new flags only from a remount."""
    _mountpoint(target, os.path.isdir(src))
    _mount(src, target, None, MS_BIND)
    extra = MS_RDONLY if read_only else 0
    _mount("none", target, None, MS_REMOUNT | MS_BIND | flags | extra | _kept_flags(src))


def _add_system(new: str) -> None:
    """``/usr`` read-only, and the top-level links into it (or folders bound like it)."""
    _bind(SYSTEM_TREE, new + SYSTEM_TREE)
    for top in TOP_LEVEL_LINKS:
        if os.path.islink(top):
            os.symlink(os.readlink(top), new + top)
        elif os.path.isdir(top):
            _bind(top, new + top)


def _etc_files(uid: int) -> dict[str, str]:
    """The /etc files written for the jail: its users, its hostname, files-only lookups."""
    return {
        "passwd": (f"root:x:0:0:root:/:/usr/sbin/nologin\n"
                   f"sandbox:x:{uid}:{uid}:sandbox:{WORKDIR}:/usr/sbin/nologin\n"
                   f"nobody:x:65534:65534:nobody:/nonexistent:/usr/sbin/nologin\n"),
        "group": f"root:x:0:\nsandbox:x:{uid}:\nnogroup:x:65534:\n",
        "hosts": f"127.0.0.1\tlocalhost {HOSTNAME}\n::1\tlocalhost\n",
        "nsswitch.conf": "passwd: files\ngroup: files\nshadow: files\nhosts: files\n",
    }


def _add_etc(new: str, uid: int) -> None:
    os.mkdir(new + "/etc", 0o755)
    for name, text in _etc_files(uid).items():
        with open(f"{new}/etc/{name}", "w") as f:
            f.write(text)
    for pattern in ETC_FROM_HOST:
        for path in _host_etc(pattern):
            _bind(path, new + path)


def _host_etc(pattern: str) -> list[str]:
    """The host's paths an ``ETC_FROM_HOST`` entry names, sorted: the path where it exists (a link
    too), or for ``folder/prefix*`` every entry of the folder whose name starts with the prefix
    (never a hidden one), as ``glob`` finds them (without importing it and ``re``: every jail
    start pays for its imports)."""
    if not pattern.endswith("*"):
        return [pattern] if os.path.lexists(pattern) else []
    folder, prefix = os.path.split(pattern[:-1])
    try:
        names = [e.name for e in os.scandir(folder) if e.name.startswith(prefix) and not e.name.startswith(".")]
    except OSError:
        return []
    return sorted(os.path.join(folder, n) for n in names)


def _add_dev(new: str) -> None:
    """A minimal /dev: the harmless character devices, the fd links and a private /dev/shm."""
    dev = new + "/dev"
    os.mkdir(dev, 0o755)
    _mount("tmpfs", dev, "tmpfs", MS_NOSUID | MS_NOEXEC, DEV_TMPFS)
    for name in DEVICES:
        if os.path.exists(f"/dev/{name}"):
            _bind(f"/dev/{name}", f"{dev}/{name}", read_only=False, flags=MS_NOSUID | MS_NOEXEC)
    for name, target in DEV_LINKS.items():
        os.symlink(target, f"{dev}/{name}")
    os.mkdir(f"{dev}/shm", 0o1777)
    _mount("tmpfs", f"{dev}/shm", "tmpfs", MS_NOSUID | MS_NODEV | MS_NOEXEC, SHM_TMPFS)


def _add_tmp(new: str, disk_mb: int) -> None:
    # size= caps the bytes, nr_inodes= the files (each costs host kernel memory too)
    os.mkdir(new + "/tmp", 0o1777)
    _mount("tmpfs", new + "/tmp", "tmpfs", MS_NOSUID | MS_NODEV, f"mode=1777,size={int(disk_mb)}m,nr_inodes={TMP_INODES}")


def _add_exposed(new: str, paths: list[str]) -> tuple[list[str], list[str]]:
    """Bind each of ``paths`` read-only at its own path (shortest first; one inside a folder
    already there is covered by it). Returns (bound, failed)."""
    bound, failed = [], []
    covered = [SYSTEM_TREE]
    for p in sorted({os.path.abspath(p) for p in paths}, key=lambda p: (p.count("/"), p)):
        if p == "/" or not os.path.exists(p) or any(_under(p, c) for c in (*covered, *NOT_EXPOSABLE)):
            continue
        try:
            _bind(p, new + p)
        except OSError:
            failed.append(p)
            continue
        bound.append(p)
        covered.append(p)
    return bound, failed


def _add_workdir(new: str, folders: dict[str, str]) -> None:
    """The working folder in the private /tmp, with each of ``folders`` (name -> host folder)
    bound read-only in it."""
    os.mkdir(new + WORKDIR, 0o700)
    for name, src in folders.items():
        _bind(src, f"{new}{WORKDIR}/{name}")


def _build_root(new: str, cfg: dict, uid: int, folders: dict[str, str]) -> tuple[list[str], list[str]]:
    """A tmpfs at ``new`` holding only what the bot needs (the module docstring); (bound, failed)."""
    os.umask(0o022)
    _mount("tmpfs", new, "tmpfs", MS_NOSUID | MS_NODEV, ROOT_TMPFS)
    _add_system(new)
    _add_etc(new, uid)
    _add_dev(new)
    os.mkdir(new + "/proc", 0o555)
    _mount("proc", new + "/proc", "proc", MS_NOSUID | MS_NODEV | MS_NOEXEC)
    _add_tmp(new, cfg.get("disk_mb", 64))
    _add_workdir(new, folders)
    return _add_exposed(new, cfg.get("expose", []))


def _enter_root(new: str) -> None:
    """Make ``new`` the root and detach the host's (``pivot_root``; elsewhere, move and chroot)."""
    os.chdir(new)
    nr = SYS_PIVOT_ROOT.get(os.uname().machine)
    if nr is not None and _libc.syscall(nr, b".", b".") == 0:
        _check(_libc.umount2(b".", MNT_DETACH), "detach the host's root")
    else:
        _mount(".", "/", None, MS_MOVE)
        os.chroot(".")
    os.chdir("/")


def _seal_root() -> None:
    """The root's and /dev's tmpfs read-only (/tmp and /dev/shm stay writable)."""
    _mount("none", "/", None, MS_REMOUNT | MS_RDONLY | MS_NOSUID | MS_NODEV)
    _mount("none", "/dev", None, MS_REMOUNT | MS_RDONLY | MS_NOSUID | MS_NOEXEC)


def _limit_ipc() -> bool:
    """Set ``IPC_LIMITS`` in the jail's IPC namespace (its /proc/sys is the namespace's own)."""
    try:
        for key, value in IPC_LIMITS.items():
            with open(f"/proc/sys/{key}", "w") as f:
                f.write(str(value))
    except OSError:
        return False
    return True


def _set_hostname() -> bool:
    name = HOSTNAME.encode()
    return _libc.sethostname(name, len(name)) == 0


# -- seccomp --------------------------------------------------------------------------------------
# System calls a bot never needs, refused with EPERM by a seccomp filter (libseccomp): tracing and
# reading other processes, mounts and namespaces (no new user namespace either: clone with
# CLONE_NEWUSER is refused, and clone3, whose flags a filter cannot read, answers ENOSYS so that
# the C library falls back to clone), kernel keyrings, BPF, perf, kernel modules, reboot and swap,
# file handles, userfaultfd, and setting the clocks.
DENIED_SYSCALLS = (
    "ptrace", "process_vm_readv", "process_vm_writev", "kcmp", "mount", "umount2", "pivot_root", "chroot",
    "unshare", "setns", "fsopen", "fsconfig", "fsmount", "fspick", "move_mount", "open_tree", "mount_setattr",
    "keyctl", "add_key", "request_key", "bpf", "perf_event_open", "init_module", "finit_module",
    "delete_module", "kexec_load", "kexec_file_load", "reboot", "swapon", "swapoff", "open_by_handle_at",
    "name_to_handle_at", "userfaultfd", "fanotify_init", "quotactl", "acct", "settimeofday",
    "clock_settime", "clock_adjtime", "adjtimex", "iopl", "ioperm", "vhangup", "syslog", "lookup_dcookie",
)


SECCOMP_SONAME = "libseccomp.so.2"     # what ctypes.util.find_library("seccomp") finds on Linux


def _seccomp_library():
    """libseccomp, loaded while the host's libraries are still reachable (None where missing): by
    its soname, as the dynamic loader finds it (ld.so.cache, its default folders); else wherever
    ``ctypes.util.find_library`` finds one (which runs ``ldconfig -p``, about 35 ms, so only then)."""
    try:
        return ctypes.CDLL(SECCOMP_SONAME)
    except OSError:
        pass
    from ctypes.util import find_library
    name = find_library("seccomp")
    if name is None:
        return None
    try:
        return ctypes.CDLL(name)
    except OSError:
        return None


def _seccomp(lib) -> bool:
    """Load the filter of ``DENIED_SYSCALLS`` (after no_new_privs); False where it cannot."""
    if lib is None:
        return False

    class ArgCmp(ctypes.Structure):
        _fields_ = [("arg", ctypes.c_uint), ("op", ctypes.c_int), ("datum_a", ctypes.c_uint64),
                    ("datum_b", ctypes.c_uint64)]

    allow, eperm, enosys = 0x7FFF0000, 0x00050000 | 1, 0x00050000 | 38
    masked_eq = 7
    lib.seccomp_init.restype = ctypes.c_void_p
    lib.seccomp_init.argtypes = [ctypes.c_uint32]
    lib.seccomp_syscall_resolve_name.argtypes = [ctypes.c_char_p]
    lib.seccomp_rule_add_array.argtypes = [ctypes.c_void_p, ctypes.c_uint32, ctypes.c_int, ctypes.c_uint,
                                           ctypes.POINTER(ArgCmp)]
    lib.seccomp_load.argtypes = [ctypes.c_void_p]
    lib.seccomp_release.argtypes = [ctypes.c_void_p]
    ctx = lib.seccomp_init(allow)
    if not ctx:
        return False
    try:
        for call in DENIED_SYSCALLS:
            nr = lib.seccomp_syscall_resolve_name(call.encode())
            if nr >= 0 and lib.seccomp_rule_add_array(ctx, eperm, nr, 0, None) != 0:
                return False
        nr = lib.seccomp_syscall_resolve_name(b"clone")
        cmp = (ArgCmp * 1)(ArgCmp(0, masked_eq, CLONE_NEWUSER, CLONE_NEWUSER))
        if nr >= 0 and lib.seccomp_rule_add_array(ctx, eperm, nr, 1, cmp) != 0:
            return False
        nr = lib.seccomp_syscall_resolve_name(b"clone3")
        if nr >= 0 and lib.seccomp_rule_add_array(ctx, enosys, nr, 0, None) != 0:
            return False
        return lib.seccomp_load(ctx) == 0
    finally:
        lib.seccomp_release(ctx)


# -- the steps of main ----------------------------------------------------------------------------
def _join_cgroup(spec: dict | None) -> list[str]:
    """Write this process's pid into each of the parent's cgroup files; what that applies."""
    if not spec:
        return []
    for path in spec["join"]:
        with open(path, "w") as f:
            f.write(str(os.getpid()))
    return list(spec.get("applied", []))


def _read_copies(cfg: dict) -> tuple[dict[str, bytes], dict[str, bool], dict[str, str]]:
    """The files to copy in, read now (their sources are out of reach once the root is new), and
    the folders to bind read-only instead (name -> folder)."""
    copies, runnable, folders = {}, {}, {}
    for name, src in cfg.get("copy_in", {}).items():
        if os.path.isdir(src):
            folders[name] = os.path.abspath(src)
            continue
        with open(src, "rb") as f:
            copies[name] = f.read()
        runnable[name] = name.endswith((".sh", ".bin")) or os.access(src, os.X_OK)
    return copies, runnable, folders


def _wait_for(pid: int) -> int:
    """The jail's outer process: give up the pipe, wait for the namespace's first process."""
    for fd in (0, 1):
        os.close(fd)
    while True:
        try:
            _, status = os.waitpid(pid, 0)
            return os.waitstatus_to_exitcode(status) & 0xFF
        except ChildProcessError:
            return 1
        except InterruptedError:
            continue


def _jail_as_root(cfg: dict, uid: int, folders: dict[str, str], applied: list[str], missing: list[str]) -> str:
    """Inside the new namespaces: the new root, IPC limits, hostname; returns the working folder."""
    _mount("none", "/", None, MS_REC | MS_PRIVATE)
    bound, failed = _build_root(cfg["root_dir"], cfg, uid, folders)
    _enter_root(cfg["root_dir"])
    applied.append("new-root")
    (applied if _limit_ipc() else missing).append("ipc-limits")
    if _set_hostname():
        applied.append("own-hostname")
    if bound:
        applied.append("exposed:" + ",".join(bound))
    if failed:
        missing.append("exposed:" + ",".join(failed))
    _seal_root()
    applied.append("private-tmp")
    return WORKDIR


def _write_copies(workdir: str, copies: dict[str, bytes], runnable: dict[str, bool]) -> None:
    for name, data in copies.items():
        p = os.path.join(workdir, name)
        with open(p, "wb") as f:
            f.write(data)
        os.chmod(p, 0o755 if runnable[name] else 0o644)


RLIMITS = (("cpu_s", resource.RLIMIT_CPU), ("as_bytes", resource.RLIMIT_AS),
           ("fsize_bytes", resource.RLIMIT_FSIZE), ("nofile", resource.RLIMIT_NOFILE),
           ("core", resource.RLIMIT_CORE))


def _set_rlimits(lim: dict, applied: list[str], missing: list[str]) -> None:
    for key, res in RLIMITS:
        v = lim.get(key)
        if v is None:
            continue
        try:
            hard = v + 1 if key == "cpu_s" else v   # SIGXCPU at the soft limit, SIGKILL a second later
            resource.setrlimit(res, (v, hard))
            applied.append(f"rlimit-{key}")
        except (ValueError, OSError):
            missing.append(f"rlimit-{key}")


def _map_ids(inside: int, outer_uid: int, outer_gid: int) -> None:
    """In the user namespace just made: ``inside`` (uid and gid) is this process's uid (gid)
    outside, the one mapping an unprivileged process may make; setgroups is refused there."""
    for name, text in (("setgroups", "deny"), ("uid_map", f"{inside} {outer_uid} 1\n"),
                       ("gid_map", f"{inside} {outer_gid} 1\n")):
        try:
            with open(f"/proc/self/{name}", "w") as f:
                f.write(text)
        except PermissionError:
            if name != "setgroups":      # (already denied by the namespace above)
                raise


def _become(uid: int, workdir: str, copies: dict[str, bytes], nproc: int | None, rootless: bool,
            applied: list[str]) -> None:
    """As root: hand the working folder to ``uid``, then drop root for it (no groups, nproc
    capped). Without root (the jail built as root of its user namespace, which maps to the
    tournament's uid): a user namespace nested in that one, where ``uid`` is that root, so the
    bot holds no capability over its mount, IPC, network and PID namespaces (they belong to the
    namespace above), and none in its own once it execs (its uid is not 0 there)."""
    if rootless:
        _unshare(CLONE_NEWUSER)
        _map_ids(uid, 0, 0)
        applied.append("user-namespace-uid")
    else:
        os.chown(workdir, uid, uid)
        for name in copies:
            os.chown(os.path.join(workdir, name), uid, uid)
        if nproc is not None:
            resource.setrlimit(resource.RLIMIT_NPROC, (nproc, nproc))
            applied.append("rlimit-nproc")
        os.setgroups([])
        applied.append("own-uid")
    os.setgid(uid)
    os.setuid(uid)
    applied.append("write-protection")


# what a bot is never started without: where one of these cannot be had, the jail refuses (it
# reports what is missing and exits before the bot's code runs), and the bot is not played
REQUIRED = ("cgroup-memory", "cgroup-pids", "mount-namespace", "pid-namespace", "no-network", "ipc-namespace",
            "new-root", "write-protection", "no-new-privs", "seccomp")
NAMESPACES = CLONE_NEWNS | CLONE_NEWPID | CLONE_NEWNET | CLONE_NEWIPC | CLONE_NEWUTS


def _dumps(v) -> str:
    """``json.dumps(v)`` of the report's values (None, bools, ints, strings, lists, dicts of
    strings), character for character, without importing json (and re, which its decoder needs):
    strings are encoded by ``_json.encode_basestring_ascii``, the C function json.dumps itself uses."""
    if v is None or isinstance(v, bool):
        return {None: "null", True: "true", False: "false"}[v]
    if isinstance(v, int):
        return str(int(v))
    if isinstance(v, str):
        return encode_basestring_ascii(v)
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_dumps(x) for x in v) + "]"
    if isinstance(v, dict):
        return "{" + ", ".join(f"{_dumps(str(k))}: {_dumps(x)}" for k, x in v.items()) + "}"
    raise TypeError(f"not in a jail report: {type(v).__name__}")


def _config(text: str) -> dict:
    """The parent's configuration: ``marshal:HEX`` (``robozoo.bots.sandbox``) or JSON."""
    if text.startswith("marshal:"):
        return marshal.loads(bytes.fromhex(text[len("marshal:"):]))
    import json
    return json.loads(text)


def _report(applied: list[str], missing: list[str], workdir: str | None, **extra) -> None:
    report = {"type": "jail", "applied": applied, "missing": missing, "workdir": workdir, "uid": os.getuid(), **extra}
    os.write(1, (_dumps(report) + "\n").encode())


def _refuse(applied: list[str], missing: list[str]) -> int:
    """Say what the full jail lacks here (the cause, where one step failed; else each required
    part it lacks), and exit without starting the bot."""
    reasons = {m.split(" ", 1)[0]: m for m in missing}
    causes = [reasons[k] for k in ("namespaces", "new-root", "own-uid") if k in reasons]
    lacking = [reasons.get(f, f) for f in REQUIRED if f not in applied]
    _report(applied, missing, None, refused="; ".join(causes or lacking))
    return 112


def main(argv: list[str]) -> int:
    if "--" not in argv:
        print("usage: jail.py CONFIG -- CMD...", file=sys.stderr)
        return 2
    sep = argv.index("--")
    cfg = _config(argv[0])
    cmd = argv[sep + 1:]
    applied: list[str] = []
    missing: list[str] = []
    try:
        applied += _join_cgroup(cfg.get("cgroup"))
    except OSError as exc:
        print(f"jail: cannot enter its cgroup ({exc.strerror}: {exc.filename})", file=sys.stderr)
        return 111
    try:
        _prctl(PR_SET_PDEATHSIG, SIGKILL)
        applied.append("dies-with-parent")
    except OSError:
        missing.append("dies-with-parent")
    copies, runnable, folders = _read_copies(cfg)
    seccomp_lib = _seccomp_library()
    rootless = os.geteuid() != 0
    outer = (os.geteuid(), os.getegid())
    jail_pid = os.getpid()
    uid = UID_BASE + jail_pid
    try:
        if rootless:        # an unprivileged user namespace owns the others; its root is our uid
            _unshare(CLONE_NEWUSER | NAMESPACES)
            _map_ids(0, *outer)
            applied.append("user-namespace")
        else:
            _unshare(NAMESPACES)
        applied += ["mount-namespace", "pid-namespace", "no-network", "ipc-namespace"]
    except OSError as exc:
        missing.append(f"namespaces ({exc.strerror}" + ("; unprivileged user namespaces are not allowed here)"
                                                         if rootless else ")"))
        return _refuse(applied, missing)
    # the first process of the new PID namespace is our child; we only wait for it
    pid = os.fork()
    if pid:
        code = _wait_for(pid)
        sys.stderr.flush()
        os._exit(code)        # no interpreter teardown: the parent's close waits for this exit
    try:
        workdir = _jail_as_root(cfg, uid, folders, applied, missing)
    except OSError as exc:
        missing.append(f"new-root ({exc})")
        return _refuse(applied, missing)
    _write_copies(workdir, copies, runnable)
    lim = cfg.get("limits", {})
    _set_rlimits(lim, applied, missing)
    try:
        _become(uid, workdir, copies, lim.get("nproc"), rootless, applied)
    except OSError as exc:
        missing.append(f"own-uid ({exc})")
        return _refuse(applied, missing)
    if rootless:
        missing.append("rlimit-nproc (the tournament's uid: the cgroup's pids.max holds instead)")
    try:
        _prctl(PR_SET_NO_NEW_PRIVS, 1)
        applied.append("no-new-privs")
        _prctl(PR_SET_PDEATHSIG, SIGKILL)   # cleared by the uid change: set it again
    except OSError:
        missing.append("no-new-privs")
    if _seccomp(seccomp_lib):
        applied.append("seccomp")
    else:
        missing.append("seccomp (no libseccomp: install libseccomp2)")
    if any(f not in applied for f in REQUIRED):
        return _refuse(applied, missing)
    os.chdir(workdir)
    env = dict(cfg.get("env", {}))
    env.update(HOME=workdir, TMPDIR=workdir)
    os.closerange(3, 65536)
    _report(applied, missing, workdir)
    cmd = [c.replace("{workdir}", workdir) for c in cmd]
    try:
        os.execve(cmd[0], cmd, env)
    except OSError as exc:
        print(f"jail: cannot start {cmd[0]}: {exc.strerror}", file=sys.stderr)
        return 127


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
