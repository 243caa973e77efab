"""SpinBot: circles at speed 5 and fires hard at whatever its spinning radar sees."""
from robozoo.bots import AdvancedRobot


class SpinBot(AdvancedRobot):
    def run(self):
        while True:
            self.set_turn_right(10000)
            self.set_max_velocity(5)
            yield from self.ahead(10000)

    def on_scanned_robot(self, e):
        yield from self.fire(3)

    def on_hit_robot(self, e):
        if -10 < e.bearing < 10:
            yield from self.fire(3)
        if e.is_my_fault:
            yield from self.turn_right(10)
