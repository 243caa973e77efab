"""The robozoo arena: Robocode 1.9 rules as a PettingZoo environment.

``arena.parallel_env(...)`` gives the ParallelEnv, ``arena.env(...)`` its AEC form and
``arena.raw_env(...)`` the AEC form without PettingZoo's order-enforcing wrapper (arguments:
``robozoo.arena.pettingzoo_env``). A whole battle of named bots is ``robozoo.bots.battle.run_battle``; the
Gymnasium env and bots by name are in ``robozoo.bots.envs`` (the bots layer sits above the arena).

Modules:

* the rules and the tick: ``rules`` (every constant and formula), ``libm`` (the floating-point
  functions the tick calls), ``geometry`` (hit tests on the 36x36 boxes), ``values`` (the value
  rules of the input boundary), ``commands`` (a robot's ``Intent`` for one tick), ``events`` (the
  events, with Robocode's priorities), ``status`` (``RobotStatus``), ``scoring`` (Robocode's score
  components), ``engine`` (the tick, in the order of ``Battle.runTurn``), ``engines`` (native core
  or Python rules, ``ROBOZOO_ENGINE``);
* battles: ``settings`` (the battle defaults and limits), ``controller`` (what plays a robot),
  ``battle`` (rounds of ticks with the per-tick guard), ``results`` (a battle's results),
  ``vector`` (many arenas stepped together, the vector env's core);
* for learners: ``pettingzoo_env`` (the ParallelEnv and AEC env), ``observation`` (the Box(33)
  observation), ``rewards`` (the envs' rewards), ``validation`` (action checks), ``wrappers``;
* watching: ``render`` (drawing with OpenCV), ``replay`` (battle recordings), ``replay_html`` (the
  browser player), ``replay_video`` (GIF and MP4);
* ``lazy`` (code run when a module is first imported: NumPy's scalar types for ``values``, the
  Gymnasium ids, without importing either before something else does).

The native core (``_native``) is ``engines.COMPILED`` of these, compiled by ``setup.py``.
"""
from robozoo.arena.commands import Intent
from robozoo.arena.settings import BattleSettings


def __getattr__(name: str):
    """``Arena`` (``engines.Arena``, the native core or the Python rules) loads on first use: a
    process that plays no tick itself, as a sandboxed bot's, never loads the engine."""
    if name == "Arena":
        from robozoo.arena.engines import Arena
        return Arena
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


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
