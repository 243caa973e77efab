"""Wrappers for the arena's PettingZoo env.

``black_death(env)``: every agent of an episode stays in ``env.agents`` until all of them are
done; a dead agent observes zeros and gets reward 0. This is SuperSuit's ``black_death_v3``
with its episode end fixed: SuperSuit 3.11 ends the episode only when every agent is both
terminated *and* truncated, which never happens here (a round ends in terminations), so the
next step fails with "call reset() before step()". Use it in the usual recipe::

    env = robozoo.arena.wrappers.black_death(robozoo.bots.envs.parallel_env(opponents=["walls"]))
    env = supersuit.frame_stack_v2(env, 4)
    venv = supersuit.pettingzoo_env_to_vec_env_v1(env)
"""
from __future__ import annotations

import numpy as np
from gymnasium import spaces
from pettingzoo.utils.wrappers import BaseParallelWrapper


class BlackDeath(BaseParallelWrapper):
    """Dead agents stay until the episode's end, observing zeros (see the module docstring)."""

    def __init__(self, env):
        super().__init__(env)
        for agent in env.possible_agents:
            if not isinstance(env.observation_space(agent), spaces.Box):
                raise ValueError(f"black_death needs Box observations, {agent} has {env.observation_space(agent)}")

    def reset(self, seed=None, options=None):
        obs, infos = self.env.reset(seed=seed, options=options)
        self.agents = list(self.env.agents)
        self._terminated = dict.fromkeys(self.agents, False)
        return obs, infos

    def step(self, actions):
        live = self.env.agents
        obs, rews, terms, truncs, infos = self.env.step({a: actions[a] for a in live if a in actions})
        for a in terms:
            self._terminated[a] = self._terminated[a] or terms[a]
        done = not self.env.agents
        out_obs, out_rews, out_terms, out_truncs, out_infos = {}, {}, {}, {}, {}
        for a in self.agents:
            out_obs[a] = obs[a] if a in obs else np.zeros_like(self.observation_space(a).low)
            out_rews[a] = rews.get(a, 0.0)
            out_infos[a] = infos.get(a, {})
            out_terms[a] = done and self._terminated[a]
            out_truncs[a] = done and not self._terminated[a]
        if done:
            self.agents = []
        return out_obs, out_rews, out_terms, out_truncs, out_infos


def black_death(env) -> BlackDeath:
    """``BlackDeath(env)``: SuperSuit's ``black_death_v3`` with the episode end fixed."""
    return BlackDeath(env)


_SB3_CLASS = None


def sb3_vec_env(venv):
    """SuperSuit's SB3 wrapper around a gymnasium-style vector env, with a working ``seed``.

    ``concat_vec_envs_v1(..., base_class="stable_baselines3")`` returns a wrapper whose ``seed``
    (called by every SB3 algorithm given ``seed=``) and ``reset(seed=...)`` fail in SuperSuit
    3.11 (its ConcatVecEnv has no ``seed``). Build the vector env with ``base_class="gymnasium"``
    and wrap it here instead: the seed reaches copy ``i`` of the env at the next reset as
    ``seed + i``, through the env's own ``reset(seed=...)``::

        venv = supersuit.concat_vec_envs_v1(supersuit.pettingzoo_env_to_vec_env_v1(env), 4,
                                            base_class="gymnasium")
        venv = robozoo.arena.wrappers.sb3_vec_env(venv)       # then PPO("MlpPolicy", venv, seed=0)
    """
    global _SB3_CLASS
    if _SB3_CLASS is None:
        from supersuit.vector.sb3_vector_wrapper import SB3VecEnvWrapper

        class SeededSB3VecEnv(SB3VecEnvWrapper):
            _pending_seed = None

            def seed(self, seed=None):
                self._pending_seed = seed
                return [None if seed is None else seed + i for i in range(self.num_envs)]

            def reset(self, seed=None, options=None):
                seed = self._pending_seed if seed is None else seed
                self._pending_seed = None
                observations, self.reset_infos = self.venv.reset(seed=seed, options=options)
                return observations

        _SB3_CLASS = SeededSB3VecEnv
    return _SB3_CLASS(venv)
