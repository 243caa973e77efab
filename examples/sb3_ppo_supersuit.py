"""Stable-Baselines3 PPO through SuperSuit on the PettingZoo env, against Walls.

    python examples/sb3_ppo_supersuit.py                       # vs Walls, a few minutes
    python examples/sb3_ppo_supersuit.py --timesteps 1000000 --envs 8 --plot ppo.png
    python examples/sb3_ppo_supersuit.py --opponent sittingduck --timesteps 10240 --envs 8 --n-steps 128 \
        --field 400 --max-cycles 200 --stack 1 --repeat 4 --gamma 0.95 --lr 1e-3 --log-std-init -0.5 --seed 1

PettingZoo's canonical SB3 recipe, on ``robozoo.bots.envs.parallel_env(opponents=["walls"])``::

    black_death -> frame_stack_v2 -> pettingzoo_env_to_vec_env_v1 -> concat_vec_envs_v1 -> PPO

with two pieces from the project: ``robozoo.arena.wrappers.black_death`` (SuperSuit 3.11's
``black_death_v3`` never ends an episode whose agents are terminated, so the recipe crashed at
the first round end) and ``robozoo.arena.wrappers.sb3_vec_env`` (SuperSuit's SB3 wrapper cannot be
seeded, and every SB3 algorithm given ``seed=`` seeds its env). Actions are the normalized
``Box(6)`` (each held for ``--repeat`` ticks), the reward the change of Robocode score (or the
paper's energy difference). The learning curve printed is the mean episode return and the share
of rounds won per PPO update; the greedy policy is evaluated on the same held-out seeds before
and after training, one env per seed, stepped together (a round is won when the opponent is
destroyed and the learner lives). The
third command above beats SittingDuck in 9 of 10 held-out rounds after about 8 s on one core
(tests/test_examples.py runs it; the same 10,240 steps in 2 envs of 512 steps, seed 3, also win 9
but take about 40% longer: SB3 asks the policy once per step of all the envs). On the same 10
rounds random actions win 0 and the best of ``ppo_vector.CONSTANTS``' 36 constant actions wins 5
(picked on those rounds, so an upper bound for a constant).
"""
from __future__ import annotations

import argparse
import time

import numpy as np


def make_venv(args, envs: int):
    import supersuit as ss

    from robozoo.arena.wrappers import black_death, sb3_vec_env
    from robozoo.bots.envs import parallel_env
    env = parallel_env(opponents=[args.opponent], action_type="normalized", action_repeat=args.repeat,
                       reward=args.reward, max_cycles=args.max_cycles, width=args.field, height=args.field)
    env = black_death(env)
    env = ss.frame_stack_v2(env, args.stack)
    venv = ss.pettingzoo_env_to_vec_env_v1(env)
    venv = ss.concat_vec_envs_v1(venv, envs, num_cpus=0, base_class="gymnasium")
    return sb3_vec_env(venv)


def evaluate(model, venv, seed: int) -> dict:
    """One greedy round on each of the held-out seeds ``seed``, ``seed + 1``, ... (one env per
    round, all stepped together): rounds won."""
    venv.seed(seed)
    obs = venv.reset()
    won = np.zeros(venv.num_envs, bool)
    over = np.zeros(venv.num_envs, bool)
    while not over.all():
        action, _ = model.predict(obs, deterministic=True)
        obs, _, done, infos = venv.step(action)
        done = np.asarray(done, bool)
        for i in np.flatnonzero(done & ~over):
            won[i] = bool(infos[i].get("won", False))
        over |= done
    return {"won": int(won.sum()), "rounds": venv.num_envs}


def main(argv: list[str] | None = None) -> dict:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--opponent", default="walls")
    p.add_argument("--timesteps", type=int, default=100_000)
    p.add_argument("--envs", type=int, default=2, help="copies of the env in the vector env")
    p.add_argument("--n-steps", type=int, default=512, help="PPO rollout length per env")
    p.add_argument("--repeat", type=int, default=2, help="ticks per action")
    p.add_argument("--stack", type=int, default=4, help="observations stacked by frame_stack_v2")
    p.add_argument("--max-cycles", type=int, default=1000, help="steps per round before it is cut")
    p.add_argument("--field", type=int, default=800, help="square battlefield side, px")
    p.add_argument("--reward", default="score", choices=["score", "energy"])
    p.add_argument("--eval-rounds", type=int, default=10)
    p.add_argument("--lr", type=float, default=3e-4, help="PPO learning rate")
    p.add_argument("--gamma", type=float, default=0.99)
    p.add_argument("--log-std-init", type=float, default=0.0, help="initial log std of the Gaussian policy")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--plot", default=None, help="write the learning curve to this PNG")
    args = p.parse_args(argv)

    import torch
    from stable_baselines3 import PPO
    from stable_baselines3.common.callbacks import BaseCallback
    from stable_baselines3.common.vec_env import VecMonitor
    torch.set_num_threads(1)

    venv = VecMonitor(make_venv(args, args.envs))
    eval_venv = make_venv(args, args.eval_rounds)
    eval_seed = 10_000 + args.seed
    curve: list[tuple[int, float, float, int]] = []
    start = time.perf_counter()

    class Curve(BaseCallback):
        def _on_training_start(self) -> None:
            self.returns, self.wins = [], []

        def _on_step(self) -> bool:
            for info, done in zip(self.locals["infos"], self.locals["dones"]):
                if done and "episode" in info:
                    self.returns.append(info["episode"]["r"])
                    self.wins.append(bool(info.get("won", False)))
            return True

        def _on_rollout_end(self) -> None:
            if self.returns:
                curve.append((self.num_timesteps, float(np.mean(self.returns)), 100.0 * float(np.mean(self.wins)),
                              len(self.returns)))
                print(f"{self.num_timesteps:>8} {curve[-1][1]:>9.1f} {curve[-1][2]:>6.0f}% {len(self.returns):>6} "
                      f"{time.perf_counter() - start:>6.0f}s")
            self.returns, self.wins = [], []

    print(f"PPO vs {args.opponent}: {args.timesteps} steps, {args.envs} envs")
    print(f"{'steps':>8} {'return':>9} {'won':>7} {'rounds':>6} {'time':>7}")
    model = PPO("MlpPolicy", venv, n_steps=args.n_steps, batch_size=min(128, args.n_steps * args.envs),
                learning_rate=args.lr, gamma=args.gamma, ent_coef=0.0, seed=args.seed, verbose=0,
                policy_kwargs=dict(log_std_init=args.log_std_init))
    untrained = evaluate(model, eval_venv, eval_seed)
    model.learn(args.timesteps, callback=Curve())
    trained = evaluate(model, eval_venv, eval_seed)
    print(f"greedy rounds won on {args.eval_rounds} held-out seeds: untrained {untrained['won']}, "
          f"trained {trained['won']}")
    venv.close()
    eval_venv.close()
    if args.plot:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, ax = plt.subplots(figsize=(5, 3))
        ax.plot([c[0] for c in curve], [c[1] for c in curve])
        ax.set_xlabel("training steps")
        ax.set_ylabel("mean episode return")
        ax.set_title(f"SB3 PPO vs {args.opponent}")
        fig.tight_layout()
        fig.savefig(args.plot)
        print(f"learning curve: {args.plot}")
    return {"curve": curve, "untrained": untrained, "trained": trained, "model": model}


if __name__ == "__main__":
    main()
