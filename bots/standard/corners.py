"""Corners: drives into a corner and sweeps its gun over the field; moves on after a bad round."""
from robozoo.bots import Robot, normalize


class Corners(Robot):
    def __init__(self):
        self.opponents = 0                 # Robocode's "others" at round start
        self.stop_when_see_robot = False

    def run(self):
        if not hasattr(self.battle, "corner"):
            self.battle.corner = 0         # Robocode's static corner: kept across rounds
        self.opponents = self.others
        yield from self.go_corner()
        gun_increment = 3
        while True:
            for _ in range(30):
                yield from self.turn_gun_left(gun_increment)
            gun_increment *= -1

    def go_corner(self):
        self.stop_when_see_robot = False
        yield from self.turn_right(normalize(self.battle.corner - self.heading))
        self.stop_when_see_robot = True
        yield from self.ahead(5000)
        yield from self.turn_left(90)
        yield from self.ahead(5000)
        yield from self.turn_gun_left(90)

    def on_scanned_robot(self, e):
        if self.stop_when_see_robot:
            yield from self.stop()
            yield from self.smart_fire(e.distance)
            yield from self.scan()
            yield from self.resume()
        else:
            yield from self.smart_fire(e.distance)

    def smart_fire(self, distance):
        if distance > 200 or self.energy < 15:
            yield from self.fire(1)
        elif distance > 50:
            yield from self.fire(2)
        else:
            yield from self.fire(3)

    def on_death(self, e):
        if self.opponents == 0:
            return
        if (self.opponents - self.others) / self.opponents < 0.75:
            corner = self.battle.corner + 90
            self.battle.corner = -90 if corner == 270 else corner
