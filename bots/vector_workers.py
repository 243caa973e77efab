"""The vector env's worker processes: each steps a contiguous share of the envs, in shared memory.

``ArenaVectorEnv(num_workers=k)`` starts ``k`` fresh interpreters (``python -m
robozoo.bots.vector_workers``, which connect back over an authenticated unix socket), so neither a
parent that has loaded torch or threads nor a script without an ``if __name__ == "__main__"``
guard is a problem. Each builds an ``ArenaVectorEnv`` of its share with
``num_workers=1`` and steps it when told; actions, observations, rewards, terminations,
truncations and the episode statistics travel through ``multiprocessing.shared_memory`` arrays,
and the pipe to each worker carries only a one-word command and its answer. An env plays the same
battles whatever the split (its later battles' seeds come from its own generator). A worker's
error ends the step with a one-line ``RuntimeError`` naming the worker and the error; closing
the env (or losing it) stops the workers and frees the memory.
"""
from __future__ import annotations

import gc
import os
import secrets
import subprocess
import sys
import tempfile
import weakref
from multiprocessing import resource_tracker, shared_memory
from multiprocessing.connection import Client, Listener

import numpy as np

OBS = 33
_FIELDS = {            # name -> (dtype, shape after num_envs)
    "obs": (np.float32, (OBS,)), "rewards": (np.float64, ()), "terminated": (np.bool_, ()),
    "truncated": (np.bool_, ()), "done": (np.bool_, ()), "r": (np.float64, ()), "l": (np.int64, ()),
    "t": (np.int64, ()), "won": (np.bool_, ()), "final_obs": (np.float32, (OBS,)), "final": (np.bool_, ()),
    "box": (np.float64, (6,)), "discrete": (np.int64, ()),
}


def _arrays(n: int, blocks: dict | None = None) -> tuple[dict, dict]:
    """The shared arrays for ``n`` envs: new blocks, or the ones named in ``blocks``."""
    arrays, owned = {}, {}
    for name, (dtype, shape) in _FIELDS.items():
        size = int(np.dtype(dtype).itemsize * n * int(np.prod(shape, dtype=np.int64)))
        if blocks is None:
            shm = shared_memory.SharedMemory(create=True, size=max(size, 1))
        else:
            shm = shared_memory.SharedMemory(name=blocks[name])
            resource_tracker.unregister(shm._name, "shared_memory")   # the parent owns (and unlinks) it
        owned[name] = shm
        arrays[name] = np.ndarray((n, *shape), dtype=dtype, buffer=shm.buf)
    return arrays, owned


def _worker(conn) -> None:
    from robozoo.bots.vector_env import ArenaVectorEnv
    kwargs, lo, hi, n, blocks, discrete = conn.recv()
    arrays, owned = _arrays(n, blocks)
    a = {k: v[lo:hi] for k, v in arrays.items()}
    try:
        env = ArenaVectorEnv(num_envs=hi - lo, copy=False, **kwargs)
        same_step = env.autoreset_mode.value == "SameStep"
        conn.send(("ready", None))
        while True:
            cmd, arg = conn.recv()
            try:
                if cmd == "reset":
                    obs, _ = env.reset(seed=arg)
                    a["obs"][:] = obs
                elif cmd == "step":
                    gc.disable()                         # as ArenaVectorEnv.step does
                    try:
                        values = a["box"] if env.core == "batch" else (a["discrete"] if discrete else a["box"]).tolist()
                        obs, rew, term, trunc, infos = env.step_values(values)
                    finally:
                        gc.enable()
                    a["obs"][:], a["rewards"][:], a["terminated"][:], a["truncated"][:] = obs, rew, term, trunc
                    done = term | trunc
                    a["done"][:] = done
                    if done.any():
                        ep = infos["episode"]
                        a["r"][:], a["l"][:], a["t"][:], a["won"][:] = ep["r"], ep["l"], ep["t"], ep["won"]
                    if same_step:
                        a["final"][:] = False
                        for i in np.flatnonzero(infos.get("_final_obs", ())):
                            a["final_obs"][i], a["final"][i] = infos["final_obs"][i], True
                elif cmd == "close":
                    break
                conn.send(("ok", None))
            except Exception as exc:      # noqa: BLE001 - the parent reports it in one line
                conn.send(("error", f"{type(exc).__name__}: {exc}"))
    except Exception as exc:              # noqa: BLE001
        conn.send(("error", f"{type(exc).__name__}: {exc}"))
    finally:
        for shm in owned.values():
            shm.close()
        conn.close()


def _stop(procs, conns, owned, folder) -> None:
    for c in conns:
        try:
            c.send(("close", None))
        except (OSError, ValueError):
            pass
    for p in procs:
        try:
            p.wait(timeout=5)
        except subprocess.TimeoutExpired:
            p.kill()
            p.wait()
    for c in conns:
        c.close()
    try:
        os.rmdir(folder)
    except OSError:
        pass
    for shm in owned.values():
        shm.close()
        try:
            shm.unlink()
        except FileNotFoundError:
            pass


class WorkerPool:
    """``workers`` processes stepping ``n`` envs built from ``kwargs`` (see the module docstring)."""

    def __init__(self, n: int, workers: int, kwargs: dict, discrete: bool):
        self.n, self.discrete = n, discrete
        self.arrays, owned = _arrays(n)
        blocks = {k: shm.name for k, shm in owned.items()}
        bounds = np.linspace(0, n, workers + 1).round().astype(int)
        self.slices = [(int(bounds[w]), int(bounds[w + 1])) for w in range(workers)]
        folder = tempfile.mkdtemp(prefix="robozoo-vector-")
        address = os.path.join(folder, "socket")
        key = secrets.token_bytes(32)
        self.conns, procs = [], []
        with Listener(address, family="AF_UNIX", authkey=key) as listener:
            for _ in self.slices:
                procs.append(subprocess.Popen([sys.executable, "-m", "robozoo.bots.vector_workers", address],
                                              stdin=subprocess.PIPE))
                procs[-1].stdin.write(key.hex().encode() + b"\n")
                procs[-1].stdin.close()
            self._finalizer = weakref.finalize(self, _stop, procs, self.conns, owned, folder)
            for (lo, hi), proc in zip(self.slices, procs):
                conn = listener.accept()
                conn.send((kwargs, lo, hi, n, blocks, discrete))
                self.conns.append(conn)
        self._wait("start")

    def _wait(self, what: str) -> None:
        errors = []
        for w, c in enumerate(self.conns):
            try:
                kind, text = c.recv()
            except EOFError:
                kind, text = "error", "the worker process died"
            if kind == "error":
                errors.append(f"worker {w}: {text}")
        if errors:
            raise RuntimeError(f"the vector env's {what} failed in {'; '.join(errors)}")

    def _all(self, cmd: str, args=None) -> None:
        for w, c in enumerate(self.conns):
            c.send((cmd, None if args is None else args[w]))
        self._wait(cmd)

    def reset(self, seeds: list[int]) -> np.ndarray:
        self._all("reset", [seeds[lo:hi] for lo, hi in self.slices])
        return self.arrays["obs"]

    def step(self, values: np.ndarray):
        a = self.arrays
        a["discrete" if self.discrete else "box"][:] = values
        self._all("step")
        done = a["done"]
        infos: dict = {}
        if done.any():
            infos["episode"] = {"r": np.where(done, a["r"], 0.0), "l": np.where(done, a["l"], 0),
                                "t": np.where(done, a["t"], 0), "won": done & a["won"]}
            infos["_episode"] = done.copy()
            final = a["final"]
            if final.any():
                out = np.full(self.n, None, dtype=object)
                for i in np.flatnonzero(final):
                    out[i] = a["final_obs"][i].copy()
                infos["final_obs"], infos["_final_obs"] = out, final.copy()
        return a["obs"], a["rewards"], a["terminated"].copy(), a["truncated"].copy(), infos

    def close(self) -> None:
        self._finalizer()


if __name__ == "__main__":
    _worker(Client(sys.argv[1], family="AF_UNIX", authkey=bytes.fromhex(sys.stdin.readline().strip())))
