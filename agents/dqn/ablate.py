"""Ablation of the switches beyond the paper, each against plain DQN on the same budget.

    python -m agents.dqn.ablate --out-dir runs/ablate --battles 30 --eval-rounds 20 -- --actions aim

Every variant trains from scratch with the same seed, stage, battle budget and flags (the ones
after ``--`` are passed to every run), then its final weights play ``--eval-rounds`` rounds
against the same opponent with epsilon 0.02. Reported: training win rate and score share over the
last half of training, and the evaluation's round win rate and score share.
"""
from __future__ import annotations

import argparse
import json
from pathlib import Path

VARIANTS = {
    "plain DQN (paper)": [],
    "double": ["--double"],
    "dueling": ["--dueling"],
    "prioritized": ["--prioritized"],
    "n-step 3": ["--n-step", "3"],
    "all four": ["--double", "--dueling", "--prioritized", "--n-step", "3"],
}


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description="Ablate Double/dueling/prioritized/n-step against plain DQN.")
    p.add_argument("--out-dir", default="runs/ablate")
    p.add_argument("--stage", default="corners")
    p.add_argument("--battles", type=int, default=30)
    p.add_argument("--eval-rounds", type=int, default=20)
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--variants", default=",".join(VARIANTS), help="comma-separated subset")
    p.add_argument("extra", nargs=argparse.REMAINDER, help="flags after -- go to every training run")
    a = p.parse_args(argv)
    extra = [x for x in a.extra if x != "--"]
    from agents.dqn import train
    from agents.dqn.evaluate import evaluate
    from agents.dqn.plots import read_log

    opponent = {"sittingduck": "sittingduck", "corners": "corners"}.get(a.stage, "corners")
    out = Path(a.out_dir)
    rows = []
    for name in [v.strip() for v in a.variants.split(",") if v.strip()]:
        slug = name.split(" (")[0].replace(" ", "-")
        d = out / slug
        flags = ["--stage", a.stage, "--battles", str(a.battles), "--seed", str(a.seed),
                 "--checkpoint", str(d / "dqn.pt"), "--no-progress", "--no-plots",
                 "--corners-epsilon-start", "0.1", "--corners-epsilon-end", "0.1", *VARIANTS[name], *extra]
        print(f"== {name}: train {' '.join(flags)}", flush=True)
        rc = train.main(flags)
        if rc:
            return rc
        log = read_log(d / "battles.csv")
        half = log[len(log) // 2:]
        ev = evaluate(str(d / "dqn.pt"), [opponent], [a.seed + 1000], a.eval_rounds, log=lambda *_: None)[opponent]
        rows.append({"variant": name, "flags": " ".join(VARIANTS[name]) or "-",
                     "train_win_rate": sum(int(r["win"]) for r in half) / len(half),
                     "train_score_share": sum(float(r["score_share"]) for r in half) / len(half),
                     "updates": int(log[-1]["total_updates"]),
                     "seconds": sum(float(r["seconds"]) for r in log),
                     "eval_round_win_rate": ev["round_win_rate"], "eval_score_share": ev["score_share"]})
        print(json.dumps(rows[-1]), flush=True)
    md = [f"Stage `{a.stage}` against {opponent}, {a.battles} training battles each, seed {a.seed}, "
          f"extra flags `{' '.join(extra) or '-'}`; evaluation: {a.eval_rounds} rounds, epsilon 0.02.", "",
          "| variant | flags | updates | train s | win rate (2nd half) | score share (2nd half) | "
          "eval round wins | eval score share |", "| --- | --- | --- | --- | --- | --- | --- | --- |"]
    for r in rows:
        md.append(f"| {r['variant']} | `{r['flags']}` | {r['updates']} | {r['seconds']:.0f} | "
                  f"{100 * r['train_win_rate']:.0f}% | {r['train_score_share']:.3f} | "
                  f"{100 * r['eval_round_win_rate']:.0f}% | {r['eval_score_share']:.3f} |")
    text = "\n".join(md) + "\n"
    out.mkdir(parents=True, exist_ok=True)
    (out / "ablation.md").write_text(text)
    (out / "ablation.json").write_text(json.dumps(rows, indent=1))
    print(text)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
