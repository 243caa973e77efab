#!/usr/bin/env python3
"""A robozoo bot written against the bot protocol alone: no robozoo import, standard library only.

    tournament run --bots exec:examples/protocol_bot.py,corners,walls

The engine starts this program with the protocol (JSON lines, version 1; see the README's "Bot
protocol") on its standard input and output. It says hello, then answers every ``round`` and
``tick`` message with an intent. Its tactic: keep the radar spinning, turn the gun toward the
last robot it saw, fire with power by distance, and drive in a slow zig-zag. Logs go to stderr.
"""
import json
import math
import sys


def send(msg):
    sys.stdout.write(json.dumps(msg) + "\n")
    sys.stdout.flush()


def normalize(angle):
    """Degrees to (-180, 180]."""
    a = math.fmod(angle, 360.0)
    if a <= -180.0:
        a += 360.0
    elif a > 180.0:
        a -= 360.0
    return a


def main():
    send({"type": "hello", "protocol": 1, "name": "ProtocolBot", "version": "1.0", "advanced": True})
    target = None          # (absolute heading, distance, time) of the last robot seen
    leg = 1
    for line in sys.stdin:
        msg = json.loads(line)
        kind = msg["type"]
        if kind == "bye":
            return
        if kind == "round":
            target, leg = None, 1
            send({"type": "intent", "adjust_gun_for_body": True, "adjust_radar_for_gun": True,
                  "radar_turn": 1e6})
            continue
        if kind != "tick":
            continue        # death, round_end: nothing to answer
        s = msg["status"]
        for e in msg["events"]:
            if e["type"] == "ScannedRobotEvent":
                target = ((s["heading"] + e["bearing"]) % 360.0, e["distance"], s["time"])
            elif e["type"] == "HitWallEvent":
                leg = -leg
        intent = {"type": "intent", "radar_turn": 1e6}
        if s["distance_remaining"] == 0 and s["turn_remaining"] == 0:
            leg = -leg
            intent.update(distance=150.0 * leg, body_turn=35.0)
        if target is not None and s["time"] - target[2] < 10:
            intent["gun_turn"] = normalize(target[0] - s["gun_heading"])
            if s["gun_heat"] == 0 and abs(intent["gun_turn"]) < 10:
                intent["fire_power"] = 3.0 if target[1] < 200 else 1.5 if target[1] < 500 else 0.8
        send(intent)


if __name__ == "__main__":
    main()
