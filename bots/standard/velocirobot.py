"""VelociRobot: drives forward and back by velocity rates, starts circling once hit."""
from robozoo.bots import RateControlRobot


class VelociRobot(RateControlRobot):
    def __init__(self):
        self.turn_counter = 0

    def run(self):
        self.set_gun_rotation_rate(15)
        while True:
            if self.turn_counter % 64 == 0:
                self.set_turn_rate(0)           # straight ...
                self.set_velocity_rate(4)       # ... forward at up to 4
            if self.turn_counter % 64 == 32:
                self.set_velocity_rate(-6)      # backward at up to 6
            self.turn_counter += 1
            yield from self.execute()

    def on_scanned_robot(self, e):
        yield from self.fire(1)

    def on_hit_by_bullet(self, e):
        self.set_turn_rate(5)

    def on_hit_wall(self, e):
        self.set_velocity_rate(-self.velocity_rate)
