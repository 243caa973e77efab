"""Train the paper's DQN agent in real arena battles, in the paper's named stages (section 4).

    python -m agents.dqn.train --stage all --seed 1 --checkpoint runs/dqn/dqn.pt
    tournament train dqn --stage sittingduck --battles 200

Stages (``--stage all`` runs them in order, each continuing from the previous weights):
  sittingduck  against SittingDuck, epsilon fixed (0.1), until the last ``--win-window`` battles
               are all won (the paper's "100% success") or the battle budget is spent;
  corners      against Corners, epsilon decaying linearly from 1.0 to 0.2 over the stage;
  standard     cumulative: ``--battles`` battles against each standard bot in turn.

A training battle has ``--rounds`` rounds (default 1, so a "battle" is one round as in the
paper's counts). The learner plugs into the ``dqn`` bot as its policy: every decision is one
blocking Robocode command, so training runs the same engine and rules as every tournament.
Weights (with optimizer and progress counters) are saved at the end of every round;
``--resume`` continues from them. Each battle appends a row to ``<out-dir>/battles.csv``
(score, win, epsilon, throughput, action counts); at the end PNG plots like the paper's
Figs. 6-9 are drawn from it (``agents.dqn.plots``).

Every choice the paper leaves open is a flag below; its default is documented in ``--help``.
"""
from __future__ import annotations

import argparse
import csv
import shutil
import sys
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Callable

from bots.table import SAMPLE_BOTS

STAGES = ("sittingduck", "corners", "standard")
STANDARD_OPPONENTS = SAMPLE_BOTS
# win: the agent won most of the battle's rounds (a 1-round battle: it survived)
CSV_FIELDS = ("battle", "stage", "opponent", "stage_battle", "rounds", "round_wins", "win", "score",
              "opponent_score", "score_share", "epsilon", "decisions", "updates", "loss",
              "env_steps_per_s", "updates_per_s", "env_share", "seconds", "env_steps", "total_updates")


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="tournament train dqn", description="Train the paper's DQN agent in staged arena battles.",
        formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    g = p.add_argument_group("stages and budget")
    g.add_argument("--stage", choices=STAGES + ("all",), default="all", help="which stage(s) to run")
    g.add_argument("--battles", type=int, default=None,
                   help="battles per stage (standard: per opponent); overrides the three below")
    g.add_argument("--sittingduck-battles", type=int, default=200, help="budget of stage 1")
    g.add_argument("--corners-battles", type=int, default=200, help="budget of stage 2")
    g.add_argument("--standard-battles", type=int, default=100, help="stage 3 battles per opponent")
    g.add_argument("--opponents", default=",".join(STANDARD_OPPONENTS),
                   help="stage 3 opponents, in order (those not installed are skipped)")
    g.add_argument("--rounds", type=int, default=1, help="rounds per training battle")
    g.add_argument("--win-window", type=int, default=10,
                   help="stage 1 ends once this many battles in a row are won (100%% success)")
    g.add_argument("--seed", type=int, default=1, help="seed of the networks, exploration and battles")
    g = p.add_argument_group("files")
    g.add_argument("--checkpoint", default="runs/dqn/dqn.pt", help="checkpoint written every round")
    g.add_argument("--resume", action="store_true", help="continue from --checkpoint")
    g.add_argument("--init", default=None, help="start from these weights (a checkpoint) but fresh counters")
    g.add_argument("--out-dir", default=None, help="CSV and plots (default: the checkpoint's folder)")
    g.add_argument("--export", default=None, help="also write a slim weights-only copy here at the end")
    g.add_argument("--no-plots", action="store_true", help="skip the PNG plots")
    g = p.add_argument_group("exploration (the paper's values)")
    g.add_argument("--sittingduck-epsilon", type=float, default=0.1, help="stage 1 epsilon")
    g.add_argument("--corners-epsilon-start", type=float, default=1.0, help="stage 2 epsilon at start")
    g.add_argument("--corners-epsilon-end", type=float, default=0.2, help="stage 2 epsilon at the end")
    g.add_argument("--corners-decay-battles", type=int, default=None,
                   help="battles over which stage 2 epsilon decays (default: the stage budget)")
    g.add_argument("--standard-epsilon", type=float, default=0.1,
                   help="stage 3 epsilon (the paper does not say)")
    g = p.add_argument_group("learning (choices the paper leaves open)")
    g.add_argument("--actions", choices=("paper", "aim", "gun", "tactics"), default="paper",
                   help="paper: the 5 actions; aim: adds face_enemy (turn to the last scanned rival); "
                   "gun: adds turn-gun 10 deg right/left (gun free of the body); "
                   "tactics: 8 macro actions, move (strafe/advance/retreat) x lead-aimed fire power 1/3; agents.dqn.tactics")
    g.add_argument("--gamma", type=float, default=0.99, help="discount (paper: 0.99)")
    g.add_argument("--lr", type=float, default=2.5e-4, help="learning rate")
    g.add_argument("--optimizer", choices=("adam", "rmsprop"), default="adam")
    g.add_argument("--loss", choices=("huber", "mse"), default="huber")
    g.add_argument("--batch-size", type=int, default=32, help="minibatch size")
    g.add_argument("--buffer-size", type=int, default=100_000, help="replay holds the last n decisions")
    g.add_argument("--learning-starts", type=int, default=2000, help="decisions before the first update")
    g.add_argument("--warmup-epsilon", type=float, default=1.0,
                   help="epsilon while the replay fills up to --learning-starts (Mnih et al.'s replay start)")
    g.add_argument("--train-freq", type=int, default=4, help="decisions per gradient update")
    g.add_argument("--target-update", type=int, default=1000, help="updates between target-net copies")
    g.add_argument("--frame-skip", type=int, default=1, help="decisions each chosen action is repeated")
    g.add_argument("--reward-scale", type=float, default=0.1, help="rewards (energy units) times this")
    g.add_argument("--grad-clip", type=float, default=10.0, help="max gradient norm (0: off)")
    g = p.add_argument_group("beyond the paper (off by default)")
    g.add_argument("--double", action="store_true", help="Double DQN targets")
    g.add_argument("--dueling", action="store_true", help="dueling value/advantage head")
    g.add_argument("--prioritized", action="store_true", help="prioritized replay (proportional)")
    g.add_argument("--per-alpha", type=float, default=0.6)
    g.add_argument("--per-beta", type=float, default=0.4)
    g.add_argument("--n-step", type=int, default=1, help="n-step returns")
    g = p.add_argument_group("machine")
    g.add_argument("--threads", type=int, default=2, help="torch threads (the 2 cores)")
    g.add_argument("--bench", action="store_true",
                   help="first measure the bare torch update rate of the same network and batch")
    g.add_argument("--no-progress", action="store_true", help="one log line per battle instead of a bar")
    return p


@dataclass
class StagePart:
    stage: str
    opponent: str
    battles: int
    epsilon: Callable[[int], float]    # battle index within the part -> epsilon
    until_wins: int = 0                # stop early after this many wins in a row (0: never)


def plan(args) -> list[StagePart]:
    """The stage parts to run, in order."""
    from bots.registry import available
    stages = STAGES if args.stage == "all" else (args.stage,)
    budget = {"sittingduck": args.sittingduck_battles, "corners": args.corners_battles,
              "standard": args.standard_battles}
    if args.battles is not None:
        budget = dict.fromkeys(budget, args.battles)
    parts: list[StagePart] = []
    for st in stages:
        n = budget[st]
        if st == "sittingduck":
            e = args.sittingduck_epsilon
            parts.append(StagePart(st, "sittingduck", n, lambda i, e=e: e, args.win_window))
        elif st == "corners":
            e0, e1 = args.corners_epsilon_start, args.corners_epsilon_end
            span = max(1, (args.corners_decay_battles or n) - 1)
            parts.append(StagePart(st, "corners", n,
                                   lambda i, e0=e0, e1=e1, span=span: e0 + (e1 - e0) * min(i / span, 1.0)))
        else:
            have = available()
            for opp in [o.strip().lower() for o in args.opponents.split(",") if o.strip()]:
                if opp in have:
                    e = args.standard_epsilon
                    parts.append(StagePart(st, opp, n, lambda i, e=e: e))
    return parts


def main(argv: list[str] | None = None) -> int:
    """Run the training command; returns the exit status (errors are one line on stderr)."""
    args = build_parser().parse_args(argv)
    try:
        return _train(args)
    except KeyboardInterrupt:
        print("training interrupted; the last round's checkpoint is kept", file=sys.stderr)
        return 130
    except TrainingError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2


class TrainingError(Exception):
    """A problem the user can fix (one line)."""


def _train(args) -> int:
    import torch

    from agents.dqn.bot import ACTION_SETS, DQNRobot
    from agents.dqn.learner import CheckpointError, Learner, LearnerConfig
    from agents.dqn.policy import LearningPolicy
    from agents.dqn.replay import PrioritizedReplay, ReplayBuffer
    from bots.battle import run_battle
    from bots.registry import BotError

    torch.set_num_threads(max(1, args.threads))
    ckpt = Path(args.checkpoint)
    out_dir = Path(args.out_dir) if args.out_dir else ckpt.parent
    out_dir.mkdir(parents=True, exist_ok=True)
    actions = ACTION_SETS[args.actions]
    cfg = LearnerConfig(n_actions=len(actions), gamma=args.gamma, lr=args.lr, optimizer=args.optimizer,
                        loss=args.loss, double=args.double, dueling=args.dueling, n_step=args.n_step,
                        target_update=args.target_update, grad_clip=args.grad_clip,
                        reward_scale=args.reward_scale)
    overrides = {k: v for k, v in vars(cfg).items() if k not in ("n_actions", "dueling")}
    try:
        if args.resume and ckpt.exists():
            learner = Learner.load(ckpt, seed=args.seed, overrides=overrides)
        elif args.init:
            learner = Learner.load(args.init, seed=args.seed, overrides=overrides)
            from agents.dqn.learner import Counters
            learner.counters = Counters()
        else:
            learner = Learner(cfg, seed=args.seed)
    except CheckpointError as exc:
        raise TrainingError(str(exc)) from None
    if learner.config.n_actions != len(actions):
        raise TrainingError(f"checkpoint has {learner.config.n_actions} actions but --actions {args.actions} "
                            f"has {len(actions)}: use the matching --actions")
    replay_cls = PrioritizedReplay if args.prioritized else ReplayBuffer
    kw = dict(alpha=args.per_alpha, beta=args.per_beta) if args.prioritized else {}
    replay = replay_cls(args.buffer_size, n_step=args.n_step, gamma=args.gamma, seed=args.seed, **kw)

    state = {"epsilon": 0.0}
    policy = LearningPolicy(learner, replay, actions, lambda: state["epsilon"], args.batch_size,
                            args.train_freq, args.learning_starts, args.frame_skip, args.warmup_epsilon)
    bot = type("dqn", (DQNRobot,), {"policy": policy})
    extra = {"actions": list(actions), "args": {k: v for k, v in vars(args).items()}}

    def save() -> None:
        learner.save(ckpt, extra)

    orig_finish = policy.finish

    def finish_and_save(reward: float, done: bool, won: bool) -> None:
        orig_finish(reward, done, won)
        save()   # "weights are saved at the end of each round"

    policy.finish = finish_and_save

    if args.bench:
        from agents.dqn.bench import bare_update_rate
        rate = bare_update_rate(args.batch_size, 10.0, args.dueling, args.double)
        print(f"bare torch update rate: {rate:.1f} updates/s (batch {args.batch_size}, "
              f"{args.threads} threads)", flush=True)

    csv_path = out_dir / "battles.csv"
    new_csv = not (args.resume and csv_path.exists())
    with open(csv_path, "w" if new_csv else "a", newline="") as fh:
        writer = csv.DictWriter(fh, fieldnames=CSV_FIELDS + tuple(f"a_{a}" for a in actions))
        if new_csv:
            writer.writeheader()
        parts = plan(args)
        try:
            _run_parts(args, parts, learner, policy, state, bot, writer, fh, run_battle, save)
        except BotError as exc:
            raise TrainingError(str(exc)) from None
    save()
    if args.export:
        learner.save(args.export, extra, with_optimizer=False)
    if not args.no_plots:
        from agents.dqn.plots import make_plots
        for path in make_plots(csv_path, out_dir):
            print(f"wrote {path}")
    print(f"checkpoint: {ckpt}  log: {csv_path}")
    return 0


def _part_key(part) -> str:
    return part.stage if part.stage != "standard" else f"standard:{part.opponent}"


def _run_parts(args, parts, learner, policy, state, bot, writer, fh, run_battle, save) -> None:
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn

    counters = learner.counters
    total = sum(p.battles for p in parts)
    done_before = sum(min(counters.battles.get(_part_key(p), 0), p.battles) for p in parts)
    progress = Progress(TextColumn("[bold]{task.description}"), BarColumn(), MofNCompleteColumn(),
                        TextColumn("{task.fields[info]}"), TimeElapsedColumn(),
                        disable=args.no_progress, refresh_per_second=2)
    with progress:
        task = progress.add_task("dqn", total=total, completed=done_before, info="")
        for part in parts:
            key = _part_key(part)
            streak = 0
            while counters.battles.get(key, 0) < part.battles and not counters.stage_done.get(key):
                i = counters.battles.get(key, 0)
                state["epsilon"] = part.epsilon(i)
                policy.stats.reset(len(policy.actions))
                n_battle = sum(counters.battles.values())
                t0 = time.perf_counter()
                result = run_battle([bot, part.opponent], rounds=args.rounds,
                                    seed=args.seed * 1_000_003 + n_battle)
                wall = time.perf_counter() - t0
                if policy.error:
                    raise RuntimeError("the learning policy failed inside the battle:\n" + policy.error)
                counters.battles[key] = i + 1
                row = _row(result, part, i, n_battle, wall, policy, counters, state["epsilon"])
                writer.writerow(row)
                fh.flush()
                streak = streak + 1 if row["win"] else 0
                if part.until_wins and streak >= part.until_wins:
                    counters.stage_done[key] = True
                save()   # again, now with this battle counted
                info = (f"{part.opponent} win {row['round_wins']}/{args.rounds} score {row['score']:.0f}"
                        f"-{row['opponent_score']:.0f} eps {state['epsilon']:.2f} "
                        f"{row['env_steps_per_s']:.0f} steps/s {row['updates_per_s']:.1f} upd/s "
                        f"env {100 * row['env_share']:.0f}% act {100 * policy.stats.act_s / max(row['seconds'], 1e-9):.0f}%")
                progress.update(task, advance=1, info=info)
                if args.no_progress:
                    print(f"[{key} {i + 1}/{part.battles}] {info} loss {row['loss']:.4f} "
                          f"steps {counters.env_steps} updates {counters.updates}", flush=True)
            if counters.stage_done.get(key):
                progress.update(task, advance=part.battles - counters.battles.get(key, 0))
            last_of_stage = part is parts[-1] or parts[parts.index(part) + 1].stage != part.stage
            if last_of_stage and Path(args.checkpoint).exists():   # keep each stage's final weights, e.g. for ablations from stage 1
                snap = Path(args.checkpoint)
                shutil.copyfile(snap, snap.with_name(f"{snap.stem}-after-{part.stage}{snap.suffix}"))


def _row(result, part, i, n_battle, wall, policy, counters, epsilon) -> dict:
    me, opp = result.names[0], result.names[1]
    totals = result.totals
    score, opp_score = totals[me].total, totals[opp].total
    wins = sum(1 for r in result.rounds if r.survivors == [me])
    st = policy.stats
    env_s = max(wall - st.update_s - st.act_s, 0.0)
    row = {
        "battle": n_battle + 1, "stage": part.stage, "opponent": part.opponent, "stage_battle": i + 1,
        "rounds": len(result.rounds), "round_wins": wins, "win": int(2 * wins > len(result.rounds)),
        "score": round(score, 2), "opponent_score": round(opp_score, 2),
        "score_share": round(score / (score + opp_score), 4) if score + opp_score > 0 else 0.5,
        "epsilon": round(epsilon, 4), "decisions": st.decisions, "updates": st.updates,
        "loss": float(sum(st.losses) / len(st.losses)) if st.losses else 0.0,
        "env_steps_per_s": round(st.decisions / wall, 1) if wall > 0 else 0.0,
        "updates_per_s": round(st.updates / wall, 2) if wall > 0 else 0.0,
        "env_share": round(env_s / wall, 4) if wall > 0 else 0.0,
        "seconds": round(wall, 3), "env_steps": counters.env_steps, "total_updates": counters.updates,
    }
    for name, n in zip(policy.actions, st.actions):
        row[f"a_{name}"] = int(n)
    return row


if __name__ == "__main__":
    raise SystemExit(main())
