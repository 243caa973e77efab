"""One config object for DQN training, its two named presets, and the flags made from it.

``--preset paper`` is the paper's agent (section 3.3-4): its 5 actions, CNN, frames, reward,
discount, replay buffer and three-stage curriculum. ``--preset best`` is what the evidence in
``leaderboards/dqn/diagnosis.md`` points to. ``--preset paper-fixed`` keeps the paper's actions,
CNN and reward and fixes what kept it from learning (the ``dqn-paper`` bot's recipe). Every field
of ``Config`` is a flag; a flag given on the command line overrides the preset.
``PRESET_REASONS`` lists every difference between ``paper`` and ``best`` with its reason, and
``PAPER_FIXED_REASONS`` every difference between ``paper`` and ``paper-fixed``.
"""
from __future__ import annotations

import argparse
import dataclasses
from dataclasses import dataclass, field, fields

from robozoo.arena.settings import runs_dir

from robozoo.agents.dqn.observation import OBS_KINDS


def _f(default, help: str, **kw):
    return field(default=default, metadata={"help": help, **kw})


@dataclass
class Config:
    """Every hyperparameter of a training run (defaults: ``--preset best``)."""

    seed: int = _f(1, "seed of the networks, exploration and the battles")
    obs: str = _f("vector", "frames (4 stacked 80x80 knowledge frames, the paper's CNN), frames-aim (the same with the gun's aim ray drawn), frames-ego (the same knowledge drawn centred on the agent with its gun pointing up), frames-ego-fit (the same with distances compressed so the whole field fits), frames-ego-true (the same with each rival drawn at its true angular size) or vector (the same knowledge as 19 numbers, an MLP)", choices=OBS_KINDS)
    actions: str = _f("tactics", "paper (the 5 actions), aim (+face_enemy), gun (+gun turns) or tactics (8 strafe/advance/retreat macros with lead-aimed fire)", choices=("paper", "aim", "gun", "tactics"))
    curriculum: str = _f("all:6000@1.0-0.05/0.4", "stages 'OPPONENTS:BATTLES[@EPS[-EPS_END[/FRACTION]]][!WINS]', comma-separated; OPPONENTS is a bot or a group (standard, community, all; '+' joins); EPS decays linearly to EPS_END over FRACTION of the stage; !WINS ends the stage after WINS battles won in a row")
    rounds: int = _f(1, "rounds per training battle (the paper counts one-round battles)")
    opening_scan: bool = _f(False, "sweep the radar once around (8 ticks) at the start of each round, before the first decision, so the rival is known from the start (with the paper's actions the radar otherwise turns only with the body)")
    n_envs: int = _f(4, "arenas (worker processes) stepped together; acting is one batched forward pass")
    gamma: float = _f(0.95, "discount per decision (one decision = one action, 8 ticks for the tactics macros)")
    n_step: int = _f(3, "n-step returns")
    lr: float = _f(5e-4, "Adam learning rate")
    batch_size: int = _f(64, "minibatch size")
    buffer_size: int = _f(200_000, "the replay buffer holds the last n transitions (all arenas)")
    learning_starts: int = _f(2_000, "transitions in the replay buffer before the first update")
    replay_ratio: float = _f(0.25, "gradient updates per decision (the paper: one per 4)")
    target_update: int = _f(500, "updates between target-network copies")
    reward_scale: float = _f(0.1, "rewards (energy units) times this before learning")
    double: bool = _f(True, "Double DQN targets")
    dueling: bool = _f(False, "dueling value/advantage head")
    loss: str = _f("huber", "huber or mse", choices=("huber", "mse"))
    grad_clip: float = _f(10.0, "max gradient norm (0: off)")
    warmup_epsilon: float = _f(1.0, "epsilon while the replay buffer fills up to --learning-starts")
    eval_epsilon: float = _f(0.0, "epsilon the trained bot plays with in battles and tournaments (stored in the checkpoint)")
    eval_repeat: bool = _f(False, "the trained bot holds each exploratory action for a run of decisions (Zeta(2)-long, at most 36: temporally-extended epsilon-greedy) instead of one (stored in the checkpoint)")
    bf16: bool = _f(False, "bf16 autocast in the update (CPU AMX; see `python -m tools.dqn.bench`)")
    threads: int = _f(1, "torch threads of the learner (the arenas are separate processes)")
    out: str = _f(str(runs_dir("dqn")), "folder for the checkpoint (dqn.pt), battles.csv, diagnostics.csv and plots")
    checkpoint_every: int = _f(100, "battles between checkpoints (and Q-vs-return checks)")
    max_seconds: float = _f(0.0, "stop after this many seconds of training (0: no limit), e.g. for a timing run")
    resume: bool = _f(False, "continue from OUT/dqn.pt (weights, optimizer, counters, stage, and the replay buffer when it was small enough to save)")
    plots: bool = _f(True, "draw the PNG plots at the end (--no-plots skips them)")
    progress: bool = _f(True, "a progress bar (--no-progress: one log line per checkpoint)")


PRESETS: dict[str, dict] = {
    "best": {},
    "paper": dict(obs="frames", actions="paper",
                  curriculum="sittingduck:2000@0.1!10,corners:200@1.0-0.2,standard:1200@0.1",
                  gamma=0.99, n_step=1, lr=2.5e-4, batch_size=32, buffer_size=100_000,
                  learning_starts=2_000, replay_ratio=0.25, target_update=1_000, double=False),
}
PRESETS["paper-fixed"] = {**PRESETS["paper"], "obs": "frames-ego-true", "n_step": 16, "double": True,
                          "curriculum": "sittingduck:500@1.0-0.05/0.1", "threads": 2, "opening_scan": True,
                          "eval_epsilon": 0.2, "eval_repeat": True}

PAPER_FIXED_REASONS: list[tuple[str, str, str, str]] = [
    # (setting, paper, paper-fixed, why) -- diagnosis.md sections 2, 3 and 8
    ("obs", "frames (world view)", "frames-ego-true (the same knowledge, drawn around the agent with its gun up, the whole field fitted in, and the rival at its true angular size)",
     "the training runs: in the world view the aim is barely legible, and even with the aim ray the CNN won 4 of 125 battles; in the gun-up view 'aimed' is 'the rival is on the centre column' (88% of battles 101-500 won); fitting the whole field in, so that a far rival's distance shows, raised that to 97.5% over three seeds (diagnosis.md section 8.1); drawing the rival at its true angular size, so that a miss is visible as a gap, cut seed 1's frozen losses on battle seeds 101-103 at epsilon 0.05 from 20% to 9% of rounds (section 8.2)"),
    ("n_step", "1", "16", "a power-1 bullet reaches a rival 300 px away 18 ticks (decisions) after the shot; 16-step returns carry the hit back to the shot in one update"),
    ("double", "off", "on", "the usual guard against the max-operator's overestimation (not separately measured)"),
    ("curriculum", "sittingduck until 10 wins in a row, then corners and the standard bots at eps 0.1", "sittingduck, 500 battles, eps 1.0 -> 0.05 over the first 50",
     "the goal is SittingDuck within 500 battles; a constant eps 0.1 on an untrained network explores little, so it starts at 1.0 as the paper's own later runs did (section 4.1)"),
    ("opening_scan", "off", "on",
     "without it the agent spent whole rounds firing at a rival it had never scanned, because its radar turns only with the body: in 8 of 16 rounds of the battle-225 network the rival was first seen after decision 600 or never, and 1,310 of its 2,138 shots were fired blind (python -m tools.dqn.first_scan, diagnosis.md section 8)"),
    ("eval_epsilon", "0", "0.2",
     "a frozen greedy network on one-command actions can loop forever, and exploration while playing breaks the loops; on the choosing battle seeds 101-103, pooled over the four networks of diagnosis.md section 8.2, epsilon 0.2 with runs won 96% of rounds and 0.05 with runs 94%"),
    ("eval_repeat", "off", "on",
     "a frozen network falls into loops (turn left, turn right; ahead, back) that single random actions only shift; held for a Zeta(2)-long run, a random action carries it out: on seeds 101-103 the fitted view's three networks won 88% of rounds at epsilon 0.2 and 96% with runs (diagnosis.md section 8.2)"),
    ("threads", "1", "2", "the learner's second torch thread uses the core the arenas leave free: 210 against 146 decisions/s (tools.dqn.bench)"),
]

PRESET_REASONS: list[tuple[str, str, str, str]] = [
    # (setting, paper, best, why) -- the evidence is in leaderboards/dqn/diagnosis.md
    ("obs", "frames", "vector", "the frame probe: own heading and the rival's bearing are barely legible in 80x80 frames; the MLP control learns the same task far faster"),
    ("actions", "paper", "tactics", "5 px steps and 10 deg turns cannot dodge or lead a mover: even the best hand-written policy on the paper's actions loses to the movers"),
    ("curriculum", "sittingduck -> corners -> standard", "all 15 opponents mixed", "the staged agent never learns the opponents it never meets (0% of rounds against Bl4ck) and loses a little after each stage (the forgetting experiment)"),
    ("gamma", "0.99 per decision", "0.95 per decision", "a decision is an 8-tick macro: 0.99 per macro is a 800-tick horizon, longer than a round"),
    ("n_step", "1", "3", "a hit pays 2-6 decisions after the shot: n-step returns carry it back faster (reasoned, not separately measured)"),
    ("double", "off", "on", "the usual guard against the max-operator's overestimation; with it Q still runs 10-35% above the Monte-Carlo returns (not separately measured without it)"),
    ("lr / batch", "2.5e-4 / 32", "5e-4 / 64", "chosen for the small MLP on normalised inputs; not separately measured"),
    ("target_update", "1000", "500", "fewer updates per battle with the 8-tick macros; not separately measured"),
]


def build_parser(prog: str = "tournament train dqn") -> argparse.ArgumentParser:
    """Flags for every ``Config`` field, plus ``--preset``."""
    p = argparse.ArgumentParser(prog=prog, formatter_class=argparse.ArgumentDefaultsHelpFormatter,
                                description="Train the DQN agent in real arena battles (CleanRL-style loop, "
                                            "agents/dqn/train.py). Flags override the preset.")
    p.add_argument("--preset", choices=tuple(PRESETS), default="best",
                   help="paper: the paper's choices; best: the diagnosed fixes (see agents/dqn/config.py)")
    for f in fields(Config):
        flag = "--" + f.name.replace("_", "-")
        kw = {"help": f.metadata["help"], "default": argparse.SUPPRESS}
        if f.type in ("bool", bool):
            p.add_argument(flag, action=argparse.BooleanOptionalAction, **kw)
        else:
            typ = {"int": int, "float": float, "str": str}[f.type if isinstance(f.type, str) else f.type.__name__]
            if "choices" in f.metadata:
                kw["choices"] = f.metadata["choices"]
            p.add_argument(flag, type=typ, **kw)
    return p


def parse(argv: list[str] | None = None) -> Config:
    """The config of a command line: the preset's values, then the flags given."""
    ns = vars(build_parser().parse_args(argv))
    preset = ns.pop("preset")
    return dataclasses.replace(Config(), **{**PRESETS[preset], **ns})
