"""bl4ck: an evolved bot (a genetic algorithm over movement and targeting parameters)."""
from robozoo.bots.community.bl4ck.bot import GENES, Bl4ck, load_genome

__all__ = ["Bl4ck", "GENES", "load_genome"]
