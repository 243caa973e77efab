"""Macro actions and the decide-every-k-ticks loop shared by the Q-learning bots (qbot, net).

Every ``decision_ticks`` ticks the bot picks one of ``ACTIONS`` and holds it. Movement actions
set how the body moves (advance, retreat, strafe either way); fire actions keep the last movement
and fire one bullet of that power as soon as the gun (always tracking with linear lead) is on
target. The reward of a decision is the bullet damage dealt minus the damage taken while it was
held (scaled by ``REWARD_SCALE``), plus ``WIN_REWARD`` / ``-DEATH_PENALTY`` at the round's end.
"""
from __future__ import annotations

from robozoo.bots.actions import LEAD, MACRO_TICKS, MOVES, STRAFE_DISTANCE, STRAFE_GAIN
from robozoo.bots.community.common import CommunityBot

# the tactics' moves (robozoo.bots.actions) in the order the learned parameters index them, then fire
MOVEMENTS = ("advance", "retreat", "strafe_cw", "strafe_ccw")
assert sorted(MOVEMENTS) == sorted(MOVES), "the community bots move as the tactics do"
ACTIONS = (*MOVEMENTS, "fire_1", "fire_2", "fire_3")
FIRE_POWER = {"fire_1": 1.0, "fire_2": 2.0, "fire_3": 3.0}
REWARD_SCALE = 0.1
WIN_REWARD = 5.0
DEATH_PENALTY = 5.0


class MacroBot(CommunityBot):
    """Calls ``choose(obs)`` every ``decision_ticks`` and ``learn(...)`` on each transition."""

    decision_ticks = MACRO_TICKS       # the tactics' decision period
    strafe_distance = STRAFE_DISTANCE   # strafing steers gently toward this distance (the tactics')
    lead = LEAD

    def begin_round(self) -> None:
        self.action = 0
        self.movement = "strafe_cw"
        self.pending_power = 0.0
        self.next_decision = 0
        self.prev_obs = None
        self.prev_score = 0.0
        self.finished = False

    # ---------------------------------------------------------------- hooks for subclasses
    def observe(self):
        """The state the learner sees now."""
        raise NotImplementedError

    def choose(self, obs) -> int:
        raise NotImplementedError

    def learn(self, obs, action: int, reward: float, next_obs, done: bool) -> None:
        """One Q-learning transition; the default learns nothing."""

    # ---------------------------------------------------------------- the loop
    def act(self) -> None:
        if self.time >= self.next_decision and not self.finished:
            self._decide()
        self._apply()

    def _decide(self) -> None:
        obs = self.observe()
        score = (self.dealt - self.taken) * REWARD_SCALE
        if self.prev_obs is not None:
            self.learn(self.prev_obs, self.action, score - self.prev_score, obs, False)
        self.prev_obs, self.prev_score = obs, score
        self.action = self.choose(obs)
        name = ACTIONS[self.action]
        if name in FIRE_POWER:
            self.pending_power = FIRE_POWER[name]
        else:
            self.movement = name
            self.pending_power = 0.0
            if name == "strafe_cw":
                self.move_dir = 1
            elif name == "strafe_ccw":
                self.move_dir = -1
        self.next_decision = self.time + self.decision_ticks

    def _apply(self) -> None:
        if self.movement == "advance":
            self.advance()
        elif self.movement == "retreat":
            self.retreat()
        else:
            self.orbit(self.strafe_distance, STRAFE_GAIN)
        if self.pending_power:
            if self.aim_and_fire(self.pending_power, self.lead):
                self.pending_power = 0.0
        else:
            self.aim_gun(1.0, self.lead)

    def _end(self, reward: float) -> None:
        if self.finished:
            return
        self.finished = True
        if self.prev_obs is not None:
            score = (self.dealt - self.taken) * REWARD_SCALE
            self.learn(self.prev_obs, self.action, score - self.prev_score + reward, None, True)

    def on_win(self, e) -> None:
        self._end(WIN_REWARD)

    def on_death(self, e) -> None:
        self._end(-DEATH_PENALTY)
