"""The paper's deep Q-network agent (Kayakoku et al., Robocode DQN).

Modules:

* ``bot``: the ``dqn`` robots (``DQNRobot``, ``DQNAimRobot``, ``DQNPaperRobot``), the greedy
  policy and the paper's reward;
* ``reference``: the no-learning reference bots (``dqn-random``, ``dqn-fixed-*``,
  ``dqn-paper-scripted``);
* ``knowledge``: what the agent knows, built from its own status and events;
* ``observation``: the knowledge as a short vector;
* ``frames``: the 80x80 frames drawn from the knowledge, and frame stacking;
* ``network``: the paper's CNN (optionally dueling) and the vector MLP;
* ``replay_buffer``: the replay buffer of lockstep arenas, with n-step returns;
* ``learner``: the DQN update, acting and checkpoints;
* ``arenas``: training arenas in worker processes;
* ``config``: every hyperparameter, the presets and their flags;
* ``train``: the training loop (``tournament train dqn``);
* ``export``: a slim copy of a checkpoint;
* ``plots``: the training run's figures;
* ``overlay``: what a DQN robot saw and thought, for ``tournament replay --dqn``;
* ``wrappers``, ``gym_frames``: the frames as PettingZoo and Gymnasium observation wrappers.

Nothing here is imported by ``arena`` or ``bots``; torch is loaded only when this package is used.
The research tools on this agent (compare, probe, first_scan, keep_learning, bench) are in
``tools/dqn``, outside the installed package.
"""
