"""MyFirstRobot: moves back and forth, sweeping its gun a full circle after each move."""
from robozoo.bots import Robot


class MyFirstRobot(Robot):
    def run(self):
        while True:
            yield from self.ahead(100)
            yield from self.turn_gun_right(360)
            yield from self.back(100)
            yield from self.turn_gun_right(360)

    def on_scanned_robot(self, e):
        yield from self.fire(1)

    def on_hit_by_bullet(self, e):
        yield from self.turn_left(90 - e.bearing)   # put the shooter at its side
