"""Stable-Baselines3 DQN on the Gymnasium env with the paper's five discrete actions.

    python examples/sb3_dqn_gym.py                          # vs SittingDuck, about a minute
    python examples/sb3_dqn_gym.py --opponent walls --timesteps 200000 --plot dqn.png

The learner picks one of the paper's actions (turn right/left 10 deg, ahead/back 5 px, fire 1;
each a blocking call) from the 33-number observation. Rounds are cut at ``--max-cycles``
decisions on a 400x400 field with a faster-cooling gun (Robocode's ``gunCoolingRate`` battle
rule), so that a round can be won in that time: 25 hits of power 1 destroy SittingDuck. A
round is *won* when the opponent is destroyed and the learner still lives. The script
evaluates the greedy policy before training and after every quarter of the budget on the same
held-out seeds, and prints that learning curve (``--plot FILE`` also draws it).

On the default budget the damage dealt rises from about 19 (untrained, by ramming) to 35-55 of
100, and the rounds won from 0 to a noisy 1-4 of 10: DQN on these five fine-grained actions
learns slowly (aiming in 10 deg steps at a 36 px robot). ``sb3_ppo_supersuit.py`` with
``--opponent sittingduck`` is the example that learns to win reliably within CI's budget.
"""
from __future__ import annotations

import argparse
import time

import gymnasium
import numpy as np

import robozoo  # noqa: F401  (registers robozoo/Arena-v0)


def make_env(args) -> gymnasium.Env:
    return gymnasium.make("robozoo/Arena-v0", opponent=args.opponent, action_type="discrete", actions="paper",
                          max_cycles=args.max_cycles, width=args.field, height=args.field,
                          gun_cooling_rate=args.gun_cooling_rate, reward=args.reward)


def evaluate(model, env, rounds: int, seed: int) -> dict:
    """Greedy rounds on held-out seeds: rounds won and the damage dealt per round."""
    wins, damage = 0, []
    for i in range(rounds):
        obs, _ = env.reset(seed=seed + i)
        while True:
            action, _ = model.predict(obs, deterministic=True)
            obs, _, term, trunc, info = env.step(action)
            if term or trunc:
                break
        wins += info["won"]
        arena = env.unwrapped.penv.arena
        damage.append(sum(100.0 - b.energy for b in arena.bodies if b.name != "learner"))
    return {"won": wins, "rounds": rounds, "damage": float(np.mean(damage))}


def main(argv: list[str] | None = None) -> dict:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--opponent", default="sittingduck")
    p.add_argument("--timesteps", type=int, default=24_000)
    p.add_argument("--max-cycles", type=int, default=600, help="decisions per round before it is cut")
    p.add_argument("--field", type=int, default=400, help="square battlefield side, px")
    p.add_argument("--gun-cooling-rate", type=float, default=0.7)
    p.add_argument("--reward", default="score", choices=["score", "energy"])
    p.add_argument("--eval-rounds", type=int, default=10)
    p.add_argument("--lr", type=float, default=1e-3)
    p.add_argument("--gamma", type=float, default=0.95)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--plot", default=None, help="write the learning curve to this PNG")
    args = p.parse_args(argv)

    import torch
    from stable_baselines3 import DQN
    torch.set_num_threads(1)

    env, eval_env = make_env(args), make_env(args)
    model = DQN("MlpPolicy", env, learning_rate=args.lr, buffer_size=50_000, learning_starts=1_000, batch_size=64,
                gamma=args.gamma, train_freq=4, target_update_interval=500, exploration_fraction=0.3,
                exploration_final_eps=0.05, policy_kwargs=dict(net_arch=[64, 64]), seed=args.seed, verbose=0)
    eval_seed = 10_000 + args.seed
    curve = [(0, evaluate(model, eval_env, args.eval_rounds, eval_seed))]
    print(f"DQN vs {args.opponent}: {args.timesteps} steps, greedy evaluation on {args.eval_rounds} rounds")
    print(f"{'steps':>8} {'won':>7} {'damage':>7} {'time':>6}")
    start = time.perf_counter()

    def show(steps, ev):
        print(f"{steps:>8} {ev['won']:>3}/{ev['rounds']:<3} {ev['damage']:>7.1f} {time.perf_counter() - start:>5.0f}s")

    show(*curve[0])
    chunk = max(1, args.timesteps // 4)
    done = 0
    while done < args.timesteps:
        n = min(chunk, args.timesteps - done)
        model.learn(n, reset_num_timesteps=False)
        done += n
        curve.append((done, evaluate(model, eval_env, args.eval_rounds, eval_seed)))
        show(*curve[-1])
    if args.plot:
        _plot(curve, args.plot, f"SB3 DQN vs {args.opponent}")
    return {"untrained": curve[0][1], "trained": curve[-1][1], "curve": curve}


def _plot(curve, path: str, title: str) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(5, 3))
    ax.plot([s for s, _ in curve], [e["won"] / e["rounds"] * 100 for _, e in curve], marker="o")
    ax.set_xlabel("training steps")
    ax.set_ylabel("rounds won, %")
    ax.set_title(title)
    fig.tight_layout()
    fig.savefig(path)
    print(f"learning curve: {path}")


if __name__ == "__main__":
    main()
