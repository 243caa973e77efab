"""The arena as an RL environment against built-in or plugin bots, by name.

    import gymnasium
    import robozoo                                             # registers robozoo/Arena-v0
    env = gymnasium.make("robozoo/Arena-v0", opponent="walls", action_type="discrete")

    from robozoo.bots.envs import parallel_env                 # PettingZoo, bots by name
    penv = parallel_env(opponents=["walls", "path/x.py:Bot"], action_type="normalized")

``parallel_env``/``env``/``raw_env`` are ``robozoo.arena.pettingzoo_env``'s with ``opponents`` resolved by
the registry (names, ``sample.Walls`` aliases, plugin entry points, ``path/file.py:Class``) and
played by ``BotDriver``, as in tournaments. ``ArenaEnv`` is a single-agent Gymnasium env: one
learner against one or more bots, one episode per round (``reset()`` plays the battle's next
round, ``reset(seed=s)`` starts a new battle).

ArenaEnv arguments (keywords; anything else goes to ``robozoo.arena.pettingzoo_env.parallel_env``:
``width``, ``height``, ``gun_cooling_rate``, ``inactivity_time``, ``render_scale``, ...):

==============  ============  ==================================================================
argument        default       meaning
==============  ============  ==================================================================
opponent        "walls"       a bot name or spec, or a list of them (``opponents=`` works too)
action_type     "normalized"  ``"normalized"``: ``Box(6)`` in [-1, 1]; ``"raw"``: ``Box(6)`` in
                              Robocode units; ``"discrete"``: ``Discrete(len(actions))``
actions         "paper"       discrete actions: ``"paper"`` (``PAPER_ACTIONS``: turn right/left
                              10 deg, ahead/back 5 px, fire 1, each a blocking call that completes
                              before the next decision, as in the paper), ``"tactics"`` (the DQN's
                              8-tick macros ``TACTICS_ACTIONS``: strafe either way, advance or
                              retreat, with radar lock and lead-aimed fire of power 1 or 3), or a
                              tuple of names from both
action_repeat   1             Box actions: ticks per step; discrete: the action runs again until
                              this many ticks have passed (a blocking action always completes)
reward          "score"       ``"score"``, ``"energy"`` (the paper's eq. 3) or ``f(env, agent, events)``
                              (``env``: the underlying parallel env, ``ArenaEnv.penv``)
max_cycles      None          steps (decisions) per episode; then it is truncated
name            "learner"     the learner's robot name
render_mode     None          ``"rgb_array"`` or ``"human"``
==============  ============  ==================================================================

Observation: ``Box(33)``, the parallel env's (``robozoo.arena.pettingzoo_env.OBS_FIELDS``); event flags
cover every tick of the step. ``info``: ``status``, ``events`` (all of the step's), ``ticks``
(``(status, events)`` of each tick, what ``robozoo.agents.dqn.gym_frames.KnowledgeFrames`` draws from),
with ``"discrete"`` ``action_mask`` (every action always allowed), and at the episode's end ``won``
(the learner outlived every opponent) and ``scores``. With
Box actions the learner is an AdvancedRobot (its commands are an AdvancedRobot's ``set*`` calls);
with ``"discrete"`` it is the ``dqn`` bot's own robot (``robozoo.bots.learner.LearnerRobot``, a
basic Robot: no wall damage, fire assist), so a policy trained here plays tournaments by the same
rules; with the paper's actions its gun and radar stay fixed to the body.
"""
from __future__ import annotations

from typing import Sequence

import gymnasium
import numpy as np
from gymnasium import spaces

from robozoo.arena import pettingzoo_env as _pz
from robozoo.arena import validation
from robozoo.arena.commands import Intent
from robozoo.bots.actions import PAPER_ACTIONS, TACTICS_ACTIONS
from robozoo.bots.driver import BotDriver
from robozoo.bots.learner import LearnerRobot, learner_class
from robozoo.bots.registry import bot_name, resolve

ACTION_SETS = {"paper": PAPER_ACTIONS, "tactics": TACTICS_ACTIONS}
# the Gymnasium and vector envs' action types; "discrete" is the paper's blocking calls (or the
# tactics macros), where the PettingZoo env's "commands" are the same actions as one-tick commands
ACTION_TYPES = ("raw", "normalized", "discrete")


class DriverFactory:
    """Builds a fresh ``BotDriver`` of one bot (the opponents of a new battle)."""

    def __init__(self, spec: str | type):
        self.cls = resolve(spec)
        self.name = bot_name(spec)
        self.advanced = bool(getattr(self.cls, "advanced", False))

    def __call__(self) -> BotDriver:
        return BotDriver(self.cls, self.name)


def opponent(spec: str | type) -> DriverFactory:
    """A bot name or spec as an arena opponent (a factory of its driver)."""
    return DriverFactory(spec)


def _opponents(opponents) -> list:
    if isinstance(opponents, (str, type)):
        opponents = [opponents]
    return [DriverFactory(o) if isinstance(o, (str, type)) else o for o in opponents]


def parallel_env(opponents: Sequence = (), **kwargs):
    """``robozoo.arena.pettingzoo_env.parallel_env`` with opponents by name (see its table)."""
    return _pz.parallel_env(opponents=_opponents(opponents), **kwargs)


def raw_env(opponents: Sequence = (), **kwargs):
    return _pz.raw_env(opponents=_opponents(opponents), **kwargs)


def env(opponents: Sequence = (), **kwargs):
    return _pz.env(opponents=_opponents(opponents), **kwargs)


# ---------------------------------------------------------------------- the single-agent env
DECIDE = object()       # what the learner's program yields when it wants the next action


class _Learner(LearnerRobot):
    """The env's learner robot: the ``dqn`` bot's robot (``robozoo.bots.learner.LearnerRobot``, a
    basic Robot), each decision one action, a blocking call or a tactics macro. ``decide()`` is
    where the action comes from: the env's step (it yields ``DECIDE`` and is sent the action), or a
    subclass's own choice (a recorded sequence, a policy)."""

    def decide(self):
        return (yield DECIDE)


class _LearnerProgram(BotDriver):
    """The learner's robot, driven as every bot is (``BotDriver``: the same peer and the same
    per-battle state across rounds), stopping at each ``DECIDE`` for the env's action. Make one
    per battle. The learner's code is robozoo's, so an error in it is raised, not scored as a crash."""

    def __init__(self, actions: tuple[str, ...], name: str = "learner"):
        super().__init__(learner_class(actions, _Learner), name)
        self.yielded = None

    def _advance(self) -> Intent:
        self.yielded = next(self._program)
        return self.peer.cmd

    def start(self, status) -> None:
        """Build the round's robot and run it to its first decision."""
        self.start_round(status)
        if self.crashed:
            raise RuntimeError(f"the learner's robot failed to start: {self.error}")
        if self.yielded is not DECIDE:
            raise RuntimeError("the learner's program must start with a decision")

    def act(self, action: int) -> Intent:
        """Start ``action``; the commands of its first tick."""
        self.yielded = self._program.send(action)
        if self.yielded is DECIDE:
            raise RuntimeError("an action must take at least one tick")
        return self.peer.cmd

    def step(self, status, events) -> Intent | None:
        """One tick's status and events in; the next tick's commands, or None when the action is done."""
        self.peer.update(status, events)
        self._advance()
        return None if self.yielded is DECIDE else self.peer.cmd

    def close(self) -> None:
        self._close()


def learner_args(action_type: str, actions, action_repeat: int, max_cycles: int | None) -> tuple[str, ...]:
    """Check the learner's arguments of the Gym and vector envs (one line each); the action names."""
    if action_type not in ACTION_TYPES:
        raise ValueError(f"action_type {action_type!r} is not one of {', '.join(ACTION_TYPES)}")
    if int(action_repeat) < 1:
        raise ValueError("action_repeat must be at least 1")
    if max_cycles is not None and max_cycles < 1:
        raise ValueError(f"max_cycles must be at least 1 (or None: the round decides), got {max_cycles!r}")
    if isinstance(actions, str):
        if actions not in ACTION_SETS:
            raise ValueError(f"actions {actions!r}: choose {', '.join(ACTION_SETS)} or a tuple of names")
        actions = ACTION_SETS[actions]
    actions = tuple(actions)
    unknown = [a for a in actions if a not in PAPER_ACTIONS + TACTICS_ACTIONS]
    if unknown or not actions:
        raise ValueError(f"unknown actions {unknown}: use names from {PAPER_ACTIONS + TACTICS_ACTIONS}")
    return actions


class ArenaEnv(_pz.NoCopy, gymnasium.Env):
    """One learner against bots; see the module docstring for the arguments and spaces."""

    metadata = {"render_modes": ["human", "rgb_array"], "render_fps": _pz.metadata["render_fps"]}

    def __init__(self, opponent: str | Sequence = "walls", opponents: Sequence | None = None,
                 action_type: str = "normalized", actions: str | Sequence[str] = "paper",
                 action_repeat: int = 1, reward="score", max_cycles: int | None = None,
                 name: str = "learner", render_mode: str | None = None, **kwargs):
        actions = learner_args(action_type, actions, action_repeat, max_cycles)
        self.discrete = action_type == "discrete"
        self.actions = actions
        self.action_repeat = int(action_repeat)
        self.max_cycles = max_cycles
        self.name = name
        self.render_mode = render_mode
        # Box actions: an AdvancedRobot's set* commands; discrete: the dqn bot's robot, a basic Robot
        self.penv = parallel_env(opponents=opponents if opponents is not None else opponent, names=[name],
                                 advanced=bool(_Learner.advanced) if self.discrete else True,
                                 action_type="raw" if self.discrete else action_type,
                                 action_repeat=1 if self.discrete else self.action_repeat,
                                 reward=reward, render_mode=render_mode, **kwargs)
        self.observation_space = self.penv.observation_space(name)
        self.action_space = spaces.Discrete(len(actions)) if self.discrete else self.penv.action_space(name)
        self._program = None
        self._battle = None
        self._done = True

    def _in_battle(self) -> bool:
        return self.penv._in_battle()

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        obs, infos = self.penv.reset(seed=seed, options=options)
        info = infos[self.name]
        info["ticks"] = []
        if self.discrete:
            if self._battle is not self.penv.arena:      # a new battle: a new learner driver
                if self._program is not None:
                    self._program.close()
                self._program = _LearnerProgram(self.actions, self.name)
                self._battle = self.penv.arena
            self._program.start(info["status"])
        self._steps = 0
        self._done = False
        if self.discrete:           # every action is always allowed (a blocking call on a hot gun waits)
            info["action_mask"] = np.ones(len(self.actions), dtype=np.int8)
        return obs[self.name], info

    def step(self, action):
        if self._done:
            raise RuntimeError("call reset() before step(): the episode is over")
        me = self.name
        penv = self.penv
        total, ticks, events = 0.0, [], []
        if not self.discrete:
            obs, rew, term, trunc, infos = penv.step({me: action})
            info = infos[me]
            total, term = rew[me], term[me]
            ticks.append((info["status"], info["events"]))
            events = info["events"]
        else:
            a = validation.discrete_action(me, action, self.actions)
            intent = self._program.act(a)
            while True:
                _, rew, terms, _, infos = penv.step({me: intent})
                info = infos[me]
                total += rew[me]
                ticks.append((info["status"], info["events"]))
                events.extend(info["events"])
                term = terms[me]
                if term:
                    break
                intent = self._program.step(info["status"], info["events"])
                if intent is None:
                    if len(ticks) >= self.action_repeat:
                        break
                    intent = self._program.act(a)
            obs = {me: penv.observe(me, events)}
        self._steps += 1
        trunc = not term and self.max_cycles is not None and self._steps >= self.max_cycles
        info = {"status": info["status"], "events": events, "ticks": ticks}
        if self.discrete:
            info["action_mask"] = np.ones(len(self.actions), dtype=np.int8)
        if term or trunc:
            self._done = True
            if self._program is not None:
                self._program.close()
            body = penv.arena.by_name[me]
            info["won"] = bool(body.alive and not any(b.alive for b in penv.arena.bodies if b is not body))
            info["scores"] = penv.scores()      # a truncated round is closed by the next reset()
        return obs[me], float(total), bool(term), bool(trunc), info

    def render(self):
        return self.penv.render()

    def close(self) -> None:
        self.penv.close()
