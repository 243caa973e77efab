"""Train the DQN agent in real arena battles: one loop, top to bottom, CleanRL-style.

    tournament train dqn                         # --preset best: 6,000 battles against all 15 bots
    tournament train dqn --preset paper          # the paper's agent and curriculum
    tournament train dqn --preset paper --curriculum sittingduck:500@0.1 --out runs/paper-s1

Every hyperparameter is a field of ``robozoo.agents.dqn.config.Config`` and a flag (``--help``). The
arenas are worker processes (``robozoo.agents.dqn.arenas``) that play ordinary battles through
``robozoo.bots.battle.run_battle``. This process holds the network, acts for all arenas in one forward
pass, learns while the arenas play the step it chose (so both cores are busy), and then stores
the step. Outputs in ``--out``: ``dqn.pt`` (atomic, every ``--checkpoint-every`` battles and at
the end; ``--resume`` continues from it, with ``replay.npz`` when the replay buffer is small enough to
save), a copy per finished stage, ``battles.csv`` (one row per battle), ``diagnostics.csv``
(Q-values against Monte-Carlo returns, loss, throughput) and the plots.
"""
from __future__ import annotations

import csv
import dataclasses
import sys
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from robozoo.agents.dqn.config import Config, parse
from robozoo.bots.table import COMMUNITY_BOTS, SAMPLE_BOTS

GROUPS = {"standard": SAMPLE_BOTS, "community": COMMUNITY_BOTS, "all": SAMPLE_BOTS + COMMUNITY_BOTS}
BATTLE_FIELDS = ("battle", "stage", "opponent", "rounds", "round_wins", "score", "opponent_score",
                 "score_share", "epsilon", "decisions", "updates")
SAVED_REPLAY_BYTES = 256 * 2**20   # a replay buffer this small (the vector observation's) is checkpointed too
DIAG_FIELDS = ("battle", "decisions", "updates", "loss", "q_mean", "mc_mean", "q_mc_corr", "episodes",
               "decisions_per_s", "updates_per_s", "learner_share")


class TrainingError(Exception):
    """A problem the user can fix (one line)."""


@dataclass
class Stage:
    opponents: tuple[str, ...]
    battles: int
    eps_start: float
    eps_end: float
    decay: float = 1.0          # fraction of the stage over which epsilon decays
    until_wins: int = 0         # end early after this many battles won in a row

    def epsilon(self, battle: int) -> float:
        span = max(self.decay * self.battles, 1.0)
        return self.eps_start + (self.eps_end - self.eps_start) * min(battle / span, 1.0)


def parse_curriculum(text: str) -> list[Stage]:
    """``"sittingduck:200@0.1!10,all:1000@1.0-0.05/0.4"`` -> stages (see ``--curriculum``)."""
    from robozoo.bots.registry import available
    known = available()
    stages = []
    for part in filter(None, (p.strip() for p in text.split(","))):
        try:
            head, _, eps = part.partition("@")
            eps, _, wins = eps.partition("!")
            opps, _, battles = head.partition(":")
            e0, _, rest = (eps or "0.1").partition("-")
            e1, _, decay = rest.partition("/")
            names: list[str] = []
            for o in opps.split("+"):
                names += list(GROUPS.get(o, (o,)))
            stage = Stage(tuple(names), int(battles), float(e0), float(e1 or e0), float(decay or 1.0), int(wins or 0))
        except ValueError:
            raise TrainingError(f"bad --curriculum stage {part!r}: write OPPONENTS:BATTLES[@EPS[-END[/FRACTION]]][!WINS], "
                                f"e.g. sittingduck:200@0.1!10") from None
        missing = [n for n in stage.opponents if n not in known]
        if missing:
            raise TrainingError(f"unknown opponent {missing[0]!r} in --curriculum: choose from {', '.join(known)} "
                                f"or a group ({', '.join(GROUPS)})")
        if stage.battles < 1:
            raise TrainingError(f"stage {part!r} needs at least 1 battle")
        stages.append(stage)
    if not stages:
        raise TrainingError("--curriculum is empty: give at least one stage, e.g. all:1000@1.0-0.05")
    return stages


def q_vs_returns(learner, buffer, gamma: float, scale: float, max_episodes: int = 64) -> tuple[float, float, float, int]:
    """Mean Q(s, a) against the mean discounted Monte-Carlo return of the same steps, their
    correlation, and the number of complete rounds used (the newest ``max_episodes``)."""
    import torch
    eps = list(buffer.episodes())[-max_episodes:]
    if not eps:
        return float("nan"), float("nan"), float("nan"), 0
    qs, gs = [], []
    for env, rows in eps:
        rewards = buffer.rewards[rows, env] * scale
        g, ret = 0.0, np.empty(len(rows), dtype=np.float32)
        for i in range(len(rows) - 1, -1, -1):
            g = rewards[i] + gamma * g
            ret[i] = g
        with torch.no_grad():
            q = learner.q(torch.from_numpy(buffer.obs[rows, env])).gather(
                1, torch.from_numpy(buffer.actions[rows, env]).unsqueeze(1)).squeeze(1).numpy()
        qs.append(q)
        gs.append(ret)
    q, g = np.concatenate(qs), np.concatenate(gs)
    corr = float(np.corrcoef(q, g)[0, 1]) if len(q) > 2 and q.std() > 0 and g.std() > 0 else float("nan")
    return float(q.mean()), float(g.mean()), corr, len(eps)


def train(cfg: Config) -> Path:
    """Run the training loop; returns the checkpoint path."""
    import torch
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn

    from robozoo.agents.dqn.arenas import ArenaVecEnv
    from robozoo.agents.dqn.bot import ACTION_SETS
    from robozoo.agents.dqn.learner import CheckpointError, Learner, LearnerConfig
    from robozoo.agents.dqn.replay_buffer import StreamReplayBuffer

    torch.set_num_threads(max(1, cfg.threads))
    stages = parse_curriculum(cfg.curriculum)
    actions = ACTION_SETS[cfg.actions]
    out = Path(cfg.out)
    out.mkdir(parents=True, exist_ok=True)
    ckpt = out / "dqn.pt"

    # -- the learner, fresh or resumed ------------------------------------------------------
    lcfg = LearnerConfig.from_config(cfg, n_actions=len(actions))
    progress_state = {"battles": 0, "stage": 0, "stage_battles": 0, "streak": 0}
    if cfg.resume and ckpt.exists():
        try:
            learner = Learner.load(ckpt, seed=cfg.seed)
        except CheckpointError as exc:
            raise TrainingError(str(exc)) from None
        progress_state.update(learner.extra.get("progress", {}))
    else:
        learner = Learner(lcfg, seed=cfg.seed)
    extra = {"actions": list(actions), "config": dataclasses.asdict(cfg), "eval_epsilon": cfg.eval_epsilon,
             "eval_repeat": cfg.eval_repeat}

    def save(path: Path = ckpt) -> None:
        learner.save(path, {**extra, "progress": dict(progress_state)})
        if path == ckpt and buffer.obs.nbytes < SAVED_REPLAY_BYTES:
            buffer.save(out / "replay.npz")

    # -- arenas and replay buffer -----------------------------------------------------------
    envs = ArenaVecEnv(cfg.n_envs, stages[progress_state["stage"]].opponents if progress_state["stage"] < len(stages)
                       else stages[-1].opponents, cfg.obs, actions, cfg.rounds, seed=cfg.seed + 7 * progress_state["battles"],
                       opening_scan=cfg.opening_scan)
    buffer = StreamReplayBuffer(cfg.buffer_size, cfg.n_envs, envs.obs_shape, envs.obs_dtype, cfg.n_step, cfg.gamma, cfg.seed)
    if cfg.resume and (out / "replay.npz").exists():
        buffer.load(out / "replay.npz")
    new_logs = not (cfg.resume and (out / "battles.csv").exists())
    battles_fh = open(out / "battles.csv", "w" if new_logs else "a", newline="")
    diag_fh = open(out / "diagnostics.csv", "w" if new_logs else "a", newline="")
    battle_log = csv.DictWriter(battles_fh, BATTLE_FIELDS + tuple(f"a_{a}" for a in actions))
    diag_log = csv.DictWriter(diag_fh, DIAG_FIELDS)
    if new_logs:
        battle_log.writeheader()
        diag_log.writeheader()

    total = sum(s.battles for s in stages)
    bar = Progress(TextColumn("[bold]dqn"), BarColumn(), MofNCompleteColumn(), TextColumn("{task.fields[info]}"),
                   TimeElapsedColumn(), disable=not cfg.progress, refresh_per_second=2)
    losses: list[float] = []
    updates_due = 0.0
    t_window, d_window, u_window, learn_s = time.perf_counter(), 0, 0, 0.0
    next_ckpt = progress_state["battles"] + cfg.checkpoint_every
    obs = envs.reset()
    t_start = time.perf_counter()
    try:
        with bar:
            task = bar.add_task("dqn", total=total, completed=progress_state["battles"], info="")
            while progress_state["stage"] < len(stages):
                stage = stages[progress_state["stage"]]
                # 1. act in every arena at once (epsilon-greedy; pure exploration while replay buffer fills)
                eps = stage.epsilon(progress_state["stage_battles"])
                if len(buffer) < cfg.learning_starts:
                    eps = cfg.warmup_epsilon
                act = learner.act(obs, eps)
                # 2. the arenas play the step in their processes ...
                envs.step_async(act)
                # 3. ... while this process learns: replay_ratio updates per decision
                if len(buffer) >= cfg.learning_starts:
                    updates_due += cfg.n_envs * cfg.replay_ratio
                    t0 = time.perf_counter()
                    while updates_due >= 1.0:
                        learner.update(buffer.sample(cfg.batch_size))
                        losses.append(learner.last_loss)
                        updates_due -= 1.0
                        u_window += 1
                    learn_s += time.perf_counter() - t0
                # 4. store the step's transitions
                next_obs, rewards, dones, infos = envs.step_wait()
                buffer.add(obs, act, rewards, dones)
                obs = next_obs
                learner.counters.env_steps += cfg.n_envs
                d_window += cfg.n_envs
                # 5. log finished battles; advance the curriculum
                for info in infos:
                    b = info.get("battle")
                    if b is None:
                        continue
                    progress_state["battles"] += 1
                    progress_state["stage_battles"] += 1
                    won = 2 * b["round_wins"] > b["rounds"]
                    progress_state["streak"] = progress_state["streak"] + 1 if won else 0
                    row = {"battle": progress_state["battles"], "stage": progress_state["stage"] + 1,
                           "epsilon": round(eps, 4), "decisions": learner.counters.env_steps,
                           "updates": learner.counters.updates,
                           **{k: (round(v, 4) if isinstance(v, float) else v) for k, v in b.items()
                              if k in BATTLE_FIELDS}}
                    row.update({f"a_{a}": n for a, n in zip(actions, b["actions"])})
                    battle_log.writerow(row)
                    bar.update(task, advance=1, info=f"stage {progress_state['stage'] + 1} {b['opponent']} "
                               f"{b['round_wins']}/{b['rounds']} share {b['score_share']:.2f} eps {eps:.2f}")
                stage_over = (progress_state["stage_battles"] >= stage.battles
                              or (stage.until_wins and progress_state["streak"] >= stage.until_wins))
                if stage_over:
                    save(out / f"dqn-after-stage{progress_state['stage'] + 1}.pt")
                    progress_state.update(stage=progress_state["stage"] + 1, stage_battles=0, streak=0)
                    if progress_state["stage"] < len(stages):
                        envs.set_opponents(stages[progress_state["stage"]].opponents)
                # 6. checkpoint, with the Q-vs-return check and throughput
                out_of_time = cfg.max_seconds > 0 and time.perf_counter() - t_start > cfg.max_seconds
                if out_of_time or progress_state["battles"] >= next_ckpt or progress_state["stage"] >= len(stages):
                    next_ckpt = progress_state["battles"] + cfg.checkpoint_every
                    save()
                    wall = time.perf_counter() - t_window
                    q, g, corr, n_eps = q_vs_returns(learner, buffer, cfg.gamma, cfg.reward_scale)
                    diag_log.writerow({
                        "battle": progress_state["battles"], "decisions": learner.counters.env_steps,
                        "updates": learner.counters.updates,
                        "loss": round(float(np.mean(losses)), 5) if losses else "",
                        "q_mean": round(q, 4), "mc_mean": round(g, 4), "q_mc_corr": round(corr, 4),
                        "episodes": n_eps, "decisions_per_s": round(d_window / wall, 1),
                        "updates_per_s": round(u_window / wall, 2), "learner_share": round(learn_s / wall, 3)})
                    battles_fh.flush()
                    diag_fh.flush()
                    if not cfg.progress:
                        print(f"battle {progress_state['battles']}/{total} decisions {learner.counters.env_steps} "
                              f"updates {learner.counters.updates} {d_window / wall:.0f} dec/s "
                              f"{u_window / wall:.1f} upd/s Q {q:.2f} vs MC {g:.2f}", flush=True)
                    losses, t_window, d_window, u_window, learn_s = [], time.perf_counter(), 0, 0, 0.0
                if out_of_time:
                    break
    finally:
        envs.close()
        battles_fh.close()
        diag_fh.close()
    save()
    if cfg.plots:
        from robozoo.agents.dqn.plots import make_plots
        for path in make_plots(out):
            print(f"wrote {path}")
    print(f"checkpoint: {ckpt}  logs: {out / 'battles.csv'}, {out / 'diagnostics.csv'}")
    return ckpt


def main(argv: list[str] | None = None) -> int:
    """``tournament train dqn``: returns the exit status (errors are one line on stderr)."""
    try:
        train(parse(argv))
    except KeyboardInterrupt:
        print("training interrupted; the last checkpoint is kept (--resume continues)", file=sys.stderr)
        return 130
    except TrainingError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
