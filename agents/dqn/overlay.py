"""What a DQN robot saw and thought, decision by decision, for the replay overlay.

``watching(cls, log)`` is a subclass of a DQN robot class (``DQNRobot`` or one of its kin) that
plays exactly as ``cls`` does with its greedy policy, and writes every decision into ``log``:
the round and tick, the newest 80x80 input frame, the Q-values and the chosen action.
``tournament replay --dqn`` reruns a recorded battle with it (the battles are deterministic, and
the rerun is checked against the recording) and draws the frames and Q-values beside the arena.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from robozoo.agents.dqn.bot import DQNRobot, GreedyPolicy, default_policy


@dataclass
class DecisionLog:
    """Decisions of one robot: (round, tick), the newest frame, the Q-values, the action."""

    actions: tuple[str, ...] = ()
    when: list[tuple[int, int]] = field(default_factory=list)
    frames: list[np.ndarray] = field(default_factory=list)
    q: list[np.ndarray] = field(default_factory=list)
    chosen: list[int] = field(default_factory=list)
    now: tuple[int, int] = (0, 0)


class RecordingPolicy(GreedyPolicy):
    """``GreedyPolicy``'s decisions, with the Q-values kept (same network, same draws)."""

    def __init__(self, inner: GreedyPolicy, log: DecisionLog):
        super().__init__(inner.net, inner.actions, inner.epsilon, inner.seed, inner.obs, inner.opening_scan, inner.repeat)
        self.log = log
        log.actions = tuple(inner.actions)

    def observe(self, frame: np.ndarray, reward: float) -> int:
        s = frame if self.obs == "vector" else self.stack.push(frame)
        with self._torch.no_grad():
            q = self.net(self._torch.from_numpy(s[None]))[0].float().numpy()
        a = self._explore()
        if a is None:
            a = int(np.argmax(q))       # torch's argmax: the first of equal maxima, as numpy's
        self.counts[a] += 1
        log = self.log
        log.when.append(log.now)
        log.frames.append(np.asarray(log.frame if self.obs == "vector" else frame, np.uint8))
        log.q.append(q.astype(np.float64))
        log.chosen.append(a)
        return a


def watching(cls: type, log: DecisionLog, name: str | None = None) -> type:
    """A subclass of the DQN robot class ``cls`` that logs its decisions into ``log``; it keeps
    ``cls``'s robot name (``name``, by default ``cls``'s) so the battle is the same battle."""
    if not (isinstance(cls, type) and issubclass(cls, DQNRobot)):
        raise TypeError(f"{cls!r} is not a DQN robot class")

    def observation(self, kind: str = "frames"):
        log.now = (self.round_num, self.time)
        if kind == "vector":
            log.frame = self.frame()
        return cls.observation(self, kind)

    def run(self):
        if self._policy is None:
            if getattr(self.battle, "dqn_policy", None) is None:
                self.battle.dqn_policy = RecordingPolicy(default_policy(cls.checkpoint), log)
            self._policy = self.battle.dqn_policy
        yield from cls.run(self)

    return type(name or cls.__name__, (cls,), {"observation": observation, "run": run,
                                                "__module__": cls.__module__,
                                                "__doc__": f"{cls.__name__}, logging its decisions"})


def is_dqn(cls: object) -> bool:
    return isinstance(cls, type) and issubclass(cls, DQNRobot) and cls.policy is None
