"""Do the 80x80 frames carry what a decision needs? A supervised probe on stacked frames.

    python -m tools.dqn.probe --out leaderboards/dqn/diagnosis/probe

Frames are collected from real battles (the agent acting at random on the paper's actions
against a random sample bot). The paper's CNN trunk, with a linear head, is trained by
regression to read from a 4-frame stack (a) the agent's own heading and (b) the bearing from the
gun to the rival (both as sin, cos), and (c) the rival's distance. The test error in degrees is
what the frames make legible; predicting the mean gives about 90 degrees. The same probe runs on
the paper's frames, on the frames with the aim ray (``frames-aim``) and on the gun-up view
around the agent (``frames-ego``, ``frames-ego-fit`` with the whole field fitted in, and
``frames-ego-true`` with each rival at its true angular size).

What a shot needs: a 36 px robot at 300 px subtends about 7 degrees, so the gun must point
within about +-3.4 degrees to hit it.
"""
from __future__ import annotations

import argparse
import json
import math
import random
import time
from pathlib import Path

import numpy as np

from robozoo.arena.settings import runs_dir

from robozoo.agents.dqn.bot import PAPER_ACTIONS, DQNRobot
from robozoo.agents.dqn.frames import FRAME_STYLES, FrameStack
from robozoo.bots.table import SAMPLE_BOTS


# each frame style of the probe, drawn from the same scene
STYLES = FRAME_STYLES


class _Recorder:
    """Random paper actions; at each decision store every frame style and the true labels."""

    obs = "frames"

    def __init__(self, rng: random.Random, store: list, every: int) -> None:
        self.actions = PAPER_ACTIONS
        self.rng, self.store, self.every = rng, store, every
        self.stacks = {style: FrameStack() for style in STYLES}
        self.robot = None
        self.n = 0

    def begin_round(self, seed: int) -> None:
        for s in self.stacks.values():
            s.reset()

    def observe(self, frame, reward) -> int:
        bot = self.robot
        scene = bot.scene()
        stacks = tuple(self.stacks[style].push(draw(scene)) for style, draw in STYLES.items())
        self.n += 1
        if scene.enemies and self.n % self.every == 0:
            en = scene.enemies[0]
            me = scene.me
            absb = math.atan2(en.x - me.x, en.y - me.y)
            rel = absb - math.radians(bot.gun_heading)
            hd = math.radians(me.heading)
            dist = math.hypot(en.x - me.x, en.y - me.y)
            self.store.append(stacks + (np.array([math.sin(hd), math.cos(hd), math.sin(rel), math.cos(rel),
                                                  dist / 1000.0], dtype=np.float32),))
        return self.rng.randrange(len(self.actions))

    def finish(self, reward, done, won) -> None:
        pass


class _ProbeRobot(DQNRobot):
    def run(self):
        type(self).policy.robot = self
        yield from super().run()


def collect(n_samples: int, seed: int = 0, every: int = 3) -> list:
    """(one stack per style of ``STYLES``, labels) from real battles, about ``n_samples`` of them."""
    from robozoo.bots.battle import run_battle
    rng = random.Random(seed)
    store: list = []
    _ProbeRobot.policy = _Recorder(rng, store, every)
    b = 0
    while len(store) < n_samples:
        run_battle([_ProbeRobot, rng.choice([o for o in SAMPLE_BOTS if o != "sittingduck"])], rounds=1,
                   seed=seed * 10_007 + b, inactivity_time=200)
        b += 1
    return store[:n_samples]


def fit(x: np.ndarray, y: np.ndarray, epochs: int, seed: int = 0, log=print) -> tuple[dict, list[float]]:
    """Train the paper's CNN trunk + a linear head on 80% and report the test errors."""
    import torch
    from torch import nn
    from robozoo.agents.dqn.network import QNetwork
    torch.manual_seed(seed)
    net = QNetwork(n_actions=y.shape[1])            # the paper's network, its 5 outputs as regressors
    opt = torch.optim.Adam(net.parameters(), lr=1e-3)
    n = len(x)
    idx = np.random.default_rng(seed).permutation(n)
    tr, te = idx[: int(0.8 * n)], idx[int(0.8 * n):]
    xt, yt = torch.from_numpy(x), torch.from_numpy(y)
    curve = []
    for ep in range(epochs):
        net.train()
        perm = np.random.default_rng(seed + ep).permutation(tr)
        for i in range(0, len(perm), 64):
            b = perm[i:i + 64]
            loss = nn.functional.mse_loss(net(xt[b]), yt[b])
            opt.zero_grad()
            loss.backward()
            opt.step()
        err = _errors(net, xt[te], y[te])
        curve.append(err["gun_bearing_deg_median"])
        log(f"  epoch {ep + 1}: heading {err['heading_deg_median']:.1f} deg, gun-to-rival bearing "
            f"{err['gun_bearing_deg_median']:.1f} deg (median abs error)")
    return _errors(net, xt[te], y[te]), curve


def _errors(net, x, y: np.ndarray) -> dict:
    import torch
    with torch.no_grad():
        p = net(x).numpy()

    def ang(i):
        d = np.degrees(np.arctan2(p[:, i], p[:, i + 1]) - np.arctan2(y[:, i], y[:, i + 1]))
        return np.abs((d + 180) % 360 - 180)

    h, g = ang(0), ang(2)
    return {"heading_deg_median": float(np.median(h)), "heading_deg_p90": float(np.percentile(h, 90)),
            "gun_bearing_deg_median": float(np.median(g)), "gun_bearing_deg_p90": float(np.percentile(g, 90)),
            "gun_within_3_4_deg": float(np.mean(g <= 3.4)),
            "distance_px_median": float(np.median(np.abs(p[:, 4] - y[:, 4])) * 1000)}


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m tools.dqn.probe", description=__doc__.split("\n\n")[0],
                                formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    p.add_argument("--samples", type=int, default=12000, help="stacks collected from real battles")
    p.add_argument("--epochs", type=int, default=8, help="training epochs of each probe")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--threads", type=int, default=1, help="torch threads")
    p.add_argument("--out", default=str(runs_dir("probe", "probe")), help="write OUT.json and OUT.png")
    a = p.parse_args(argv)
    import torch
    torch.set_num_threads(a.threads)
    t0 = time.perf_counter()
    data = collect(a.samples, a.seed)
    print(f"collected {len(data)} stacks in {time.perf_counter() - t0:.0f} s")
    y = np.stack([d[-1] for d in data])
    results, curves = {}, {}
    for k, style in enumerate(STYLES):
        print(f"probe on {style}:")
        x = np.stack([d[k] for d in data])
        results[style], curves[style] = fit(x, y, a.epochs, a.seed)
    chance = _errors_const(y)
    results["predict-the-mean"] = chance
    out = Path(a.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    out.with_suffix(".json").write_text(json.dumps({"samples": len(data), "epochs": a.epochs, "results": results,
                                                     "curves": curves}, indent=1))
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(6, 4))
    for style, c in curves.items():
        ax.plot(range(1, len(c) + 1), c, marker="o", label=style)
    ax.axhline(3.4, ls="--", c="k", lw=0.8, label="needed to hit at 300 px")
    ax.axhline(chance["gun_bearing_deg_median"], ls=":", c="grey", label="predict the mean")
    ax.set(xlabel="epoch", ylabel="median error of gun-to-rival bearing (deg)", yscale="log",
           title="What the frames make legible (supervised probe)")
    ax.legend(fontsize=8)
    fig.savefig(out.with_suffix(".png"), dpi=110, bbox_inches="tight")
    print(json.dumps(results, indent=1))
    return 0


def _errors_const(y: np.ndarray) -> dict:
    class Mean:
        def __call__(self, x):
            import torch
            return torch.from_numpy(np.repeat(y.mean(0, keepdims=True), len(x), 0))
    import torch
    return _errors(Mean(), torch.zeros(len(y)), y)


if __name__ == "__main__":
    raise SystemExit(main())
