"""DQN learning: online and target networks, the TD update, epsilon-greedy acting, checkpoints.

Plain DQN (Mnih et al. 2015) by default, with switches for Double DQN (van Hasselt et al. 2016),
a dueling head (Wang et al. 2016) and n-step returns (the replay buffer's job, ``replay_buffer``).
"""
from __future__ import annotations

import io
import os
from dataclasses import asdict, dataclass, fields
from pathlib import Path
from typing import Any

import numpy as np
import torch
import torch.nn.functional as F

from robozoo.agents.dqn.config import Config
from robozoo.agents.dqn.network import N_ACTIONS, QNetwork, make_network
from robozoo.agents.dqn.replay_buffer import Batch

CHECKPOINT_FORMAT = "robozoo-dqn-v1"


class CheckpointError(Exception):
    """A checkpoint that is missing, unreadable or not a robozoo DQN checkpoint (one-line message)."""


_TABLE = Config()   # the one table of hyperparameter defaults, with their help (robozoo.agents.dqn.config)


@dataclass
class LearnerConfig:
    """The hyperparameters the update reads: the fields of the training ``Config`` of the same names
    (defaults and meaning there; ``from_config`` copies them), plus the number of actions."""

    n_actions: int = N_ACTIONS
    gamma: float = _TABLE.gamma
    lr: float = _TABLE.lr
    loss: str = _TABLE.loss
    double: bool = _TABLE.double
    dueling: bool = _TABLE.dueling
    n_step: int = _TABLE.n_step
    target_update: int = _TABLE.target_update
    grad_clip: float = _TABLE.grad_clip
    reward_scale: float = _TABLE.reward_scale
    obs: str = _TABLE.obs
    bf16: bool = _TABLE.bf16

    @classmethod
    def from_config(cls, config: Config, n_actions: int) -> "LearnerConfig":
        return cls(n_actions=n_actions, **{f.name: getattr(config, f.name) for f in fields(cls) if f.name != "n_actions"})


@dataclass
class Counters:
    """Progress that a resumed run continues from."""

    env_steps: int = 0
    updates: int = 0


def _known(cls, values: dict[str, Any]) -> dict[str, Any]:
    """The entries of ``values`` that are fields of the dataclass ``cls``: checkpoints written before
    a field was retired still load (they carry ``optimizer: adam``, ``battles`` and ``stage_done``)."""
    names = {f.name for f in fields(cls)}
    return {k: v for k, v in values.items() if k in names}


class Learner:
    """Online/target Q-networks and their optimizer."""

    def __init__(self, config: LearnerConfig | None = None, seed: int = 0) -> None:
        self.config = config or LearnerConfig()
        c = self.config
        torch.manual_seed(seed)
        self.q = make_network(c.obs, c.n_actions, c.dueling)
        self.target = make_network(c.obs, c.n_actions, c.dueling)
        self.target.load_state_dict(self.q.state_dict())
        self.target.requires_grad_(False)
        self.opt = torch.optim.Adam(self.q.parameters(), lr=c.lr, eps=1.5e-4)
        if c.loss not in ("huber", "mse"):
            raise ValueError(f"unknown loss {c.loss!r} (use huber or mse)")
        self.counters = Counters()
        self.rng = np.random.default_rng(seed)

    # -- acting ---------------------------------------------------------------------------

    @torch.inference_mode()
    def act(self, stacks: np.ndarray, epsilon: float) -> np.ndarray:
        """Epsilon-greedy actions for a batch of observations, one forward pass."""
        n = stacks.shape[0]
        greedy = self.q(torch.from_numpy(stacks)).argmax(1).numpy()
        explore = self.rng.random(n) < epsilon
        return np.where(explore, self.rng.integers(0, self.config.n_actions, n), greedy)

    # -- learning -------------------------------------------------------------------------

    def update(self, batch: Batch) -> np.ndarray:
        """One gradient step on a minibatch; returns the TD errors."""
        c = self.config
        obs = torch.from_numpy(batch.obs)
        nxt = torch.from_numpy(batch.next_obs)
        act = torch.from_numpy(batch.actions)
        ret = torch.from_numpy(batch.returns) * c.reward_scale
        mask = torch.from_numpy(batch.not_done * batch.discounts)
        with torch.autocast("cpu", dtype=torch.bfloat16, enabled=c.bf16):
            with torch.no_grad():
                if c.double:
                    a = self.q(nxt).argmax(1, keepdim=True)
                    nq = self.target(nxt).gather(1, a).squeeze(1)
                else:
                    nq = self.target(nxt).max(1).values
                y = ret + mask * nq.float()
            pred = self.q(obs).gather(1, act.unsqueeze(1)).squeeze(1).float()
        td = y - pred
        if c.loss == "huber":
            per = F.smooth_l1_loss(pred, y, reduction="none")
        else:
            per = F.mse_loss(pred, y, reduction="none")
        loss = per.mean()
        self.opt.zero_grad(set_to_none=True)
        loss.backward()
        if c.grad_clip > 0:
            torch.nn.utils.clip_grad_norm_(self.q.parameters(), c.grad_clip)
        self.opt.step()
        self.counters.updates += 1
        if self.counters.updates % c.target_update == 0:
            self.target.load_state_dict(self.q.state_dict())
        self.last_loss = float(loss.detach())
        return td.detach().numpy()

    # -- checkpoints ----------------------------------------------------------------------

    def state(self, extra: dict[str, Any] | None = None) -> dict[str, Any]:
        return {
            "format": CHECKPOINT_FORMAT,
            "config": asdict(self.config),
            "q": self.q.state_dict(),
            "target": self.target.state_dict(),
            "optimizer": self.opt.state_dict(),
            "counters": asdict(self.counters),
            "extra": extra or {},
        }

    def save(self, path: str | Path, extra: dict[str, Any] | None = None,
             with_optimizer: bool = True) -> None:
        """Write a checkpoint atomically (a crash mid-save never leaves a torn file)."""
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        state = self.state(extra)
        if not with_optimizer:
            state.pop("optimizer")
            state.pop("target")
        tmp = path.with_name(path.name + ".tmp")
        torch.save(state, tmp)
        os.replace(tmp, path)

    @classmethod
    def load(cls, path: str | Path, seed: int = 0, overrides: dict[str, Any] | None = None) -> "Learner":
        """A learner restored from ``path``; raises CheckpointError with a one-line message."""
        state = read_checkpoint(path)
        cfg = _known(LearnerConfig, state["config"])
        cfg.setdefault("obs", "frames")    # checkpoints from before the obs field are all the paper's CNN
        arch = {k: cfg[k] for k in ("n_actions", "dueling", "obs")}
        cfg.update(overrides or {})
        cfg.update(arch)       # the architecture always comes from the checkpoint
        learner = cls(LearnerConfig(**cfg), seed=seed)
        learner.q.load_state_dict(state["q"])
        learner.target.load_state_dict(state.get("target", state["q"]))
        if "optimizer" in state:
            try:
                learner.opt.load_state_dict(state["optimizer"])
            except ValueError:
                pass   # optimizer changed between runs: start it fresh
        c = state.get("counters", {})
        learner.counters = Counters(**_known(Counters, c))
        learner.extra = state.get("extra", {})
        return learner


def read_checkpoint(path: str | Path) -> dict[str, Any]:
    """Read and validate a checkpoint file; raises CheckpointError (one line) on any problem."""
    path = Path(path)
    if not path.is_file():
        raise CheckpointError(f"DQN checkpoint {path} not found: train one with "
                              f"`tournament train dqn --checkpoint {path}`")
    try:
        data = path.read_bytes()
        state = torch.load(io.BytesIO(data), map_location="cpu", weights_only=True)
    except Exception as exc:  # torch raises many kinds for a bad file
        raise CheckpointError(f"DQN checkpoint {path} is unreadable or corrupt "
                              f"({type(exc).__name__}): retrain it or restore the file") from None
    if (not isinstance(state, dict) or state.get("format") != CHECKPOINT_FORMAT or "q" not in state
            or not isinstance(state.get("config"), dict)):
        raise CheckpointError(f"{path} is not a robozoo DQN checkpoint: retrain it or restore the file")
    return state


def load_policy_net(path: str | Path, state: dict[str, Any] | None = None) -> torch.nn.Module:
    """Just the online network of a checkpoint, in eval mode (for the ``dqn`` bot)."""
    state = state if state is not None else read_checkpoint(path)
    cfg = state["config"]
    net = make_network(cfg.get("obs", "frames"), cfg.get("n_actions", N_ACTIONS), cfg.get("dueling", False))
    try:
        net.load_state_dict(state["q"])
    except RuntimeError:
        raise CheckpointError(f"DQN checkpoint {path} does not match the network: "
                              f"retrain it or restore the file") from None
    net.eval()
    return net
