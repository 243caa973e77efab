"""qbot: tabular Q-learning over a discretised state and seven macro actions (``bot``: the robot and
its Q-table; ``train``: its trainer)."""
from robozoo.bots.community.qbot.bot import QBot, QTable, load_table, state_index

__all__ = ["QBot", "QTable", "load_table", "state_index"]
