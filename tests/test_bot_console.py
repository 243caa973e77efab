"""The bot console: a bot's prints, warnings and tracebacks are captured per battle, bounded, stored,
summarised after the run, shown by `tournament show --bot NAME --log` and carried in --json."""
import json

import pytest

from robozoo import run_battle
from robozoo.bots.console import LIMIT, BotConsole
from robozoo.tournament.cli import main

BOT = '''from robozoo.bots import Robot


class Chatty(Robot):
    def run(self):
        print("chatty starts round", self.round_num)
        self.turn_gun_right(10)                        # no `yield from`: a warning
        while True:
            yield from self.ahead(20)
            if self.time > {crash_at}:
                raise ValueError("bad state at tick " + str(self.time))
'''


@pytest.fixture
def chatty(tmp_path):
    path = tmp_path / "chatty.py"
    path.write_text(BOT.format(crash_at=40))
    quiet = tmp_path / "quiet.py"                     # the same bot without its prints
    quiet.write_text(BOT.format(crash_at=40).replace('print("chatty starts round", self.round_num)', "pass")
                     .replace("class Chatty", "class Quiet"))
    return path, quiet


@pytest.mark.parametrize("isolate", [True, False], ids=["sandboxed", "in-process"])
def test_run_battle_keeps_prints_warnings_and_the_traceback_to_the_bots_line(chatty, isolate):
    path, quiet = chatty
    res = run_battle([f"{path}:Chatty", "walls"], rounds=2, seed=3, isolate=isolate)
    line = BOT.splitlines().index('                raise ValueError("bad state at tick " + str(self.time))') + 1
    assert res.errors["chatty"][0].startswith("ValueError: bad state at tick") and len(res.errors["chatty"]) == 2
    assert res.errors["chatty"][0].endswith(f"(at chatty.py:{line})")
    log = res.console["chatty"]
    assert "chatty starts round 0" in log and "chatty starts round 1" in log
    assert f'File "{path}", line {line}, in run' in log            # the user's file, not a sandbox copy
    assert "bots/api.py" not in log and "driver.py" not in log     # robozoo's plumbing left out
    assert "without `yield from`" in log                           # the warning, at the bot's line
    assert "walls" not in res.console
    twin = run_battle([f"{quiet}:Quiet", "walls"], rounds=2, seed=3, isolate=isolate)
    assert twin.totals["walls"] == res.totals["walls"] and twin.crashes["quiet"] == res.crashes["chatty"] == 2


def test_a_flooding_bot_keeps_only_the_bounded_console():
    c = BotConsole()
    for i in range(20000):
        c.write(f"line {i} " + "x" * 50 + "\n")
    text = c.text()
    assert len(text) < LIMIT + 100 and text.startswith("line 0 ") and "line 19999" in text
    assert "characters dropped" in text


def test_the_tournament_stores_summarises_shows_and_exports_the_console(capsys, chatty, tmp_path):
    path, _ = chatty
    db, js = tmp_path / "t.sqlite", tmp_path / "t.json"
    assert main(["run", "--bots", f"{path}:Chatty,walls,sittingduck", "--rounds", "1", "--db", str(db),
                 "--json", str(js), "--out", "", "--quiet", "--verbose"]) == 0
    err = capsys.readouterr().err
    assert "--- Chatty, battle 0 (Chatty vs walls)" in err                 # --verbose: as battles end
    summary = [l for l in err.splitlines() if "crashed in" in l]
    assert summary and summary[0].startswith("Chatty crashed in 2 of 2 battles: ValueError: bad state")
    doc = json.loads(js.read_text())
    assert {e["battle"] for e in doc["console"]["Chatty"]} == {0, 1} and "walls" not in doc["console"]
    assert main(["show", "--db", str(db), "--bot", "chatty", "--log"]) == 0
    out = capsys.readouterr().out
    assert out.count("--- Chatty, battle") == 2 and "chatty starts round 0" in out and "ValueError" in out
    assert main(["show", "--db", str(db), "--bot", "wals", "--log"]) == 2
    assert "did you mean walls?" in capsys.readouterr().err


def test_console_text_reaches_the_terminal_without_control_characters(capsys, tmp_path):
    evil = tmp_path / "evil.py"
    evil.write_text("from robozoo.bots import Robot\n\nclass Evil(Robot):\n    def run(self):\n"
                    "        print('\\x1b]0;pwned\\x07\\x1b]52;c;aGk=\\x07title')\n        yield from self.ahead(10)\n")
    db = tmp_path / "t.sqlite"
    assert main(["run", "--bots", f"{evil}:Evil,sittingduck", "--rounds", "1", "--db", str(db), "--out", "",
                 "--quiet"]) == 0
    capsys.readouterr()
    assert main(["show", "--db", str(db), "--log"]) == 0
    out = capsys.readouterr().out
    assert "\x1b" not in out and "\x07" not in out and "?]0;pwned?" in out
