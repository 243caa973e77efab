"""The paper's deep Q-network agent (Kayakoku et al., Robocode DQN).

Modules: ``network`` (the CNN), ``frames`` (drawing the agent's knowledge, frame stacking),
``replay`` (uniform / prioritized replay with n-step returns), ``learner`` (DQN updates),
``bot`` (the ``dqn`` bot), ``train`` (the staged training command), ``bench`` (bare update rate).
Nothing here is imported by ``arena`` or ``bots``; torch is loaded only when this package is used.
"""
