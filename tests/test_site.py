"""tournament site: the static web leaderboard of a rumble or a tournament, checked in headless
Chromium (its DOM, and a screenshot that is looked at)."""
import os
import re
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

from robozoo.tournament.cli import main

CHROMIUM = next((shutil.which(n) for n in ("chromium", "chromium-browser", "google-chrome") if shutil.which(n)), None)
needs_chromium = pytest.mark.skipif(CHROMIUM is None, reason="headless Chromium not installed (apt-get install -y "
                                    "chromium; .ci/run installs it)")


def _chromium(profile: Path, *args: str) -> subprocess.CompletedProcess:
    cmd = [CHROMIUM, "--headless", "--no-sandbox", "--disable-gpu", "--no-first-run", "--disable-extensions",
           "--disable-background-networking", "--disable-component-update", "--hide-scrollbars",
           "--force-device-scale-factor=1", f"--user-data-dir={profile}", "--window-size=900,600", *args]
    return subprocess.run(cmd, capture_output=True, text=True, timeout=90, env={**os.environ, "HOME": str(profile)})


@pytest.fixture(scope="module")
def built(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("site")
    evil = tmp / "evil.py"                       # a plugin beside the sample bots
    evil.write_text("from robozoo.bots import Robot\n\nclass Evil(Robot):\n"
                    "    def run(self):\n        while True:\n            yield from self.ahead(30)\n")
    db = tmp / "rumble.sqlite"
    assert main(["rumble", "--db", str(db), "--bots", f"corners,walls,sittingduck,{evil}:Evil", "--rounds", "1",
                 "--quiet", "--workers", "2"]) == 0
    assert main(["site", str(db), "--out", str(tmp / "site")]) == 0
    rec = tmp / "rec.sqlite"
    assert main(["run", "--bots", "corners,walls", "--rounds", "1", "--record", "--db", str(rec), "--out", "",
                 "--quiet", "--workers", "1"]) == 0
    assert main(["site", str(rec), "--out", str(tmp / "site2")]) == 0
    return tmp


def test_the_site_has_rankings_bot_and_pairing_pages(built):
    site = built / "site"
    index = (site / "index.html").read_text()
    for bot in ("corners", "walls", "sittingduck", "evil"):
        assert f"bot/{bot}.html" in index and (site / "bot" / f"{bot}.html").is_file()
    assert len(list((site / "pairing").glob("*.html"))) == 6
    page = (site / "bot" / "sittingduck.html").read_text()
    assert "Against each opponent" in page and "Problem bots" in page and "Versions" in page
    assert "<script" not in "".join(p.read_text() for p in site.rglob("*.html"))       # static: no scripts
    replay_pages = list((built / "site2" / "pairing").glob("replay-*.html"))
    assert replay_pages and "replay-0.html" in (built / "site2" / "pairing" / "corners--walls.html").read_text()


@needs_chromium
def test_the_ranking_page_in_headless_chromium(built, tmp_path):
    index = (built / "site" / "index.html").resolve().as_uri()
    shot = tmp_path / "shot.png"
    dom = _chromium(tmp_path / "p1", "--dump-dom", f"--screenshot={shot}", index).stdout   # one load: its DOM and its picture
    rows = re.findall(r"<tr><td>(\d+)</td><td><a href=\"bot/([a-z]+)\.html\">", dom)
    assert [int(r[0]) for r in rows] == [1, 2, 3, 4] and {r[1] for r in rows} == {"corners", "walls", "sittingduck", "evil"}
    assert dom.count("pairing/") == 6
    from PIL import Image
    img = np.asarray(Image.open(shot).convert("L"), dtype=float)
    assert img.shape == (600, 900)
    ink = img < 128                                   # dark pixels: text and the table's borders
    assert 0.005 < ink.mean() < 0.3                   # a page with text, neither blank nor black
    assert ink[:100].any() and ink[100:400].any()     # the heading and the table below it
