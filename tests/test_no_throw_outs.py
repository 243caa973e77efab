"""No throw-outs: a bot that stalls only when it is losing costs only itself. Its battles are played
to the end and scored, with it disabled once its thinking time is spent, so its APS cannot rise
above its benign twin's (the same bot, never stalling). Where the machine refuses sandboxed bots
(``refusal.py``), the staller is refused in one line, and both play trusted, in-process, where the
same thinking time holds."""
import json
import time

from refusal import REFUSED, check_refused
from robozoo.tournament.cli import main

BOT = '''import time
from robozoo.bots import AdvancedRobot


class {cls}(AdvancedRobot):
    def __init__(self):
        self.rival = 100.0

    def run(self):
        while True:
            self.set_turn_radar_right(45)
            self.set_ahead(40)
            if {stalls} and self.energy < self.rival:      # losing: stall, hoping to void the battle
                time.sleep(0.1)
            yield from self.execute()

    def on_scanned_robot(self, e):
        self.rival = e.energy
        self.set_fire(1)
'''


def _play(capsys, tmp_path, cls, stalls):
    bot = tmp_path / f"{cls.lower()}.py"
    bot.write_text(BOT.format(cls=cls, stalls=stalls))
    js = tmp_path / f"{cls}.json"
    start = time.monotonic()
    trust = ["--trusted", f"{bot}:{cls}"] if REFUSED else []
    assert main(["run", "--bots", f"{bot}:{cls},walls,trackfire", "--rounds", "1", "--seed", "5",
                 "--bot-time-per-round", "0.5", "--db", str(tmp_path / f"{cls}.sqlite"), "--json", str(js),
                 "--out", "", "--quiet", *trust]) == 0
    capsys.readouterr()
    return json.loads(js.read_text()), time.monotonic() - start


def test_a_bot_that_stalls_when_losing_cannot_raise_its_aps(capsys, tmp_path):
    if REFUSED:
        (tmp_path / "refused.py").write_text(BOT.format(cls="Staller", stalls=True))
        assert check_refused(f"{tmp_path / 'refused.py'}:Staller")
    staller, wall = _play(capsys, tmp_path, "Staller", True)
    twin, _ = _play(capsys, tmp_path, "Twin", False)
    assert staller["failed_battles"] == [] and staller["battles_played"] == staller["battles_scheduled"] == 3
    by = {b["name"]: b for b in staller["bots"]}
    tw = {b["name"]: b for b in twin["bots"]}
    assert by["Staller"]["aps"] <= tw["Twin"]["aps"]
    assert by["Staller"]["crashes"] > 0 and tw["Twin"]["crashes"] == 0          # disabled once out of time
    errors = [e for entry in staller["console"]["Staller"] for e in entry["errors"]]
    assert any("thinking time" in e for e in errors)
    assert wall < 60                       # at most 1 s of stalling a battle, not a battle timeout
    # the battle between the other two is the same in both tournaments
    assert [p for p in staller["pairings"] if "Staller" not in p["bots"]] == \
           [p for p in twin["pairings"] if "Twin" not in p["bots"]]
