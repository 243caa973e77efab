"""Benchmark the RL environments: steps/s beside PettingZoo's performance_benchmark, and rendering.

    python -m tools.env_bench                  # everything (about 20 s)
    python -m tools.env_bench --seconds 1      # shorter runs of the own measurements
    python -m tools.env_bench --vector         # the vector env beside the Gym env and CartPole (about 5 min)
    python -m tools.env_bench --vector --plot curve.png   # ... and its steps/s against its arenas, drawn

Printed: PettingZoo's ``performance_benchmark`` on the AEC env (its own 5 s loop and output),
the parallel env's steps/s and ticks/s with random actions (2 agents; 1 agent against Walls),
the Gymnasium env's steps/s with the paper's blocking actions and with the tactics, and
``render()`` frames/s to ``rgb_array`` at 400x300 (``render_scale=0.5``) and 800x600.

``--vector``: agent steps/s of the batched vector env (``gymnasium.make_vec(...,
vectorization_mode="vector_entry_point")``, one-tick normalized Box steps, the Box(33)
observation, against Walls): its batch core (C, Walls played natively) at 1, 16, 64, 256, 1,024 and
4,096 arenas in one thread, in two threads of one process and split between two worker processes, and
its loop core (the engine's round loop, Walls's own Python code) at 1, 64, 1,024 and 4,096 arenas in
one and two processes, beside today's Gym env alone and under Gymnasium's ``AsyncVectorEnv`` (2
processes), and Gymnasium's ``CartPole-v1`` through ``make_vec`` in both its vectorization modes;
each row's ratio to the Gym env and to CartPole alone. Every row's random actions are drawn before
its clock starts and cycled (Gymnasium's ``Box.sample`` costs more than a step of the env). Run it
with nothing else running.
"""
from __future__ import annotations

import argparse
import contextlib
import io
import time


def _timed(fn, seconds: float) -> tuple[int, float, int]:
    """Run ``fn()`` (returns ticks done) until ``seconds`` pass: (calls, elapsed, ticks)."""
    n = ticks = 0
    start = time.perf_counter()
    while True:
        ticks += fn()
        n += 1
        elapsed = time.perf_counter() - start
        if elapsed >= seconds:
            return n, elapsed, ticks


def parallel_rate(seconds: float, **kwargs) -> tuple[float, float]:
    from robozoo import arena
    from robozoo.bots.envs import parallel_env
    env = parallel_env(**kwargs) if kwargs.get("opponents") else arena.parallel_env(**kwargs)
    env.reset(seed=0)
    drawn = {a: _drawn(env.action_space(a)) for a in env.possible_agents}
    k = [0]

    def step() -> int:
        if not env.agents:
            env.reset()
        t = env.arena.time
        env.step({a: drawn[a][k[0] & 63] for a in env.agents})
        k[0] += 1
        return env.arena.time - t if env.arena.time >= t else env.arena.time

    n, elapsed, ticks = _timed(step, seconds)
    return n / elapsed, ticks / elapsed


def _drawn(space, n: int = 64) -> list:
    """``n`` random actions of ``space``, drawn before the clock starts and then cycled: Gymnasium's
    ``Box.sample`` alone takes about 60 us a call here, more than a step of the env (the vector
    rows cycle pre-drawn actions the same way)."""
    space.seed(0)
    return [space.sample() for _ in range(n)]


def gym_rate(seconds: float, **kwargs) -> tuple[float, float]:
    from robozoo.bots.envs import ArenaEnv
    env = ArenaEnv(**kwargs)
    env.reset(seed=0)
    actions, k = _drawn(env.action_space), [0]

    def step() -> int:
        _, _, term, trunc, info = env.step(actions[k[0] & 63])
        k[0] += 1
        if term or trunc:
            env.reset()
        return len(info["ticks"])

    n, elapsed, ticks = _timed(step, seconds)
    return n / elapsed, ticks / elapsed


def render_rate(seconds: float, scale: float) -> tuple[float, tuple[int, int]]:
    from robozoo import arena
    env = arena.parallel_env(render_mode="rgb_array", render_scale=scale)
    env.reset(seed=1)
    for _ in range(40):
        env.step({a: env.action_space(a).sample() for a in env.agents})
    frame = env.render()

    def draw() -> int:
        env.render()
        return 0

    n, elapsed, _ = _timed(draw, seconds)
    return n / elapsed, frame.shape[:2]


def pettingzoo_benchmark() -> str:
    from robozoo import arena
    from pettingzoo.test import performance_benchmark
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        performance_benchmark(arena.env())
    return " | ".join(line.strip() for line in out.getvalue().splitlines() if "per second" in line)


def _batch_rate(env, seconds: float) -> float:
    """Agent steps/s of a Gymnasium vector env with random actions (a few batches, cycled)."""
    env.reset(seed=0)
    env.action_space.seed(0)
    actions = [env.action_space.sample() for _ in range(8)]
    warm = time.perf_counter()
    while time.perf_counter() - warm < min(seconds, 2.0):   # past the rounds' first ticks
        env.step(actions[0])
    n, start = 0, time.perf_counter()
    while True:
        env.step(actions[n % 8])
        n += 1
        elapsed = time.perf_counter() - start
        if elapsed >= seconds:
            env.close()
            return n * env.num_envs / elapsed


def vector_rows(seconds: float) -> list[tuple[str, float]]:
    import gymnasium
    import robozoo  # noqa: F401  (registers robozoo/Arena-v0)
    arena = dict(opponent="walls", action_type="normalized")
    rows = [("CartPole-v1, one env", gym_rate_cartpole(seconds)),
            ("CartPole-v1, make_vec sync, 64 envs",
             _batch_rate(gymnasium.make_vec("CartPole-v1", 64, vectorization_mode="sync"), seconds)),
            ("CartPole-v1, make_vec vector_entry_point, 1024 envs",
             _batch_rate(gymnasium.make_vec("CartPole-v1", 1024, vectorization_mode="vector_entry_point"), seconds)),
            ("robozoo Gym env, one env", gym_rate(seconds, **arena)[0]),
            ("robozoo Gym env, AsyncVectorEnv, 2 envs (2 processes)",
             _batch_rate(gymnasium.make_vec("robozoo/Arena-v0", 2, vectorization_mode="async",
                                            vector_kwargs={"shared_memory": True}, **arena), seconds))]
    # the batch core (C, native Walls): one thread, two threads in one process, two worker processes;
    # the loop core (the engine's round loop, Walls's Python code): one and two processes
    kinds = [("batch", dict(num_threads=1), "1 thread"), ("batch", dict(num_threads=2), "2 threads"),
             ("batch", dict(num_workers=2), "2 processes"),
             ("loop", dict(num_workers=1), "1 process"), ("loop", dict(num_workers=2), "2 processes")]
    for core, kw, how in kinds:
        for n in ((1, 16, 64, 256, 1024, 4096) if core == "batch" else (1, 64, 1024, 4096)):
            if kw.get("num_workers", 1) > n:
                continue
            env = gymnasium.make_vec("robozoo/Arena-v0", n, vectorization_mode="vector_entry_point",
                                     copy=False, core=core, **kw, **arena)
            rows.append((f"robozoo vector env, {core} core, {n} arenas, {how}", _batch_rate(env, seconds)))
    return rows


def step_breakdown(seconds: float) -> tuple[float, float]:
    """Microseconds per tick of a 1v1 against Walls, played as the vector env plays it (the native
    core, Walls's Python driver): the engine's tick alone, and Walls's driver with its status."""
    from robozoo.arena.commands import Intent
    from robozoo.arena.settings import BattleSettings
    from robozoo.arena.engines import Arena
    from robozoo.bots.driver import BotDriver
    from robozoo.bots.registry import resolve
    walls, cfg, pc = resolve("walls"), BattleSettings(400, 400, rounds=1), time.perf_counter
    engine = driver = 0.0
    ticks, seed, start = 0, 0, pc()
    learner = Intent(distance=100.0, body_turn=5.0, radar_turn=45.0, fire_power=1.0)
    while pc() - start < seconds:
        arena, bot = Arena(["learner", "walls"], [True, False], cfg, seed), BotDriver(walls, "walls")
        arena.start_round()
        intents = [learner, bot.start_round(arena.status(arena.bodies[1]))]
        while not arena.round_over:
            t0 = pc()
            events = arena.tick(intents)
            t1 = pc()
            if arena.bodies[1].alive:
                intents[1] = bot.step(arena.status(arena.bodies[1]), events[1])
            driver += pc() - t1
            engine += t1 - t0
            ticks += 1
        seed += 1
    return engine / ticks * 1e6, driver / ticks * 1e6


def gym_rate_cartpole(seconds: float) -> float:
    import gymnasium
    env = gymnasium.make("CartPole-v1")
    env.reset(seed=0)
    actions = _drawn(env.action_space)
    n, start = 0, time.perf_counter()
    while True:
        _, _, term, trunc, _ = env.step(actions[n & 63])
        if term or trunc:
            env.reset()
        n += 1
        elapsed = time.perf_counter() - start
        if elapsed >= seconds:
            return n / elapsed


def plot_curve(rows: list[tuple[str, float]], path: str) -> dict:
    """The vector env's steps/s against its arenas (one line per process count), beside the Gym
    env and CartPole-v1 alone (``vector_rows``' rows). Returns the lines drawn: kind -> (arenas, steps/s)."""
    import re

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    lines: dict[int, list[tuple[int, float]]] = {}
    for label, rate in rows:
        m = re.match(r"robozoo vector env, (\w+) core, (\d+) arenas, (.+)$", label)
        if m:
            lines.setdefault(f"{m[1]} core, {m[3]}", []).append((int(m[2]), rate))
    fig, ax = plt.subplots(figsize=(6, 3.6))
    for kind, points in lines.items():
        ax.plot([n for n, _ in points], [r for _, r in points], marker="o", label=f"vector env, {kind}")
    rate = dict(rows)
    ax.axhline(rate["robozoo Gym env, one env"], color="grey", linestyle="--", label="Gym env, one env")
    ax.axhline(rate["CartPole-v1, one env"], color="black", linestyle=":", label="CartPole-v1, one env")
    ax.set_xscale("log", base=2)
    ax.set_yscale("log")
    ax.set_xlabel("arenas in the vector env")
    ax.set_ylabel("agent steps/s")
    ax.set_title("one-tick steps against Walls, 2 cores")
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return lines


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m tools.env_bench", description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--seconds", type=float, default=2.0, help="length of each own measurement (default 2)")
    p.add_argument("--no-pettingzoo", action="store_true", help="skip PettingZoo's 5 s performance_benchmark")
    p.add_argument("--vector", action="store_true", help="the vector env beside the Gym env and CartPole, side by side")
    p.add_argument("--plot", default=None, metavar="PNG",
                   help="with --vector: draw the vector env's steps/s against its arenas to this PNG")
    args = p.parse_args(argv)
    s = args.seconds
    if args.vector:
        rows = vector_rows(s)
        gym, cartpole = rows[3][1], rows[0][1]
        print(f"{'agent steps/s (random actions drawn beforehand, one-tick steps, vs walls)':<58} {'steps/s':>10} {'x gym env':>10} {'x CartPole':>11}")
        for label, rate in rows:
            print(f"{label:<58} {rate:10.0f} {rate / gym:10.1f} {rate / cartpole:11.2f}")
        best = max(rate for label, rate in rows if "loop core" in label and "1 process" in label)
        engine, driver = step_breakdown(s)
        print(f"one agent step of the loop core in one process, at its best rate above: {1e6 / best:.1f} us; of it, the "
              f"engine's tick {engine:.1f} us, Walls's driver and status {driver:.1f} us, the rest "
              f"(round loop, observation, reward, buffers, round ends) {1e6 / best - engine - driver:.1f} us")
        if args.plot:
            plot_curve(rows, args.plot)
            print(f"curve: {args.plot}")
        return 0
    if not args.no_pettingzoo:
        print(f"pettingzoo performance_benchmark (AEC, 2 agents, raw Box) : {pettingzoo_benchmark()}")
    rows = [
        ("parallel env, 2 agents, raw Box", parallel_rate(s)),
        ("parallel env, 2 agents, normalized Box, repeat 4", parallel_rate(s, action_type="normalized", action_repeat=4)),
        ("parallel env, 1 agent vs walls, paper commands", parallel_rate(s, opponents=["walls"], action_type="commands")),
        ("gym env vs walls, normalized Box", gym_rate(s, opponent="walls")),
        ("gym env vs walls, discrete paper (blocking)", gym_rate(s, opponent="walls", action_type="discrete")),
        ("gym env vs walls, discrete tactics (8 ticks)", gym_rate(s, opponent="walls", action_type="discrete",
                                                              actions="tactics")),
    ]
    for label, (steps, ticks) in rows:
        print(f"{label:<52}: {steps:9.0f} steps/s {ticks:9.0f} ticks/s")
    for scale in (0.5, 1.0):
        fps, (h, w) = render_rate(s, scale)
        print(f"{'render rgb_array ' + f'{w}x{h}':<52}: {fps:9.0f} frames/s")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
