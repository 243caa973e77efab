"""Runner backends: play battle specs in worker processes (local) or as Ray tasks (scale-out).

Both call the same ``play`` function, so the same seed gives the same tables on either. The local
backend keeps its own small pool of worker processes so that it knows which battle each worker
holds: a worker that dies (a crash of the interpreter, ``os._exit``, the OOM killer) or overruns
``battle_timeout`` is replaced; a battle whose worker died is re-run, up to ``max_attempts`` tries
in all, while one that overran the timeout is recorded as failed at once (a hang repeats).

Starting a worker costs about half a second of imports. A program that runs many tournaments in
one process (a notebook, a test suite) can keep the idle workers between them: inside
``with warm_workers():`` a finished run leaves its workers waiting for the next run, which takes
them instead of starting its own. Only a worker that ran nothing but robozoo's own bots and
sandboxed plugins is kept (code played in-process could leave state that ``robozoo.bots.hygiene``
does not cover), and only a run that would start it the same way (the same environment variables,
working folder, import path and arguments) takes it; results are the same either way.
"""
from __future__ import annotations

import contextlib
import multiprocessing as mp
import os
import signal
import sys
import time
from collections import deque
from dataclasses import dataclass
from multiprocessing.connection import wait
from typing import Callable, Iterable, Protocol, Sequence

from robozoo.arena.results import BattleResult
from robozoo.tournament.schedule import BattleSpec, Settings

BACKENDS = ("local", "ray")
# Workers run with a fixed string-hash seed, so a bot that iterates a set of strings behaves the
# same in every worker and every run (the tables must not depend on which process ran a battle).
WORKER_HASH_SEED = "0"


@dataclass
class Outcome:
    """What became of one battle: its result, or why it was given up on."""

    spec: BattleSpec
    result: BattleResult | None
    attempts: int
    wall_s: float
    error: str | None = None
    replay: bytes | None = None     # the battle's replay file (robozoo.arena.replay), with --record


OnOutcome = Callable[[Outcome], None]


class Runner(Protocol):
    def run(self, specs: Iterable[BattleSpec], settings: Settings, on_outcome: OnOutcome) -> None: ...


def relabel(result: BattleResult, labels: Iterable[str]) -> BattleResult:
    """Rename the arena's robot names to tournament labels, by start position."""
    labels = list(labels)
    if len(labels) != len(result.names):
        raise RuntimeError(f"battle returned {len(result.names)} robots for {len(labels)} bots")
    m = dict(zip(result.names, labels))
    d = result.as_dict()
    d["names"] = labels
    d["crashes"] = {m[k]: v for k, v in d["crashes"].items() if k in m}
    d["skipped_turns"] = {m[k]: v for k, v in d["skipped_turns"].items() if k in m}
    for key in ("console", "errors"):
        if key in d:
            d[key] = {m[k]: v for k, v in d[key].items() if k in m}
    for r in d["rounds"]:
        r["survivors"] = [m[n] for n in r["survivors"]]
        r["scores"] = {m[n]: s for n, s in r["scores"].items()}
    return BattleResult.from_dict(d)


def play(spec_d: dict, settings_d: dict) -> tuple[dict, float]:
    """Play one battle (in whatever process runs it); returns the relabelled result as a dict.

    The process's shared state (rule constants, handler tables, the engine's methods, ...) is
    put back after the battle (``robozoo.bots.hygiene``), so an in-process bot cannot change the next one.
    """
    from robozoo.bots import hygiene
    from robozoo.bots.battle import run_battle

    base = hygiene.baseline()
    spec = BattleSpec.from_dict(spec_d)
    settings_d = dict(settings_d)
    recorder = None
    if settings_d.pop("record", False):        # --record: keep a replay (robozoo.tournament.replay)
        from robozoo.arena.replay import Recorder
        recorder = Recorder({"labels": list(spec.labels), "seed": spec.seed, "battle": spec.index})
    t0 = time.perf_counter()
    try:
        res = run_battle(list(spec.bots), seed=spec.seed, **settings_d,
                         **({"on_tick": recorder} if recorder is not None else {}))
        out = relabel(res, spec.labels).as_dict()
        if recorder is not None:
            out["replay"] = recorder.replay().to_bytes()
    finally:
        base.restore()
    wall = time.perf_counter() - t0
    return out, wall


def must_retire() -> bool:
    """After a battle: this worker cannot be made clean again (a thread left running, or state
    that would not restore), so it must exit and be replaced."""
    from robozoo.bots import hygiene
    base = hygiene.baseline()
    return bool(base.threads_left() or base.restore())


def _one_line(exc: BaseException) -> str:
    text = str(exc).strip().splitlines()
    return f"{type(exc).__name__}: {text[0] if text else ''}".rstrip(": ")


# -- local process pool -----------------------------------------------------------------------
def _die_with_parent() -> None:
    """Ask Linux to SIGTERM this worker when the tournament process dies (even by kill -9)."""
    if sys.platform.startswith("linux"):
        try:
            import ctypes
            ctypes.CDLL("libc.so.6", use_errno=True).prctl(1, signal.SIGTERM)   # PR_SET_PDEATHSIG
        except (OSError, AttributeError):
            pass


# The RL envs and the drawing code play no part in a tournament battle (a bot that patches them
# changes no later battle), and they pull in pettingzoo and OpenCV: a worker leaves them out.
_NOT_IN_BATTLES = ("robozoo.arena.pettingzoo_env", "robozoo.arena.wrappers", "robozoo.arena.render",
                   "robozoo.arena.replay_video", "robozoo.arena.replay_html", "robozoo.bots.envs")


def _prepare_worker() -> None:
    """Import the engine and every built-in bot before any battle, then record the baseline that
    ``play`` restores after each battle (``robozoo.bots.hygiene``)."""
    import importlib
    import pkgutil

    from robozoo import arena
    from robozoo import bots
    from robozoo.bots import hygiene
    from robozoo.bots.table import BY_NAME
    # every module of the engine and the bot API (the tournament's modules that play a part here
    # are imported already), so the baseline holds them as they were imported: a module first
    # imported by a bot could be patched before it is recorded
    names = [m.name for pkg in (arena, bots)
             for m in pkgutil.walk_packages(pkg.__path__, pkg.__name__ + ".")
             if not m.name.startswith(("robozoo.bots.standard.", "robozoo.bots.community.", *_NOT_IN_BATTLES))]
    names += [row.target.split(":", 1)[0] for row in BY_NAME.values()]
    for name in names:
        try:
            importlib.import_module(name)
        except Exception:
            pass
    hygiene.baseline()


def _worker_main(conn) -> None:
    _die_with_parent()
    signal.signal(signal.SIGINT, signal.SIG_IGN)    # Ctrl-C is the parent's to handle
    _prepare_worker()
    while True:
        try:
            msg = conn.recv()
        except (EOFError, OSError):
            return
        if msg is None:
            return
        spec_d, settings_d = msg
        try:
            out = ("ok", play(spec_d, settings_d))
        except BaseException as exc:   # a battle that cannot be played is reported, never fatal
            out = ("error", _one_line(exc))
        try:
            retire = must_retire()
        except BaseException:
            retire = True
        try:
            conn.send(out + (("retire",) if retire else ()))
        except (BrokenPipeError, OSError):
            return
        if retire:
            os._exit(0)


class _Worker:
    def __init__(self, ctx):
        self.conn, child = ctx.Pipe()
        self.proc = ctx.Process(target=_worker_main, args=(child,), daemon=True)
        saved = os.environ.get("PYTHONHASHSEED")
        os.environ["PYTHONHASHSEED"] = WORKER_HASH_SEED
        try:
            self.proc.start()
        finally:
            if saved is None:
                os.environ.pop("PYTHONHASHSEED", None)
            else:
                os.environ["PYTHONHASHSEED"] = saved
        child.close()
        self.spec: BattleSpec | None = None
        self.started = 0.0
        self.in_process_plugins = False     # it played code from outside robozoo in its own process

    def give(self, spec: BattleSpec, battle_kwargs: dict) -> None:
        self.spec, self.started = spec, time.perf_counter()
        if not self.in_process_plugins:
            from robozoo.bots.battle import sandboxed
            from robozoo.bots.registry import is_plugin
            isolate, trusted = battle_kwargs.get("isolate", True), battle_kwargs.get("trusted", ())
            self.in_process_plugins = any(is_plugin(b) and not sandboxed(b, isolate, trusted) for b in spec.bots)
        self.conn.send((spec.as_dict(), battle_kwargs))

    def stop(self) -> None:
        try:
            self.conn.send(None)
        except (BrokenPipeError, OSError):
            pass
        self.proc.join(timeout=2)
        if self.proc.is_alive():
            self.proc.kill()
            self.proc.join()
        self.conn.close()

    def kill(self) -> None:
        from robozoo.bots.sandbox import sweep
        self.proc.kill()
        self.proc.join()
        self.conn.close()
        sweep(self.proc.pid)          # its sandboxes' processes and files (logs) go with it


# the idle workers kept by ``warm_workers`` (None outside it), each with the key it was started under
_WARM: list[tuple[tuple, _Worker]] | None = None
_WARM_MAX = max(2, os.cpu_count() or 1)
_IGNORED_ENV: frozenset[str] = frozenset()     # environment variables the start key leaves out


def _start_key() -> tuple:
    """What a spawned worker takes from this process when it starts (less the environment
    variables ``warm_workers`` was told no worker reads)."""
    main = sys.modules.get("__main__")
    env = tuple(sorted(kv for kv in os.environ.items() if kv[0] not in _IGNORED_ENV))
    return (os.getcwd(), tuple(sys.path), env, tuple(sys.argv), getattr(main, "__file__", None))


@contextlib.contextmanager
def warm_workers(ignore_env: Sequence[str] = ()):
    """Keep the local runner's idle workers between the runs inside the block (see the module's
    docstring); they are stopped when the outermost block ends. ``ignore_env``: environment
    variables that may change from run to run without a new worker, because no worker reads them
    (the outermost block's count)."""
    global _WARM, _IGNORED_ENV
    outer = _WARM is not None
    if not outer:
        _WARM, _IGNORED_ENV = [], frozenset(ignore_env)
    try:
        yield
    finally:
        if not outer:
            idle, _WARM, _IGNORED_ENV = _WARM, None, frozenset()
            for _, w in idle:
                w.stop()


def _take_worker(ctx, key: tuple) -> _Worker:
    """An idle worker started under ``key`` (``warm_workers``), else a new one."""
    if _WARM:
        for i, (k, w) in enumerate(_WARM):
            if k == key:
                del _WARM[i]
                if w.proc.is_alive():
                    return w
                w.stop()
                break
    return _Worker(ctx)


class LocalRunner:
    """A pool of ``workers`` processes (spawned), one battle each at a time."""

    def __init__(self, workers: int | None = None, max_attempts: int = 3,
                 battle_timeout: float | None = None):
        self.workers = max(1, workers or os.cpu_count() or 1)
        self.max_attempts = max_attempts
        self.battle_timeout = battle_timeout
        self.worker_deaths = 0

    def run(self, specs: Iterable[BattleSpec], settings: Settings, on_outcome: OnOutcome) -> None:
        queue = deque(specs)
        if not queue:
            return
        ctx = mp.get_context("spawn")
        key = _start_key()
        attempts: dict[int, int] = {}
        pool = [_take_worker(ctx, key) for _ in range(min(self.workers, len(queue)))]
        finished = False
        try:
            while queue or any(w.spec is not None for w in pool):
                for w in pool:
                    if w.spec is None and queue:
                        spec = queue.popleft()
                        attempts[spec.index] = attempts.get(spec.index, 0) + 1
                        w.give(spec, _battle_kwargs(self, settings))
                busy = [w for w in pool if w.spec is not None]
                timeout = None
                if self.battle_timeout:
                    now = time.perf_counter()
                    timeout = max(0.0, min(w.started + self.battle_timeout - now for w in busy))
                wait([w.conn for w in busy] + [w.proc.sentinel for w in busy], timeout=timeout)
                for i, w in enumerate(pool):
                    if w.spec is None:
                        continue
                    spec, msg, why = w.spec, None, None
                    if w.conn.poll():
                        try:
                            msg = w.conn.recv()
                        except (EOFError, OSError):
                            why = "its worker process died"
                    elif not w.proc.is_alive():
                        why = f"its worker process died (exit code {w.proc.exitcode})"
                    elif self.battle_timeout and time.perf_counter() - w.started > self.battle_timeout:
                        why = f"it ran past the battle timeout of {self.battle_timeout:g} s"
                    else:
                        continue
                    wall = time.perf_counter() - w.started
                    if msg is not None:
                        w.spec = None
                        kind, payload = msg[0], msg[1]
                        if msg[2:] == ("retire",):     # it could not be cleaned: a fresh one takes over
                            w.stop()
                            pool[i] = _Worker(ctx)
                        if kind == "ok":
                            result, wall = payload
                            replay = result.pop("replay", None)
                            on_outcome(Outcome(spec, BattleResult.from_dict(result), attempts[spec.index], wall,
                                               replay=replay))
                        else:
                            on_outcome(Outcome(spec, None, attempts[spec.index], wall, payload))
                        continue
                    # the worker is gone or stuck: replace it and re-run (or give up on) its battle
                    self.worker_deaths += 1
                    w.kill()
                    pool[i] = _Worker(ctx)
                    timed_out = why.startswith("it ran past")
                    if not timed_out and attempts[spec.index] < self.max_attempts:
                        queue.appendleft(spec)
                    else:
                        on_outcome(Outcome(spec, None, attempts[spec.index], wall,
                                           f"gave up after {attempts[spec.index]} tries: {why}"))
            finished = True
        finally:
            for w in pool:
                if w.spec is not None:
                    w.kill()
                elif finished and _WARM is not None and not w.in_process_plugins and w.proc.is_alive():
                    _WARM.append((key, w))
                    while len(_WARM) > _WARM_MAX:        # the oldest goes
                        _WARM.pop(0)[1].stop()
                else:
                    w.stop()


# -- Ray ------------------------------------------------------------------------------------------
class RayRunner:
    """The same battles as Ray tasks; Ray re-runs a task whose worker dies (``max_retries``)."""

    def __init__(self, workers: int | None = None, max_attempts: int = 3,
                 battle_timeout: float | None = None, address: str | None = None):
        self.workers = max(1, workers or os.cpu_count() or 1)
        self.max_attempts = max_attempts
        self.battle_timeout = battle_timeout
        self.address = address
        self.worker_deaths = 0

    def run(self, specs: Iterable[BattleSpec], settings: Settings, on_outcome: OnOutcome) -> None:
        try:
            import ray
        except ImportError:
            raise RuntimeError("the ray backend needs Ray: pip install 'robozoo[ray]'") from None
        specs = list(specs)
        if not specs:
            return
        root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
        started_here = not ray.is_initialized()
        # the workers' hash seed: a local cluster started here inherits it from this process's
        # environment (given only while its processes start); a cluster elsewhere gets it as a
        # runtime env, which costs each run about a second more
        runtime_env = {"env_vars": {"PYTHONHASHSEED": WORKER_HASH_SEED}}
        if started_here:
            os.environ["PYTHONPATH"] = os.pathsep.join(
                p for p in (root, os.environ.get("PYTHONPATH", "")) if p)
            kwargs = dict(include_dashboard=False, log_to_driver=False, configure_logging=False)
            if self.address:
                ray.init(address=self.address, **kwargs)
            else:
                own_seed = os.environ.get("PYTHONHASHSEED")
                os.environ["PYTHONHASHSEED"] = WORKER_HASH_SEED
                try:
                    ray.init(num_cpus=self.workers, **kwargs)
                finally:
                    if own_seed is None:
                        os.environ.pop("PYTHONHASHSEED", None)
                    else:
                        os.environ["PYTHONHASHSEED"] = own_seed
                runtime_env = None
        try:
            task = ray.remote(max_retries=self.max_attempts - 1, num_cpus=1,
                              **({"runtime_env": runtime_env} if runtime_env else {}))(play)
            settings_d = _battle_kwargs(self, settings)
            refs = {}
            t0 = {}
            for spec in specs:
                ref = task.remote(spec.as_dict(), settings_d)
                refs[ref] = spec
                t0[ref] = time.perf_counter()
            while refs:
                ready, _ = ray.wait(list(refs), num_returns=1,
                                    timeout=5.0 if self.battle_timeout else None)
                if not ready and self.battle_timeout:
                    now = time.perf_counter()
                    for ref in [r for r in refs if now - t0[r] > self.battle_timeout * self.max_attempts]:
                        ray.cancel(ref, force=True)
                    continue
                for ref in ready:
                    spec = refs.pop(ref)
                    try:
                        result, wall = ray.get(ref)
                        replay = result.pop("replay", None)
                        on_outcome(Outcome(spec, BattleResult.from_dict(result), 1, wall, replay=replay))
                    except ray.exceptions.RayTaskError as exc:
                        on_outcome(Outcome(spec, None, 1, 0.0, _one_line(exc.cause or exc)))
                    except (ray.exceptions.WorkerCrashedError, ray.exceptions.TaskCancelledError) as exc:
                        self.worker_deaths += 1
                        on_outcome(Outcome(spec, None, self.max_attempts, 0.0,
                                           f"gave up after {self.max_attempts} tries: {_one_line(exc)}"))
        finally:
            if started_here:
                ray.shutdown()


def make_runner(backend: str, workers: int | None, max_attempts: int = 3,
                battle_timeout: float | None = None, isolation: dict | None = None) -> Runner:
    """``isolation``: ``{"isolate": bool, "trusted": [names]}`` for ``run_battle`` (which plugins
    run sandboxed); it does not change results, so it is not part of the tournament's id."""
    if backend == "local":
        r = LocalRunner(workers, max_attempts, battle_timeout)
    elif backend == "ray":
        r = RayRunner(workers, max_attempts, battle_timeout)
    else:
        raise ValueError(f"unknown backend '{backend}'; choose one of: {', '.join(BACKENDS)}")
    r.isolation = dict(isolation or {})
    return r


def _battle_kwargs(runner, settings: Settings) -> dict:
    record = {"record": True} if getattr(runner, "record", False) else {}   # not part of the id either
    return {**settings.battle_kwargs(), **getattr(runner, "isolation", {}), **record}
