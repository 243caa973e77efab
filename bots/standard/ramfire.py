"""RamFire: spins until it sees a robot, then drives into it and fires point-blank."""
from robozoo.bots import Robot


class RamFire(Robot):
    def __init__(self):
        self.turn_direction = 1     # 1 = clockwise

    def run(self):
        while True:
            yield from self.turn_right(5 * self.turn_direction)

    def on_scanned_robot(self, e):
        self.turn_direction = 1 if e.bearing >= 0 else -1
        yield from self.turn_right(e.bearing)
        yield from self.ahead(e.distance + 5)
        yield from self.scan()

    def on_hit_robot(self, e):
        self.turn_direction = 1 if e.bearing >= 0 else -1
        yield from self.turn_right(e.bearing)
        # weaker shots as the victim weakens, so a ram can take the kill
        if e.energy > 16:
            yield from self.fire(3)
        elif e.energy > 10:
            yield from self.fire(2)
        elif e.energy > 4:
            yield from self.fire(1)
        elif e.energy > 2:
            yield from self.fire(0.5)
        elif e.energy > 0.4:
            yield from self.fire(0.1)
        yield from self.ahead(40)
