"""The robozoo arena: Robocode 1.9 rules as a PettingZoo environment.

``arena.parallel_env(...)`` gives the ParallelEnv and ``arena.env(...)`` its AEC form. A whole
battle of named bots is ``bots.battle.run_battle`` (the bots layer sits above the arena).
"""
from arena.commands import Intent
from arena.engine import Arena, ArenaConfig


def parallel_env(**kwargs):
    """The arena as a PettingZoo ParallelEnv (see ``arena.pettingzoo_env.RobocodeParallelEnv``)."""
    from arena.pettingzoo_env import RobocodeParallelEnv
    return RobocodeParallelEnv(**kwargs)


def env(**kwargs):
    """The arena as a PettingZoo AEC env (``parallel_to_aec`` of ``parallel_env``)."""
    from pettingzoo.utils.conversions import parallel_to_aec
    return parallel_to_aec(parallel_env(**kwargs))


__all__ = ["Arena", "ArenaConfig", "Intent", "parallel_env", "env"]
