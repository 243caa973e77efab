"""Training-loop update rate against the bare torch rate, measured alternately in one process.

    python -m agents.dqn.throughput [--threads 1] [--slices 3] [--seconds 20]

Shared cores make absolute rates swing with other jobs, so the two are measured in alternating
slices (bare benchmark, then the real training loop in arena battles against SittingDuck, then
bare again, ...) and compared slice by slice. Also reports where a training step's time goes:
learner (replay sampling + update), acting (the forward pass), environment (engine, bots, drawing).
"""
from __future__ import annotations

import argparse
import time


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--threads", type=int, default=1)
    p.add_argument("--slices", type=int, default=3)
    p.add_argument("--seconds", type=float, default=20.0, help="length of each training slice")
    p.add_argument("--train-freq", type=int, default=4)
    a = p.parse_args(argv)

    import numpy as np
    import torch

    from agents.dqn.bench import bare_update_rate
    from agents.dqn.bot import PAPER_ACTIONS, DQNRobot
    from agents.dqn.learner import Learner
    from agents.dqn.policy import LearningPolicy
    from agents.dqn.replay import ReplayBuffer
    from bots.battle import run_battle

    torch.set_num_threads(a.threads)
    learner = Learner(seed=0)
    replay = ReplayBuffer(50_000, seed=0)
    policy = LearningPolicy(learner, replay, PAPER_ACTIONS, lambda: 0.1, 32, a.train_freq, 1000)
    bot = type("dqn", (DQNRobot,), {"policy": policy})
    run_battle([bot, "sittingduck"], rounds=1, seed=0)          # fill replay past learning_starts
    ratios = []
    for s in range(a.slices):
        bare = bare_update_rate(seconds=a.seconds / 2)
        policy.stats.reset(len(PAPER_ACTIONS))
        t0, n = time.perf_counter(), 0
        while time.perf_counter() - t0 < a.seconds:
            run_battle([bot, "sittingduck"], rounds=1, seed=100 + s * 1000 + n)
            n += 1
        wall = time.perf_counter() - t0
        st = policy.stats
        loop = st.updates / wall
        ratios.append(loop / bare)
        print(f"slice {s + 1}: bare {bare:.1f} updates/s, training loop {loop:.1f} updates/s "
              f"({100 * loop / bare:.0f}%), {st.decisions / wall:.0f} env steps/s; time: learner "
              f"{100 * st.update_s / wall:.0f}%, acting {100 * st.act_s / wall:.0f}%, environment "
              f"{100 * (wall - st.update_s - st.act_s) / wall:.0f}%", flush=True)
    print(f"median ratio training loop / bare: {100 * float(np.median(ratios)):.0f}% "
          f"({a.threads} thread(s), batch 32, one update every {a.train_freq} decisions)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
