"""Research tools of the DQN agent: experiments on ``robozoo.agents.dqn``, not the agent itself.

Modules: ``compare`` (a trained network against the no-learning reference bots, with paired
t-tests), ``probe`` (what the frames make legible, a supervised probe), ``first_scan`` (when the
agent first sees its rival, and how its shots go wrong), ``keep_learning`` (the training loop's
play, frozen or still learning), ``bench`` (bare torch update rate beside the training loop's).
Run them from a checkout: ``python -m tools.dqn.compare``.
"""
