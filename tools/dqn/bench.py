"""Bare torch benchmark: DQN updates/s of the paper's network on random minibatches.

    python -m tools.dqn.bench [--batch-size 32] [--threads 1] [--seconds 10]
    python -m tools.dqn.bench --loop-seconds 60     # and the training loop beside it, in one run

This is the ceiling the training loop is measured against: the same network, batch, loss and
optimizer as ``robozoo.agents.dqn.learner.Learner``, without replay sampling or battles. It prints the
CPU's vector extensions first, because bf16 autocast and the channels-last format pay only on
some CPUs (AVX-512 / AMX), and reports every speed-up as a ratio measured in the same run.
"""
from __future__ import annotations

import argparse
import time
from pathlib import Path

import torch
import torch.nn.functional as F

from robozoo.agents.dqn.network import N_ACTIONS, QNetwork


def bare_update_rate(batch_size: int = 32, seconds: float = 5.0, dueling: bool = False,
                     double: bool = False, lr: float = 1e-4, n_actions: int = N_ACTIONS,
                     warmup: int = 5, bf16: bool = False, channels_last: bool = True,
                     compiled: bool = False, fused_adam: bool = False) -> float:
    """Updates per second of a plain DQN update loop on random uint8 inputs."""
    q = QNetwork(n_actions, dueling=dueling, channels_last=channels_last)
    target = QNetwork(n_actions, dueling=dueling, channels_last=channels_last)
    target.load_state_dict(q.state_dict())
    opt = torch.optim.Adam(q.parameters(), lr=lr, **({"fused": True} if fused_adam else {}))
    if compiled:
        q, target = torch.compile(q), torch.compile(target)
    obs = torch.randint(0, 256, (batch_size, 4, 80, 80), dtype=torch.uint8)
    nxt = torch.randint(0, 256, (batch_size, 4, 80, 80), dtype=torch.uint8)
    act = torch.randint(0, n_actions, (batch_size,))
    rew = torch.randn(batch_size)

    def step() -> None:
        with torch.autocast("cpu", dtype=torch.bfloat16, enabled=bf16):
            with torch.no_grad():
                if double:
                    a = q(nxt).argmax(1, keepdim=True)
                    nq = target(nxt).gather(1, a).squeeze(1)
                else:
                    nq = target(nxt).max(1).values
                y = rew + 0.99 * nq.float()
            pred = q(obs).gather(1, act.unsqueeze(1)).squeeze(1).float()
        loss = F.smooth_l1_loss(pred, y)
        opt.zero_grad(set_to_none=True)
        loss.backward()
        opt.step()

    for _ in range(warmup):
        step()
    n, t0 = 0, time.perf_counter()
    while time.perf_counter() - t0 < seconds:
        step()
        n += 1
    return n / (time.perf_counter() - t0)


def cpu_summary() -> str:
    """The CPU model and the extensions that decide bf16 and memory-format speed."""
    model, flags = "unknown CPU", set()
    try:
        for line in open("/proc/cpuinfo"):
            if line.startswith("model name") and model == "unknown CPU":
                model = line.split(":", 1)[1].strip()
            elif line.startswith("flags"):
                flags = set(line.split(":", 1)[1].split())
    except OSError:
        pass
    wanted = [f for f in ("avx2", "avx512f", "avx512_bf16", "amx_bf16") if f in flags]
    return (f"{model}; torch CPU capability {torch.backends.cpu.get_cpu_capability()}; "
            f"flags {' '.join(wanted) or 'none of avx2/avx512/amx'}")


def loop_rate(seconds: float, bf16: bool, n_envs: int, seed: int = 0, threads: int = 1) -> tuple[float, float]:
    """(decisions/s, updates/s) of the real training loop (``--preset paper`` against SittingDuck,
    frames and the paper's CNN, one update per 4 decisions) over ``seconds``."""
    import tempfile

    from robozoo.agents.dqn import train
    from robozoo.agents.dqn.config import parse
    from robozoo.agents.dqn.learner import Learner
    with tempfile.TemporaryDirectory() as tmp:
        cfg = parse(["--preset", "paper", "--curriculum", "sittingduck:100000@0.1", "--learning-starts", "500",
                     "--n-envs", str(n_envs), "--max-seconds", str(seconds), "--checkpoint-every", "1000000",
                     "--out", tmp, "--no-plots", "--no-progress", "--seed", str(seed), "--threads", str(threads)]
                    + (["--bf16"] if bf16 else []))
        t0 = time.perf_counter()
        import contextlib, io
        with contextlib.redirect_stdout(io.StringIO()):
            train.train(cfg)
        wall = time.perf_counter() - t0
        c = Learner.load(Path(tmp) / "dqn.pt").counters
    return c.env_steps / wall, c.updates / wall


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m tools.dqn.bench", description=__doc__.splitlines()[0],
                                formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    p.add_argument("--batch-size", type=int, default=32, help="minibatch of the bare update")
    p.add_argument("--threads", type=int, default=1, help="torch intra-op threads")
    p.add_argument("--seconds", type=float, default=10.0, help="length of each bare measurement")
    p.add_argument("--loop-seconds", type=float, default=0.0,
                   help="also time the training loop this long (fp32 on 1 and 2 learner threads, and bf16)")
    p.add_argument("--n-envs", type=int, default=4, help="arenas of the training loop")
    p.add_argument("--dueling", action="store_true", help="time the dueling head")
    p.add_argument("--double", action="store_true", help="time Double DQN targets (one more forward pass)")
    p.add_argument("--formats", action="store_true", help="also time the NCHW memory format (the network uses channels-last)")
    p.add_argument("--alternatives", action="store_true",
                   help="also time torch.compile, fused Adam, oneDNN off and batches 64/128 (samples/s)")
    a = p.parse_args(argv)
    print(f"CPU: {cpu_summary()}", flush=True)
    torch.set_num_threads(a.threads)
    fp32 = bare_update_rate(a.batch_size, a.seconds, a.dueling, a.double)
    bf16 = bare_update_rate(a.batch_size, a.seconds, a.dueling, a.double, bf16=True)
    print(f"bare torch DQN update, batch {a.batch_size}, {a.threads} thread(s), channels-last: fp32 {fp32:.1f} updates/s, "
          f"bf16 autocast {bf16:.1f} updates/s ({bf16 / fp32:.2f}x)", flush=True)
    if a.formats:
        nchw = bare_update_rate(a.batch_size, a.seconds, a.dueling, a.double, channels_last=False)
        print(f"  NCHW instead: fp32 {nchw:.1f} updates/s ({fp32 / nchw:.2f}x for channels-last)", flush=True)
    if a.alternatives:
        def show(name: str, rate: float, batch: int = a.batch_size) -> None:
            print(f"  {name}: {rate:.1f} updates/s, {rate * batch:.0f} samples/s "
                  f"({rate * batch / (fp32 * a.batch_size):.2f}x the samples/s of eager fp32)", flush=True)
        show("torch.compile", bare_update_rate(a.batch_size, a.seconds, a.dueling, a.double, compiled=True))
        show("fused Adam", bare_update_rate(a.batch_size, a.seconds, a.dueling, a.double, fused_adam=True))
        with torch.backends.mkldnn.flags(enabled=False):
            show("oneDNN off", bare_update_rate(a.batch_size, a.seconds, a.dueling, a.double))
        for b in (64, 128):
            show(f"batch {b}", bare_update_rate(b, a.seconds, a.dueling, a.double), b)
    if a.loop_seconds > 0:
        torch.set_num_threads(2)
        fp32_2 = bare_update_rate(a.batch_size, a.seconds, a.dueling, a.double)
        torch.set_num_threads(a.threads)
        print(f"bare fp32 with 2 threads: {fp32_2:.1f} updates/s ({fp32_2 / fp32:.2f}x of 1 thread)", flush=True)
        rows = [(f"training loop, {a.n_envs} arenas, fp32, 1 learner thread", loop_rate(a.loop_seconds, False, a.n_envs), fp32),
                (f"training loop, {a.n_envs} arenas, fp32, 2 learner threads", loop_rate(a.loop_seconds, False, a.n_envs, threads=2), fp32),
                (f"training loop, {a.n_envs} arenas, bf16, 1 learner thread", loop_rate(a.loop_seconds, True, a.n_envs), bf16)]
        print("\n| loop | decisions/s | updates/s | updates vs bare (1 thread, same precision) |")
        print("| --- | --- | --- | --- |")
        for name, (dec, upd), bare in rows:
            print(f"| {name} | {dec:.0f} | {upd:.1f} | {100 * upd / bare:.0f}% |")
        print(f"\nceiling at one update per 4 decisions: 4 x bare = {4 * fp32:.0f} decisions/s on 1 thread, "
              f"{4 * fp32_2:.0f} on 2")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
