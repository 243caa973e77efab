"""Research tools that sit above the runtime: fidelity against real Robocode, benches, reports.

Not installed with the package; run them from a checkout (``python -m tools.fidelity``).

Modules: ``fidelity`` (real Robocode side by side), ``golden`` (records and replays the golden
traces), ``mutate`` (the quirk mutation check), ``real_robocode`` (a bot in real Robocode and in the
arena), ``replay_real`` (real Robocode records in the replay viewer), ``community_report`` (the
community bots' report), ``bench`` (native core, Python engine and real Robocode), ``bench_pipe``
(the floor of a sandboxed tick), ``bench_isolation`` (the sandbox's cost per tick),
``bench_replay`` (what recording costs), ``env_bench`` (the RL envs, the vector env and rendering),
``paths`` (where the curated reports live, ``leaderboards/``); the package
``dqn`` holds the DQN agent's research tools (its module map is its docstring).
"""
