"""Tracker: locks onto one robot, drives up to it and fires hard when close."""
from robozoo.bots import Robot, normalize


class Tracker(Robot):
    def __init__(self):
        self.count = 0              # ticks of searching since the target was last seen
        self.gun_turn_amt = 10.0
        self.track_name = None

    def run(self):
        self.set_adjust_gun_for_robot_turn(True)
        while True:
            yield from self.turn_gun_right(self.gun_turn_amt)
            self.count += 1
            if self.count > 2:
                self.gun_turn_amt = -10.0
            if self.count > 5:
                self.gun_turn_amt = 10.0
            if self.count > 11:
                self.track_name = None

    def on_scanned_robot(self, e):
        if self.track_name is not None and e.name != self.track_name:
            return
        if self.track_name is None:
            self.track_name = e.name
        self.count = 0
        if e.distance > 150:
            self.gun_turn_amt = normalize(e.bearing + self.heading - self.radar_heading)
            yield from self.turn_gun_right(self.gun_turn_amt)
            yield from self.turn_right(e.bearing)
            yield from self.ahead(e.distance - 140)
            return
        self.gun_turn_amt = normalize(e.bearing + self.heading - self.radar_heading)
        yield from self.turn_gun_right(self.gun_turn_amt)
        yield from self.fire(3)
        if e.distance < 100:
            if -90 < e.bearing <= 90:
                yield from self.back(40)
            else:
                yield from self.ahead(40)
        yield from self.scan()

    def on_hit_robot(self, e):
        self.track_name = e.name
        self.gun_turn_amt = normalize(e.bearing + self.heading - self.radar_heading)
        yield from self.turn_gun_right(self.gun_turn_amt)
        yield from self.fire(3)
        yield from self.back(50)

    def on_win(self, e):
        for _ in range(50):
            yield from self.turn_right(30)
            yield from self.turn_left(30)
