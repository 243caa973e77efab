"""The frame pipeline as an observation wrapper on the PettingZoo arena env.

    from robozoo.arena import parallel_env
    from robozoo.agents.dqn.wrappers import ParallelKnowledgeFrames
    env = ParallelKnowledgeFrames(parallel_env(num_robots=2))
    obs, infos = env.reset(seed=1)          # obs[agent]: (4, 80, 80) uint8

Each agent's observation becomes the stack of its last 4 knowledge frames (``robozoo.agents.dqn.knowledge``
fed with that agent's own ``infos[agent]["events"]``), drawn exactly as the ``dqn`` bot draws them.
``infos[agent]["energy_reward"]`` carries the paper's reward (eq. 3). An episode is one round,
so a dead agent simply leaves ``env.agents`` and every stack starts afresh at ``reset``: the
first frame of a round is repeated, never mixed with a previous round. (SuperSuit's
``frame_stack_v2`` would also be correct across deaths, but it pads a new episode with zeros and
stacks on the last axis; this wrapper matches ``frames.FrameStack``'s first-frame padding and the
network's channel-first input.)

Training uses the bot path (``robozoo.agents.dqn.train``), where each action is a whole Robocode command;
in this env one step is one tick, so a caller turns actions into commands itself.
"""
from __future__ import annotations

import numpy as np
from gymnasium import spaces
from pettingzoo.utils.wrappers import BaseParallelWrapper

from robozoo.arena.rewards import energy_reward
from robozoo.agents.dqn.frames import SIZE, FrameStack, render
from robozoo.agents.dqn.knowledge import Knowledge


class ParallelKnowledgeFrames(BaseParallelWrapper):
    """Observation wrapper: per-agent stacks of frames drawn from what that agent knows."""

    def __init__(self, env, stack: int = 4, infer_bullets: bool = True) -> None:
        super().__init__(env)
        self.stack_size = stack
        self.infer_bullets = infer_bullets
        self._space = spaces.Box(0, 255, (stack, SIZE, SIZE), dtype=np.uint8)
        self._know: dict[str, Knowledge] = {}
        self._stacks: dict[str, FrameStack] = {}
        self._energy: dict[str, tuple[float, float]] = {}

    def observation_space(self, agent: str) -> spaces.Box:
        return self._space

    def reset(self, seed: int | None = None, options: dict | None = None):
        _, infos = self.env.reset(seed=seed, options=options)
        self._know = {a: Knowledge(self.infer_bullets) for a in self.env.agents}
        self._stacks = {a: FrameStack(self.stack_size) for a in self.env.agents}
        self._energy = {}
        obs = {a: self._observe(a, infos[a]) for a in self.env.agents}
        return obs, infos

    def step(self, actions: dict):
        _, rewards, terms, truncs, infos = self.env.step(actions)
        obs = {}
        for agent, info in infos.items():
            know = self._know[agent]
            for e in info.get("events", []):
                know.handle(info["status"], e)
            obs[agent] = self._observe(agent, info)
        return obs, rewards, terms, truncs, infos

    def _observe(self, agent: str, info: dict) -> np.ndarray:
        status, know = info["status"], self._know[agent]
        a, r = status.energy, know.rival_energy(status.others)
        a0, r0 = self._energy.get(agent, (a, r))
        info["energy_reward"] = energy_reward(a0, a, r0, r)
        self._energy[agent] = (a, r)
        return self._stacks[agent].push(render(know.scene(status)))
