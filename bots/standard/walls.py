"""Walls: runs clockwise along the walls with its gun pointing into the field."""
from robozoo.bots import Robot


class Walls(Robot):
    def __init__(self):
        self.peek = False
        self.move_amount = 0.0

    def run(self):
        self.move_amount = max(self.battlefield_width, self.battlefield_height)
        self.peek = False
        yield from self.turn_left(self.heading % 90)
        yield from self.ahead(self.move_amount)
        self.peek = True
        yield from self.turn_gun_right(90)
        yield from self.turn_right(90)
        while True:
            self.peek = True
            yield from self.ahead(self.move_amount)
            self.peek = False
            yield from self.turn_right(90)

    def on_hit_robot(self, e):
        if -90 < e.bearing < 90:
            yield from self.back(100)
        else:
            yield from self.ahead(100)

    def on_scanned_robot(self, e):
        yield from self.fire(2)
        if self.peek:
            yield from self.scan()
