"""Does a network play better while it keeps learning? The training loop's own acting path, frozen or not.

    python -m tools.dqn.keep_learning CHECKPOINT [--battles 100] [--epsilon 0.05] [--seed 4242] [--learn]

Plays one-round battles against SittingDuck (or ``--opponent``) in ``ArenaVecEnv`` arenas with the
training loop's batched epsilon-greedy acting. Frozen (the default) the network never changes; with
``--learn`` it is updated as in training (one update per 4 decisions, Double DQN and n-step targets
from the checkpoint's config) on a fresh replay buffer that fills from these battles. The same ``--seed``
gives the same start positions either way (``diagnosis.md`` section 8.2).
"""
from __future__ import annotations

import argparse
import sys

import numpy as np


def play(checkpoint: str, battles: int = 100, epsilon: float = 0.05, seed: int = 4242, learn: bool = False,
         opponent: str = "sittingduck", n_envs: int = 4, replay_ratio: float = 0.25,
         learning_starts: int | None = None) -> dict:
    """Battles won, per-battle wins in order, action shares and the updates made (learning starts
    once the replay buffer holds ``learning_starts`` transitions, by default the checkpoint's setting)."""
    import torch
    from robozoo.agents.dqn.arenas import ArenaVecEnv
    from robozoo.agents.dqn.learner import Learner
    from robozoo.agents.dqn.replay_buffer import StreamReplayBuffer
    torch.set_num_threads(1)
    learner = Learner.load(checkpoint, seed=seed)
    cfg, actions = learner.extra["config"], tuple(learner.extra["actions"])
    start_updates = learner.counters.updates
    starts = cfg["learning_starts"] if learning_starts is None else learning_starts
    envs = ArenaVecEnv(n_envs, [opponent], cfg["obs"], actions, 1, seed=seed, opening_scan=cfg.get("opening_scan", False))
    buffer = StreamReplayBuffer(100_000, n_envs, envs.obs_shape, envs.obs_dtype, cfg["n_step"], cfg["gamma"], seed)
    wins: list[int] = []
    counts = np.zeros(len(actions))
    updates_due = 0.0
    try:
        obs = envs.reset()
        while len(wins) < battles:
            act = learner.act(obs, epsilon)
            envs.step_async(act)
            if learn and len(buffer) >= max(starts, cfg["batch_size"]):
                updates_due += n_envs * replay_ratio
                while updates_due >= 1.0:
                    learner.update(buffer.sample(cfg["batch_size"]))
                    updates_due -= 1.0
            next_obs, rewards, dones, infos = envs.step_wait()
            buffer.add(obs, act, rewards, dones)
            obs = next_obs
            for info in infos:
                b = info.get("battle")
                if b is not None and len(wins) < battles:
                    wins.append(int(b["round_wins"] > 0))
                    counts += b["actions"]
    finally:
        envs.close()
    return {"won": sum(wins), "battles": len(wins), "wins": wins,
            "shares": dict(zip(actions, (counts / max(counts.sum(), 1)).round(3).tolist())),
            "updates": learner.counters.updates - start_updates}


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m tools.dqn.keep_learning", description=__doc__.split("\n\n")[0],
                                formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    p.add_argument("checkpoint", help="a training checkpoint (dqn.pt)")
    p.add_argument("--battles", type=int, default=100, help="one-round battles to play")
    p.add_argument("--epsilon", type=float, default=0.05, help="random-action probability")
    p.add_argument("--seed", type=int, default=4242, help="seed of the arenas' battles and of the draws")
    p.add_argument("--learn", action="store_true", help="keep updating the network as training does")
    p.add_argument("--opponent", default="sittingduck", help="the rival (registry name)")
    p.add_argument("--n-envs", type=int, default=4, help="arenas stepped together")
    a = p.parse_args(argv)
    from robozoo.agents.dqn.learner import CheckpointError
    try:
        r = play(a.checkpoint, a.battles, a.epsilon, a.seed, a.learn, a.opponent, a.n_envs)
    except CheckpointError as exc:
        p.exit(2, f"error: {exc}\n")
    windows = [sum(r["wins"][i:i + 25]) for i in range(0, r["battles"], 25)]
    print(f"{'learning' if a.learn else 'frozen'} at epsilon {a.epsilon}: won {r['won']} of {r['battles']} "
          f"(per 25: {windows}); {r['updates']} updates; action shares {r['shares']}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
