"""Target: sits still, and moves a little each time it has lost another 20 energy."""
from robozoo.bots import AdvancedRobot, Condition


class Target(AdvancedRobot):
    def __init__(self):
        self.trigger = 80.0         # energy that triggers the next move

    def run(self):
        self.add_custom_event(Condition(lambda: self.energy <= self.trigger, name="triggerhit"))

    def on_custom_event(self, e):
        if e.condition.name == "triggerhit":
            self.trigger -= 20
            yield from self.turn_left(65)
            yield from self.ahead(100)
