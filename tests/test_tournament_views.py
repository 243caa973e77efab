"""The rich tables fit a normal terminal: at 80, 120 and 200 columns no bot name or score is cut."""
import pytest
from rich.console import Console

from robozoo.arena.results import BattleResult, RoundResult
from robozoo.arena.scoring import Score
from robozoo.tournament import schedule, tables, views
from robozoo.tournament.schedule import Settings

NAMES = ["sample.SittingDuck", "dqn-fixed-turn_right_10", "corners", "community.qbot", "x"]


def _leaderboard(battles: int):
    t = schedule.schedule("round-robin", schedule.make_entrants(NAMES), Settings(rounds=2), seed=1, battles=battles)
    out = []
    for k, spec in enumerate(t.battles):
        w, l = spec.pairing
        rounds = [RoundResult(scores={w: Score(survival=350.0 + k, bullet_damage=1234.56 + 7 * k, firsts=1,
                                               ram_damage=12.0, bullet_kill_bonus=99.5),
                                      l: Score(bullet_damage=55.5 + k, seconds=1)}, ticks=900, survivors=[w])] * 2
        names = list(spec.labels)
        out.append((spec, BattleResult(names=names, bots=names, seed=spec.seed, rounds=rounds,
                                       crashes={n: 0 for n in names}, skipped_turns={n: 0 for n in names})))
    return tables.build(t.mode, 2, t.seed, t.labels, out, bootstrap=50)


@pytest.mark.parametrize("battles", [1, 2], ids=["no-intervals", "intervals"])
@pytest.mark.parametrize("width", [80, 120, 200])
def test_no_name_or_score_is_cut(width, battles):
    lb = _leaderboard(battles)
    console = Console(width=width, record=True, force_terminal=False)
    views.show(lb, console=console)
    text = console.export_text()
    assert max(len(line) for line in text.splitlines()) <= width
    assert "…" not in text
    for row in tables.robocode_rows(lb):
        assert row[1] in text and row[2] in text             # every name, every total with its share
    for row in tables.rumble_rows(lb):
        aps = row[2].split(" [")[0]
        assert f"│ {row[0]} " in text and aps in text          # every rank and APS
    if width >= 200:
        assert "hidden" not in text and "Bullet Dmg" in text  # everything at 200 columns
    if width == 80:
        assert "use --wide for every column" in text


def test_wide_shows_every_column_with_its_full_header():
    lb = _leaderboard(2)
    console = Console(width=80, record=True, force_terminal=False)
    views.show(lb, console=console, wide=True)
    text = console.export_text()
    for h in tables.ROBOCODE_HEADER + tables.rumble_header(lb):
        assert h in text.replace("\n", " ") or all(part in text for part in h.split())
    assert "hidden" not in text
