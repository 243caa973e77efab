"""Crazy: weaves across the field at full speed, reversing at walls, firing at what it sees."""
from robozoo.bots import AdvancedRobot


class Crazy(AdvancedRobot):
    def __init__(self):
        self.moving_forward = False

    def run(self):
        while True:
            self.set_ahead(40000)
            self.moving_forward = True
            self.set_turn_right(90)
            yield from self.wait_for(self.turn_complete)
            self.set_turn_left(180)
            yield from self.wait_for(self.turn_complete)
            self.set_turn_right(180)
            yield from self.wait_for(self.turn_complete)

    def turn_complete(self):
        return self.turn_remaining == 0

    def on_hit_wall(self, e):
        self.reverse_direction()

    def reverse_direction(self):
        if self.moving_forward:
            self.set_back(40000)
            self.moving_forward = False
        else:
            self.set_ahead(40000)
            self.moving_forward = True

    def on_scanned_robot(self, e):
        yield from self.fire(1)

    def on_hit_robot(self, e):
        if e.is_my_fault:
            self.reverse_direction()
