"""SittingDuck: sits still and never fires (so it never scans either)."""
from robozoo.bots import AdvancedRobot


class SittingDuck(AdvancedRobot):
    def run(self):
        # Robocode's version counts rounds and battles in a data file; we count on self.battle.
        self.battle.rounds_seen = getattr(self.battle, "rounds_seen", 0) + 1
        return None
