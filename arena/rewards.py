"""The rewards the envs pay, in one place: Robocode's score change and the paper's energy reward."""
from __future__ import annotations


def energy_reward(agent_prev: float, agent_now: float, rivals_prev: float, rivals_now: float) -> float:
    """Kayakoku et al.'s eq. (3): r_t = (A_t - A_{t-1}) + (R_{t-1} - R_t), own energy change minus the
    rivals' (their summed energies)."""
    return (agent_now - agent_prev) + (rivals_prev - rivals_now)
