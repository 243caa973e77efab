"""Learning agents for robozoo; each trained policy is exposed to the arena as an ordinary bot.

Packages: ``dqn`` (the paper's deep Q-network agent; its module map is ``robozoo.agents.dqn``'s docstring).
"""
