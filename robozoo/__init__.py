"""robozoo: Robocode-faithful tank battles for Python.

The common entry points, with bots resolved by name (``"walls"``, ``"sample.Walls"``,
``"path/mybot.py:MyBot"``, a plugin's entry point):

    import robozoo
    result = robozoo.run_battle(["corners", "walls"], rounds=35, seed=1)
    penv = robozoo.parallel_env(opponents=["walls"], action_type="normalized")   # PettingZoo
    aec = robozoo.env(opponents=["walls"])                                         # its AEC form
    envs = robozoo.make_vec(1024, opponent="walls", action_type="normalized")       # Gymnasium VectorEnv

Importing robozoo registers the Gymnasium id ``robozoo/Arena-v0`` and the learnable presets
``robozoo/Duck-v0``, ``Walls-v0`` and ``Melee-v0`` (``PRESETS``), each for ``gymnasium.make`` and, with
``vectorization_mode="vector_entry_point"``, ``gymnasium.make_vec``; ``gymnasium.make(
"robozoo:robozoo/Arena-v0")`` imports it for you. The ids are registered at once when Gymnasium is
imported already, else the moment it is first imported (``robozoo.arena.lazy``): a process that
never uses Gymnasium (a tournament's, a sandboxed bot's) does not import it. The rooms are ``robozoo.arena`` (the rules and
the tick), ``robozoo.bots`` (the bot API, the registry and the shipped bots; a bot author writes
``from robozoo.bots import Robot``), ``robozoo.agents`` (learning) and ``robozoo.tournament``.
"""
from __future__ import annotations

ENV_ID = "robozoo/Arena-v0"

# Difficulty presets: the arena with a short field and capped rounds, where a standard PPO on the
# normalized controls visibly learns in minutes (README, "Learnable presets"). Each is
# robozoo/Arena-v0 with these keyword defaults; any keyword given to make() overrides them.
PRESETS = {
    "robozoo/Duck-v0": dict(opponent="sittingduck", width=400, height=400, max_cycles=500),
    "robozoo/Walls-v0": dict(opponent="walls", width=400, height=400, max_cycles=1000),
    "robozoo/Melee-v0": dict(opponents=["walls", "spinbot", "crazy"], width=600, height=600, max_cycles=1500),
}


def register_envs() -> None:
    """Register robozoo's Gymnasium ids (done on ``import robozoo``, or when Gymnasium is first
    imported after it; the env loads on first use)."""
    from gymnasium.envs.registration import register, registry
    for env_id, kwargs in {ENV_ID: {}, **PRESETS}.items():
        if env_id not in registry:
            register(id=env_id, entry_point="robozoo.bots.envs:ArenaEnv",
                     vector_entry_point="robozoo.bots.vector_env:make_vec", kwargs=dict(kwargs))


def run_battle(bots, **kwargs):
    """One battle of bots given by name (see ``robozoo.bots.battle.run_battle``)."""
    from robozoo.bots.battle import run_battle as run
    return run(bots, **kwargs)


def parallel_env(**kwargs):
    """The arena as a PettingZoo ParallelEnv with ``opponents`` by name (``robozoo.bots.envs``)."""
    from robozoo.bots.envs import parallel_env as make
    return make(**kwargs)


def env(**kwargs):
    """The arena as a PettingZoo AEC env with ``opponents`` by name (``robozoo.bots.envs``)."""
    from robozoo.bots.envs import env as make
    return make(**kwargs)


def make_vec(num_envs: int = 1, **kwargs):
    """The batched vector env (``robozoo.bots.vector_env.ArenaVectorEnv``): ``num_envs`` battles in one
    call a step; the same as ``gymnasium.make_vec("robozoo:robozoo/Arena-v0", num_envs,
    vectorization_mode="vector_entry_point", **kwargs)``."""
    from robozoo.bots.vector_env import make_vec as make
    return make(num_envs, **kwargs)


def black_death(env):
    """SuperSuit's ``black_death_v3`` for robozoo's parallel env, with the episode end fixed
    (``robozoo.arena.wrappers.black_death``)."""
    from robozoo.arena.wrappers import black_death as wrap
    return wrap(env)


def sb3_vec_env(venv):
    """SuperSuit's SB3 vector-env wrapper with a working ``seed`` (``robozoo.arena.wrappers.sb3_vec_env``)."""
    from robozoo.arena.wrappers import sb3_vec_env as wrap
    return wrap(venv)


from robozoo.arena.lazy import when_imported  # noqa: E402

when_imported("gymnasium.envs.registration", lambda _: register_envs())

__all__ = ["ENV_ID", "PRESETS", "register_envs", "run_battle", "parallel_env", "env", "make_vec", "black_death", "sb3_vec_env"]
