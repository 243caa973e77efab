"""The trained agent against the no-learning reference policies, on the same battles.

    python -m tools.dqn.compare                                   # dqn vs dqn-random and every dqn-fixed-*
    python -m tools.dqn.compare --agents dqn,dqn-random --opponents walls,spinbot --seeds 101 --rounds 10

Every agent fights every opponent on the same battle seeds (35-round battles by default; the
default seeds 101-103 are never used in training, whose battle seeds are derived as in
``robozoo.agents.dqn.arenas``). For each agent: its mean score share and round-win rate per opponent, and
for each trained agent (``dqn``, ``dqn@PATH``) a one-sided paired t-test of its score share against
each other agent's, paired over (opponent, seed). Writes ``OUT.md`` and ``OUT.json``.
"""
from __future__ import annotations

import argparse
import json
import sys
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np

from robozoo.arena.settings import runs_dir

from robozoo.bots.actions import TACTICS_ACTIONS
from robozoo.bots.table import COMMUNITY_BOTS, SAMPLE_BOTS

REFERENCES = ("dqn-random",) + tuple(f"dqn-fixed-{a}" for a in TACTICS_ACTIONS)


def is_learned(agent: str) -> bool:
    """A trained network (``dqn`` or ``dqn@PATH``), as opposed to a reference or an opponent."""
    return agent == "dqn" or "@" in agent


def agent_bot(agent: str):
    """(bot, policy): a registry name, or for ``dqn`` and ``dqn@PATH`` (the ``dqn`` robot playing the
    checkpoint at PATH; ``dqn@PATH~0.05`` acts epsilon-greedy with 0.05, ``dqn@PATH~0.05z`` the same
    with exploratory runs, ``GreedyPolicy.repeat``) the robot with its own
    policy, whose action counts the report shows."""
    if agent != "dqn" and "@" not in agent:
        return agent, None
    from robozoo.agents.dqn.bot import DQNRobot, default_policy
    path, eps, repeat = parse_network_spec(agent)
    policy = default_policy(path)
    if eps is not None:
        policy.epsilon, policy.repeat = eps, repeat
    return type("dqn", (DQNRobot,), {"policy": policy}), policy


def parse_network_spec(agent: str) -> tuple[str | None, float | None, bool]:
    """``dqn[@PATH][~EPS[z]]`` -> (PATH or None, EPS or None, whether exploratory runs are on);
    raises ValueError (one line) for a malformed epsilon."""
    spec = agent.split("@", 1)[1] if "@" in agent else ""
    path, _, eps = spec.partition("~")
    if not eps:
        return path or None, None, False
    try:
        value = float(eps.removesuffix("z"))
    except ValueError:
        raise ValueError(f"bad epsilon {eps!r} in {agent!r}: write dqn@PATH~0.05, or ~0.05z for exploratory runs") from None
    return path or None, value, eps.endswith("z")


def _battle(job: tuple[str, str, int, int]) -> dict:
    from robozoo.bots.battle import run_battle
    agent, opponent, seed, rounds = job
    bot, policy = agent_bot(agent)
    r = run_battle([bot, opponent], rounds=rounds, seed=seed)
    me = r.names[0]
    return {"agent": agent, "opponent": opponent, "seed": seed, "share": r.score_share(me),
            "round_wins": r.round_wins(me) / len(r.rounds),
            "bullet_damage": r.totals[me].bullet_damage,
            "actions": dict(zip(policy.actions, policy.counts.tolist())) if policy is not None else None,
            "weights": weights_hash(agent)}


def weights_hash(agent: str) -> str | None:
    """sha256 of the checkpoint an agent plays (None for bots without a network): rows are reused
    only while it is unchanged. Covers ``dqn@PATH`` and every registered network (``dqn``, ``dqn-paper``)."""
    import hashlib
    from robozoo.agents.dqn.bot import DQNRobot, checkpoint_path
    if "@" in agent:
        path = checkpoint_path(agent.split("@", 1)[1].partition("~")[0])
    else:
        from robozoo.bots.registry import BotError, resolve
        try:
            robot = resolve(agent)
        except BotError:
            return None
        if not (isinstance(robot, type) and issubclass(robot, DQNRobot)) or robot.policy is not None:
            return None                       # not a network: a sample bot, or a reference policy
        path = checkpoint_path(robot.checkpoint)
    try:
        return hashlib.sha256(path.read_bytes()).hexdigest()[:16]
    except OSError:
        return "missing"


def compare(agents: list[str], opponents: list[str], seeds: list[int], rounds: int, workers: int = 2,
            progress: bool = True, reuse: list[dict] | None = None) -> dict:
    """Run every (agent, opponent, seed) battle; returns the raw rows and the statistics.

    ``reuse``: rows of an earlier run with the same rounds; their battles are not played again
    (battles are deterministic, so a row is the battle), a trained agent's only while its
    checkpoint file is unchanged."""
    from rich.progress import Progress
    from scipy import stats
    have = {(r["agent"], r["opponent"], r["seed"]): r for r in (reuse or [])
            if r.get("weights") == weights_hash(r["agent"])}   # a checkpoint may have changed since
    rows = [have[a, o, s] for a in agents for o in opponents for s in seeds if (a, o, s) in have]
    jobs = [(a, o, s, rounds) for a in agents for o in opponents for s in seeds if (a, o, s) not in have]
    with ProcessPoolExecutor(max_workers=workers) as pool, Progress(disable=not progress) as bar:
        task = bar.add_task("battles", total=len(jobs))
        for row in pool.map(_battle, jobs, chunksize=1):
            rows.append(row)
            bar.update(task, advance=1)
    cell = {(r["agent"], r["opponent"], r["seed"]): r for r in rows}
    table = {a: {o: {"share": float(np.mean([cell[a, o, s]["share"] for s in seeds])),
                     "round_wins": float(np.mean([cell[a, o, s]["round_wins"] for s in seeds]))}
                 for o in opponents} for a in agents}
    learned = [a for a in agents if is_learned(a)] or agents[:1]
    tests = {}
    for first in learned:
        for a in agents:
            if a == first or is_learned(a):
                continue
            d = np.array([cell[first, o, s]["share"] - cell[a, o, s]["share"] for o in opponents for s in seeds])
            if np.allclose(d, d[0]):
                t, p = float("nan"), (0.0 if d[0] > 0 else 1.0)
            else:
                t, p = stats.ttest_1samp(d, 0.0, alternative="greater")
            tests[f"{first} vs {a}"] = {"agent": first, "against": a, "mean_difference": float(d.mean()),
                                        "t": float(t), "p_one_sided": float(p), "pairs": len(d)}
    means = {a: float(np.mean([table[a][o]["share"] for o in opponents])) for a in agents}
    return {"agents": agents, "opponents": opponents, "seeds": seeds, "rounds": rounds, "rows": rows,
            "table": table, "mean_share": means, "paired_tests": tests}


def markdown(res: dict, command: str) -> str:
    agents, opponents = res["agents"], res["opponents"]
    out = [f"Produced by: `{command}`", "",
           f"{res['rounds']}-round battles, seeds {', '.join(map(str, res['seeds']))}; each cell is the mean score "
           f"share / round-win rate over the seeds.", "",
           "| agent | mean share | " + " | ".join(opponents) + " |",
           "| --- | --- | " + " | ".join("---" for _ in opponents) + " |"]
    for a in agents:
        cells = [f"{res['table'][a][o]['share']:.3f} / {100 * res['table'][a][o]['round_wins']:.0f}%" for o in opponents]
        out.append(f"| {a} | **{res['mean_share'][a]:.3f}** | " + " | ".join(cells) + " |")
    out += ["", "Paired one-sided t-tests of each trained agent's score share minus each other agent's, over "
            "(opponent, seed):", "",
            "| agent | against | mean difference | t | p | pairs |", "| --- | --- | --- | --- | --- | --- |"]
    for t in res["paired_tests"].values():
        out.append(f"| {t['agent']} | {t['against']} | {t['mean_difference']:+.4f} | {t['t']:.2f} | "
                   f"{t['p_one_sided']:.2g} | {t['pairs']} |")
    shares = action_shares(res, agents[0])
    if shares:
        names = list(next(iter(shares.values())))
        out += ["", f"How `{agents[0]}` plays: the share of its decisions per action against each opponent:", "",
                "| opponent | " + " | ".join(names) + " |", "| --- | " + " | ".join("---" for _ in names) + " |"]
        for o, sh in shares.items():
            out.append(f"| {o} | " + " | ".join(f"{100 * sh[n]:.0f}%" for n in names) + " |")
    return "\n".join(out) + "\n"


def action_shares(res: dict, agent: str) -> dict[str, dict[str, float]]:
    """Opponent -> action -> share of ``agent``'s decisions (empty for agents without a network)."""
    out = {}
    for o in res["opponents"]:
        counts: dict[str, int] = {}
        for r in res["rows"]:
            if r["agent"] == agent and r["opponent"] == o and r.get("actions"):
                for k, v in r["actions"].items():
                    counts[k] = counts.get(k, 0) + v
        total = sum(counts.values())
        if total:
            out[o] = {k: v / total for k, v in counts.items()}
    return out


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m tools.dqn.compare", description=__doc__.split("\n\n")[0],
                                formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    p.add_argument("--agents", default=",".join(("dqn",) + REFERENCES),
                   help="bots to compare (registry names, or dqn@PATH for a checkpoint); the first is tested "
                        "against each other one")
    p.add_argument("--opponents", default=",".join(SAMPLE_BOTS + COMMUNITY_BOTS), help="opponents (registry names)")
    p.add_argument("--seeds", default="101,102,103", help="battle seeds (never used in training)")
    p.add_argument("--rounds", type=int, default=35, help="rounds per battle")
    p.add_argument("--workers", type=int, default=2, help="battles in parallel")
    p.add_argument("--out", default=str(runs_dir("compare", "compare")), help="write OUT.md and OUT.json")
    p.add_argument("--reuse", default=None,
                   help="earlier OUT.json files (comma-separated) with the same --rounds: their battles are not replayed")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    a = p.parse_args(argv)
    from robozoo.agents.dqn.learner import CheckpointError
    from robozoo.bots.registry import BotError, resolve
    agents = [x.strip() for x in a.agents.split(",") if x.strip()]
    opponents = [x.strip() for x in a.opponents.split(",") if x.strip()]
    try:
        seeds = [int(s) for s in a.seeds.split(",") if s.strip()]
        for b in agents + opponents:
            if "@" in b:
                from robozoo.agents.dqn.bot import default_policy
                default_policy(parse_network_spec(b)[0])
            else:
                resolve(b)
    except (ValueError, BotError, CheckpointError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    reuse = []
    for path in filter(None, (a.reuse or "").split(",")):
        try:
            old = json.loads(Path(path).read_text())
        except (OSError, ValueError) as exc:
            print(f"error: cannot read --reuse {path} ({type(exc).__name__}): give an OUT.json of this tool",
                  file=sys.stderr)
            return 2
        if old.get("rounds") != a.rounds:
            print(f"error: --reuse {path} has {old.get('rounds')}-round battles, not {a.rounds}: drop it from --reuse",
                  file=sys.stderr)
            return 2
        reuse += old["rows"]
    res = compare(agents, opponents, seeds, a.rounds, a.workers, not a.no_progress, reuse)
    cmd = "python -m tools.dqn.compare " + " ".join(argv if argv is not None else sys.argv[1:])
    md = markdown(res, cmd.strip())
    print(md)
    out = Path(a.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    out.with_suffix(".md").write_text(md)
    out.with_suffix(".json").write_text(json.dumps(res, indent=1))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
