"""The robozoo arena: Robocode 1.9 rules as a PettingZoo environment.

``arena.parallel_env(...)`` gives the ParallelEnv, ``arena.env(...)`` its AEC form, and
``arena.run_battle(...)`` runs a whole battle of plugin bots.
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


def run_battle(*args, **kwargs):
    """Run a whole battle of plugin bots; see ``arena.battle.run_battle``."""
    from arena.battle import run_battle as _run
    return _run(*args, **kwargs)


__all__ = ["Arena", "ArenaConfig", "Intent", "parallel_env", "env", "run_battle"]
