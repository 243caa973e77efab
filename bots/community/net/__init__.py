"""net: a one-hidden-layer numpy network approximating Q(state, action) (``bot``: the robot and its
network; ``train``: its trainer)."""
from robozoo.bots.community.net.bot import Net, QNet, features, load_net

__all__ = ["Net", "QNet", "features", "load_net"]
