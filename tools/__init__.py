"""Research tools that sit above the runtime: fidelity against real Robocode, benches, reports.

Not installed with the package; run them from a checkout (``python -m tools.fidelity``).
"""
