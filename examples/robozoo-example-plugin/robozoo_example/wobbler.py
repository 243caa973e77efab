"""Wobbler: weaves back and forth across the field, gun sweeping, firing by distance."""
from robozoo.bots import Robot


class Wobbler(Robot):
    def run(self):
        while True:
            yield from self.ahead(150)
            yield from self.turn_gun_right(90)
            yield from self.back(100)
            yield from self.turn_right(30)
            yield from self.turn_gun_left(90)

    def on_scanned_robot(self, e):
        yield from self.fire(3 if e.distance < 200 else 1)

    def on_hit_wall(self, e):
        yield from self.turn_right(90)
