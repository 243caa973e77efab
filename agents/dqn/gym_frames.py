"""The DQN's 80x80 knowledge frames as a Gymnasium observation wrapper on ``robozoo.bots.envs.ArenaEnv``.

    import gymnasium, robozoo.bots.envs
    from robozoo.agents.dqn.gym_frames import KnowledgeFrames
    env = KnowledgeFrames(gymnasium.make("robozoo/Arena-v0", opponent="walls", action_type="discrete"))
    obs, info = env.reset(seed=1)           # (4, 80, 80) uint8, newest frame last

Each observation is the stack of the last ``stack`` frames drawn from what the learner knows
(``robozoo.agents.dqn.knowledge`` fed with every tick's status and events from ``info["ticks"]``), exactly
as the ``dqn`` bot draws them (``robozoo.agents.dqn.frames``). A new episode (round) starts with its first
frame repeated, as ``frames.FrameStack`` does. ``info["energy_reward"]`` is the paper's eq. 3 reward
from the learner's knowledge (the rivals' last scanned energies).
"""
from __future__ import annotations

import gymnasium
import numpy as np
from gymnasium import spaces

from robozoo.agents.dqn.frames import SIZE, FrameStack, render
from robozoo.agents.dqn.knowledge import Knowledge
from robozoo.arena.rewards import energy_reward


class KnowledgeFrames(gymnasium.Wrapper, gymnasium.utils.RecordConstructorArgs):
    """Observation wrapper: the learner's stacked knowledge frames (channel first). (The
    PettingZoo form is ``robozoo.agents.dqn.wrappers.ParallelKnowledgeFrames``.)"""

    def __init__(self, env: gymnasium.Env, stack: int = 4, infer_bullets: bool = True) -> None:
        gymnasium.utils.RecordConstructorArgs.__init__(self, stack=stack, infer_bullets=infer_bullets)
        super().__init__(env)
        self.stack_size = stack
        self.infer_bullets = infer_bullets
        self.observation_space = spaces.Box(0, 255, (stack, SIZE, SIZE), dtype=np.uint8)

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        _, info = self.env.reset(seed=seed, options=options)
        self._know = Knowledge(self.infer_bullets)
        self._stack = FrameStack(self.stack_size)
        self._energy = None
        return self._observe(info), info

    def step(self, action):
        _, reward, term, trunc, info = self.env.step(action)
        for status, events in info.get("ticks", ()):
            for e in events:
                self._know.handle(status, e)
        return self._observe(info), reward, term, trunc, info

    def _observe(self, info: dict) -> np.ndarray:
        status = info["status"]
        a, r = status.energy, self._know.rival_energy(status.others)
        a0, r0 = self._energy if self._energy is not None else (a, r)
        info["energy_reward"] = energy_reward(a0, a, r0, r)
        self._energy = (a, r)
        return self._stack.push(render(self._know.scene(status)))
