"""The robozoo arena: Robocode 1.9 rules as a PettingZoo environment.

``arena.parallel_env(...)`` gives the ParallelEnv, ``arena.env(...)`` its AEC form and
``arena.raw_env(...)`` the AEC form without PettingZoo's order-enforcing wrapper (arguments:
``robozoo.arena.pettingzoo_env``). A whole battle of named bots is ``robozoo.bots.battle.run_battle``; the
Gymnasium env and bots by name are in ``robozoo.bots.envs`` (the bots layer sits above the arena).
"""
from robozoo.arena.commands import Intent
from robozoo.arena.engines import Arena
from robozoo.arena.settings import BattleSettings


def parallel_env(**kwargs):
    """The arena as a PettingZoo ParallelEnv (see ``robozoo.arena.pettingzoo_env``)."""
    from robozoo.arena.pettingzoo_env import parallel_env as make
    return make(**kwargs)


def env(**kwargs):
    """The arena as a PettingZoo AEC env, wrapped as PettingZoo's own envs are."""
    from robozoo.arena.pettingzoo_env import env as make
    return make(**kwargs)


def raw_env(**kwargs):
    """The AEC env without the order-enforcing wrapper."""
    from robozoo.arena.pettingzoo_env import raw_env as make
    return make(**kwargs)


__all__ = ["Arena", "BattleSettings", "Intent", "parallel_env", "env", "raw_env"]
