"""TrackFire: stands still, turns its gun onto what it sees and fires when it is lined up."""
from robozoo.bots import Robot, normalize


class TrackFire(Robot):
    def run(self):
        while True:
            yield from self.turn_gun_right(10)

    def on_scanned_robot(self, e):
        bearing_from_gun = normalize(self.heading + e.bearing - self.gun_heading)
        if abs(bearing_from_gun) <= 3:
            yield from self.turn_gun_right(bearing_from_gun)
            if self.gun_heat == 0:
                yield from self.fire(min(3 - abs(bearing_from_gun), self.energy - 0.1))
        else:
            yield from self.turn_gun_right(bearing_from_gun)
        if bearing_from_gun == 0:
            yield from self.scan()

    def on_win(self, e):
        yield from self.turn_right(36000)
