#!/usr/bin/env node
// A robozoo bot in Node.js, speaking the bot protocol (JSON lines, version 1; see the README's
// "Bot protocol"): the same tactic as examples/protocol_bot.py. Run it with
//     tournament run --bots exec:examples/other-languages/protocol_bot.js,corners,walls
"use strict";
const readline = require("readline");

function send(msg) { process.stdout.write(JSON.stringify(msg) + "\n"); }
function normalize(a) { a = a % 360; if (a <= -180) a += 360; else if (a > 180) a -= 360; return a; }

send({type: "hello", protocol: 1, name: "NodeBot", version: "1.0", advanced: true});
let target = null, leg = 1;
const rl = readline.createInterface({input: process.stdin, terminal: false});
rl.on("line", (line) => {
  const msg = JSON.parse(line);
  if (msg.type === "bye") { process.exit(0); }
  if (msg.type === "round") {
    target = null; leg = 1;
    send({type: "intent", adjust_gun_for_body: true, adjust_radar_for_gun: true, radar_turn: 1e6});
    return;
  }
  if (msg.type !== "tick") return;              // death, round_end: nothing to answer
  const s = msg.status;
  for (const e of msg.events) {
    if (e.type === "ScannedRobotEvent") target = [((s.heading + e.bearing) % 360 + 360) % 360, e.distance, s.time];
    else if (e.type === "HitWallEvent") leg = -leg;
  }
  const intent = {type: "intent", radar_turn: 1e6};
  if (s.distance_remaining === 0 && s.turn_remaining === 0) { leg = -leg; intent.distance = 150 * leg; intent.body_turn = 35; }
  if (target !== null && s.time - target[2] < 10) {
    intent.gun_turn = normalize(target[0] - s.gun_heading);
    if (s.gun_heat === 0 && Math.abs(intent.gun_turn) < 10) intent.fire_power = target[1] < 200 ? 3 : target[1] < 500 ? 1.5 : 0.8;
  }
  send(intent);
});
