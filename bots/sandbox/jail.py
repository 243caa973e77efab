"""Put this process in a sandbox, then exec the bot: ``python -I -S jail.py CONFIG_JSON -- CMD...``.

Standard library only, and nothing of robozoo: it runs before the bot with the same standard
input and output (the protocol pipe), applies what this machine allows, writes one JSON line
``{"type": "jail", "applied": [...], "missing": [...], "workdir": ...}`` to standard output, and
execs ``CMD`` (``{workdir}`` in it is replaced by the working folder).

As root (the full sandbox):
  * new mount, PID, network, IPC and UTS namespaces: the bot sees only a down loopback device
    (no network), only its own processes, and a fresh ``/proc``;
  * fresh tmpfs on ``/tmp``, ``/var/tmp``, ``/dev/shm`` and ``/run/lock`` (the world-writable
    places), size-capped; its working folder is ``/tmp/sandbox``, which is where the bot's files
    are copied in;
  * folders that the bot needs but that the new user could not reach (a Python under ``/root``)
    are re-mounted at the same path under a tmpfs that hides everything else of their parent;
  * a fresh uid/gid of its own (``UID_BASE`` + the jail's pid: no two live sandboxes share one)
    with no supplementary groups and ``no_new_privs``: it can write only its tmpfs folders;
  * rlimits: CPU seconds, address space, file size, open files, processes (2: itself and at most
    one more thread or process), no core files;
  * killed with its parent (``PR_SET_PDEATHSIG``); when its PID namespace's first process dies,
    the kernel kills every process left in it.
Without root: the rlimits, a temporary working folder (not a jail: other files of the user stay
writable), and a network namespace if unprivileged user namespaces are allowed.
"""
from __future__ import annotations

import ctypes
import json
import os
import resource
import signal
import sys

CLONE_NEWNS, CLONE_NEWUTS, CLONE_NEWIPC = 0x00020000, 0x04000000, 0x08000000
CLONE_NEWUSER, CLONE_NEWPID, CLONE_NEWNET = 0x10000000, 0x20000000, 0x40000000
MS_RDONLY, MS_NOSUID, MS_NODEV, MS_NOEXEC = 1, 2, 4, 8
MS_BIND, MS_MOVE, MS_REC, MS_PRIVATE = 4096, 8192, 16384, 1 << 18
PR_SET_PDEATHSIG, PR_SET_NO_NEW_PRIVS = 1, 38
UID_BASE = 1_000_000

_libc = ctypes.CDLL(None, use_errno=True)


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


HIDDEN = ("/tmp", "/var/tmp", "/dev/shm", "/run/lock", "/run/shm")   # replaced by fresh tmpfs
TMP_INODES = 4096          # files and folders a bot may make in its /tmp
# System V IPC inside the jail's own IPC namespace (the host's limits are unlimited): shared memory
# at most 16 MiB in all, a few segments and queues; the memory cap cannot be got round through shm
IPC_LIMITS = {"kernel/shmmax": 16 << 20, "kernel/shmall": (16 << 20) // 4096, "kernel/shmmni": 8,
              "kernel/msgmni": 8, "kernel/msgmax": 8192, "kernel/msgmnb": 16384, "kernel/sem": "32 256 32 8"}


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
CLONE_NEWUSER = 0x10000000


def _seccomp() -> bool:
    """Load the filter of ``DENIED_SYSCALLS`` (after no_new_privs); False where libseccomp is missing."""
    import ctypes
    import ctypes.util
    name = ctypes.util.find_library("seccomp")
    if name is None:
        return False
    try:
        lib = ctypes.CDLL(name)
    except OSError:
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


def _limit_ipc() -> bool:
    """Set ``IPC_LIMITS`` in the jail's IPC namespace (its /proc/sys is the namespace's own)."""
    try:
        for key, value in IPC_LIMITS.items():
            with open(f"/proc/sys/{key}", "w") as f:
                f.write(str(value))
    except OSError:
        return False
    return True
SYS_OPEN_TREE, SYS_MOVE_MOUNT = 428, 429
OPEN_TREE_CLONE, AT_RECURSIVE, O_CLOEXEC, MOVE_MOUNT_F_EMPTY_PATH, AT_FDCWD = 1, 0x8000, 0o2000000, 4, -100


def _blocked_ancestor(path: str) -> str | None:
    """The highest folder above ``path`` that others cannot enter (or a HIDDEN one it is in)."""
    cur = os.sep
    for p in os.path.abspath(path).split(os.sep)[1:]:
        cur = os.path.join(cur, p)
        if cur in HIDDEN:
            return cur
        try:
            if not os.stat(cur).st_mode & 0o001:
                return cur
        except OSError:
            return None
    return None


def _clone_trees(paths: list[str]) -> tuple[dict[str, int], set[str], list[str]]:
    """Detached copies (open_tree) of the ``paths`` that would be unreachable in the sandbox:
    under a folder others cannot enter (a Python in /root) or under a HIDDEN folder."""
    wanted: dict[str, str] = {}
    for p in paths:
        p = os.path.abspath(p)
        a = _blocked_ancestor(p)
        try:
            readable = os.stat(p).st_mode & (0o005 if os.path.isdir(p) else 0o004)
        except OSError:
            continue
        if a is not None and readable:     # (a folder others cannot read stays out of reach)
            wanted[p] = a
    keep = sorted(wanted, key=len)
    keep = [p for p in keep if not any(p != q and p.startswith(q + os.sep) for q in keep)]
    fds, failed = {}, []
    for p in keep:
        fd = _libc.syscall(SYS_OPEN_TREE, AT_FDCWD, p.encode(), OPEN_TREE_CLONE | AT_RECURSIVE | O_CLOEXEC)
        if fd < 0:
            failed.append(p)
        else:
            fds[p] = fd
    return fds, {wanted[p] for p in fds if wanted[p] not in HIDDEN}, failed


def _place_trees(fds: dict[str, int]) -> list[str]:
    done = []
    for p, fd in fds.items():
        isdir = os.path.isdir(f"/proc/self/fd/{fd}")
        os.makedirs(p if isdir else os.path.dirname(p), mode=0o755, exist_ok=True)
        if not isdir and not os.path.exists(p):
            open(p, "w").close()
        rc = _libc.syscall(SYS_MOVE_MOUNT, fd, b"", AT_FDCWD, p.encode(), MOVE_MOUNT_F_EMPTY_PATH)
        os.close(fd)
        if rc == 0:
            done.append(p)
    return done


def main(argv: list[str]) -> int:
    if "--" not in argv:
        print("usage: jail.py CONFIG_JSON -- CMD...", file=sys.stderr)
        return 2
    sep = argv.index("--")
    cfg = json.loads(argv[0])
    cmd = argv[sep + 1:]
    applied: list[str] = []
    missing: list[str] = []
    try:
        _prctl(PR_SET_PDEATHSIG, signal.SIGKILL)
        applied.append("dies-with-parent")
    except OSError:
        missing.append("dies-with-parent")
    copies, runnable = {}, {}
    for name, src in cfg.get("copy_in", {}).items():   # read now: a source under /tmp is hidden once /tmp is private
        with open(src, "rb") as f:
            copies[name] = f.read()
        runnable[name] = name.endswith((".sh", ".bin")) or os.access(src, os.X_OK)
    root = os.geteuid() == 0 and not cfg.get("no_root_features")
    workdir = cfg.get("fallback_dir") or os.getcwd()
    uid = None
    if root:
        try:
            _unshare(CLONE_NEWNS | CLONE_NEWPID | CLONE_NEWNET | CLONE_NEWIPC | CLONE_NEWUTS)
            applied += ["mount-namespace", "pid-namespace", "no-network", "ipc-namespace"]
        except OSError as exc:
            missing.append(f"namespaces ({exc.strerror})")
            root_ns = False
        else:
            root_ns = True
        if root_ns:
            # the first process of the new PID namespace is our child; we only wait for it
            jail_pid = os.getpid()
            pid = os.fork()
            if pid:
                for fd in (0, 1):
                    os.close(fd)
                while True:
                    try:
                        _, status = os.waitpid(pid, 0)
                        break
                    except ChildProcessError:
                        return 1
                    except InterruptedError:
                        continue
                return os.waitstatus_to_exitcode(status) & 0xFF
            try:
                _mount("none", "/", None, MS_REC | MS_PRIVATE)
                fds, ancestors, failed = _clone_trees(cfg.get("expose", []))
                # size= caps the bytes, nr_inodes= the files (each costs host kernel memory too)
                size = f"size={int(cfg.get('disk_mb', 64))}m,nr_inodes={TMP_INODES}"
                _mount("tmpfs", "/tmp", "tmpfs", MS_NOSUID | MS_NODEV, f"mode=1777,{size}")
                for extra in HIDDEN[1:]:
                    if os.path.isdir(extra) and not os.path.islink(extra):
                        _mount("tmpfs", extra, "tmpfs", MS_NOSUID | MS_NODEV | MS_NOEXEC,
                               "mode=0755,size=1m,nr_inodes=64")
                for ancestor in sorted(ancestors):   # hide the rest of e.g. /root
                    _mount("tmpfs", ancestor, "tmpfs", MS_NOSUID | MS_NODEV, "mode=0755,size=1m,nr_inodes=64")
                _mount("proc", "/proc", "proc", MS_NOSUID | MS_NODEV | MS_NOEXEC)
                if _limit_ipc():
                    applied.append("ipc-limits")
                else:
                    missing.append("ipc-limits")
                exposed = _place_trees(fds)
                if exposed:
                    applied.append("exposed:" + ",".join(exposed))
                if failed:
                    missing.append("exposed:" + ",".join(failed))
                workdir = "/tmp/sandbox"
                os.makedirs(workdir, mode=0o700)
                applied.append("private-tmp")
                uid = UID_BASE + jail_pid
            except OSError as exc:
                print(f"jail: {exc}", file=sys.stderr)
                return 111
    elif not cfg.get("no_root_features"):
        try:
            _unshare(CLONE_NEWUSER | CLONE_NEWNET)
            applied.append("no-network")
        except OSError:
            missing.append("no-network (no user namespaces)")
    if uid is None:
        missing.append("own-uid (not root)" if not root else "own-uid")
        missing.append("write-protection (not root)" if not root else "write-protection")
    for name, data in copies.items():
        p = os.path.join(workdir, name)
        with open(p, "wb") as f:
            f.write(data)
        os.chmod(p, 0o755 if runnable[name] else 0o644)
    lim = cfg.get("limits", {})
    for key, res in (("cpu_s", resource.RLIMIT_CPU), ("as_bytes", resource.RLIMIT_AS),
                     ("fsize_bytes", resource.RLIMIT_FSIZE), ("nofile", resource.RLIMIT_NOFILE),
                     ("core", resource.RLIMIT_CORE)):
        v = lim.get(key)
        if v is None:
            continue
        try:
            hard = v + 1 if key == "cpu_s" else v   # SIGXCPU at the soft limit, SIGKILL a second later
            resource.setrlimit(res, (v, hard))
            applied.append(f"rlimit-{key}")
        except (ValueError, OSError):
            missing.append(f"rlimit-{key}")
    if uid is not None:
        try:
            os.chown(workdir, uid, uid)
            for name in copies:
                os.chown(os.path.join(workdir, name), uid, uid)
            if lim.get("nproc") is not None:
                resource.setrlimit(resource.RLIMIT_NPROC, (lim["nproc"], lim["nproc"]))
                applied.append("rlimit-nproc")
            os.setgroups([])
            os.setgid(uid)
            os.setuid(uid)
            applied += ["own-uid", "write-protection"]
        except OSError as exc:
            print(f"jail: cannot drop privileges: {exc}", file=sys.stderr)
            return 111
    else:
        missing.append("rlimit-nproc (shared uid)")
    try:
        _prctl(PR_SET_NO_NEW_PRIVS, 1)
        applied.append("no-new-privs")
        _prctl(PR_SET_PDEATHSIG, signal.SIGKILL)   # cleared by the uid change: set it again
    except OSError:
        missing.append("no-new-privs")
    if _seccomp():
        applied.append("seccomp")
    else:
        missing.append("seccomp (no libseccomp)")
    os.chdir(workdir)
    env = dict(cfg.get("env", {}))
    env.update(HOME=workdir, TMPDIR=workdir)
    os.closerange(3, 65536)
    report = {"type": "jail", "applied": applied, "missing": missing, "workdir": workdir,
              "uid": os.getuid()}
    os.write(1, (json.dumps(report) + "\n").encode())
    cmd = [c.replace("{workdir}", workdir) for c in cmd]
    try:
        os.execve(cmd[0], cmd, env)
    except OSError as exc:
        print(f"jail: cannot start {cmd[0]}: {exc.strerror}", file=sys.stderr)
        return 127


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
