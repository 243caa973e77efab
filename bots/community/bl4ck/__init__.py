"""bl4ck: an evolved bot (a genetic algorithm over movement and targeting parameters; ``bot``: the
robot and its genome; ``train``: the genetic algorithm)."""
from robozoo.bots.community.bl4ck.bot import GENES, Bl4ck, load_genome

__all__ = ["Bl4ck", "GENES", "load_genome"]
