"""Fire: sits still sweeping its gun, fires at what it sees, steps aside when hit."""
from robozoo.bots import Robot, normalize


class Fire(Robot):
    def __init__(self):
        self.dist = 50              # sidestep distance; flips sign after each hit

    def run(self):
        while True:
            yield from self.turn_gun_right(5)

    def on_scanned_robot(self, e):
        if e.distance < 50 and self.energy > 50:
            yield from self.fire(3)
        else:
            yield from self.fire(1)
        yield from self.scan()

    def on_hit_by_bullet(self, e):
        yield from self.turn_right(normalize(90 - (self.heading - e.heading)))
        yield from self.ahead(self.dist)
        self.dist *= -1
        yield from self.scan()

    def on_hit_robot(self, e):
        yield from self.turn_gun_right(normalize(e.bearing + self.heading - self.gun_heading))
        yield from self.fire(3)
