"""The paper's Q-network (section 3.3, Fig. 5), with an optional dueling head, and the MLP of
the vector-observation control (``VectorQNetwork``).

Input: a stack of 4 grey-scale 80x80 frames as uint8 (B, 4, 80, 80). Layers: conv 16@8x8/4, ReLU;
conv 32@4x4/2, ReLU; fully connected 256, ReLU; linear, one Q-value per action.
For 80x80 input the convolutions give 19x19x16 then 8x8x32, so the flatten size is 2048.
"""
from __future__ import annotations

import torch
from torch import nn

FRAME_SIZE = 80
STACK = 4
N_ACTIONS = 5
FLATTEN = 32 * 8 * 8   # 2048 for 80x80 input


class QNetwork(nn.Module):
    """Paper DQN: conv(16,8,4)-ReLU-conv(32,4,2)-ReLU-fc256-ReLU-linear(n_actions).

    ``dueling=True`` replaces the last two layers by a value stream and an advantage stream
    (each fc256 then linear), combined as V + A - mean(A) (Wang et al. 2016).
    """

    def __init__(self, n_actions: int = N_ACTIONS, stack: int = STACK, dueling: bool = False,
                 channels_last: bool = True) -> None:
        super().__init__()
        self.n_actions = n_actions
        self.dueling = dueling
        # channels-last minibatches measured 1.6x faster than NCHW with oneDNN on an AVX-512 CPU, and
        # 1.06x and 1.08x on an AVX2-only AMD EPYC (`python -m tools.dqn.bench --formats`)
        self.channels_last = channels_last
        self.features = nn.Sequential(
            nn.Conv2d(stack, 16, kernel_size=8, stride=4), nn.ReLU(),
            nn.Conv2d(16, 32, kernel_size=4, stride=2), nn.ReLU(),
            nn.Flatten(),
        )
        if dueling:
            self.value = nn.Sequential(nn.Linear(FLATTEN, 256), nn.ReLU(), nn.Linear(256, 1))
            self.advantage = nn.Sequential(nn.Linear(FLATTEN, 256), nn.ReLU(), nn.Linear(256, n_actions))
        else:
            self.head = nn.Sequential(nn.Linear(FLATTEN, 256), nn.ReLU(), nn.Linear(256, n_actions))
        if self.channels_last:
            self.features.to(memory_format=torch.channels_last)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        """Q-values (B, n_actions) for frames (B, stack, 80, 80), uint8 in 0..255 or float in 0..1."""
        if x.dtype == torch.uint8:
            x = x.float().mul_(1.0 / 255.0)
        if self.channels_last and x.shape[0] >= 8:   # it pays for minibatches; single states run faster as NCHW
            x = x.contiguous(memory_format=torch.channels_last)
        h = self.features(x)
        if self.dueling:
            a = self.advantage(h)
            return self.value(h) + a - a.mean(dim=1, keepdim=True)
        return self.head(h)


def parameter_count(net: nn.Module) -> int:
    """Number of trainable parameters."""
    return sum(p.numel() for p in net.parameters() if p.requires_grad)


class VectorQNetwork(nn.Module):
    """MLP on the knowledge vector (``robozoo.agents.dqn.observation``): fc-ReLU-fc-ReLU-linear.

    The same head shapes as ``QNetwork`` (``dueling`` works the same way); only the input differs.
    """

    def __init__(self, n_actions: int = N_ACTIONS, n_inputs: int = 19, hidden: int = 256,
                 dueling: bool = False) -> None:
        super().__init__()
        self.n_actions = n_actions
        self.dueling = dueling
        self.features = nn.Sequential(nn.Linear(n_inputs, hidden), nn.ReLU())
        if dueling:
            self.value = nn.Sequential(nn.Linear(hidden, hidden), nn.ReLU(), nn.Linear(hidden, 1))
            self.advantage = nn.Sequential(nn.Linear(hidden, hidden), nn.ReLU(), nn.Linear(hidden, n_actions))
        else:
            self.head = nn.Sequential(nn.Linear(hidden, hidden), nn.ReLU(), nn.Linear(hidden, n_actions))

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        """Q-values (B, n_actions) for float observations (B, n_inputs)."""
        h = self.features(x.float())
        if self.dueling:
            a = self.advantage(h)
            return self.value(h) + a - a.mean(dim=1, keepdim=True)
        return self.head(h)


def make_network(obs: str, n_actions: int, dueling: bool = False) -> nn.Module:
    """The Q-network for an observation kind: ``frames`` (the paper's CNN) or ``vector`` (MLP)."""
    from robozoo.agents.dqn.frames import FRAME_STYLES
    if obs in FRAME_STYLES:
        return QNetwork(n_actions, dueling=dueling)
    if obs == "vector":
        from robozoo.agents.dqn.observation import VECTOR_FEATURES
        return VectorQNetwork(n_actions, VECTOR_FEATURES, dueling=dueling)
    raise ValueError(f"unknown observation kind {obs!r} (use frames or vector)")
