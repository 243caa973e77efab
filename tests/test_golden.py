"""Golden traces: real Robocode 1.9.3.9 ``-recordXML`` excerpts (``tests/golden/``) replayed in robozoo.

Each trace was recorded by ``python -m tools.golden record`` from a fixed start (Robocode's
``initialPositions``); robozoo plays the same battle from the same start and must agree on every
robot's position, headings, velocity, energy, gun heat, state and score components, and on every
bullet in flight, for every stored tick. No Java is needed.
"""
from __future__ import annotations

import pytest

from tools import golden

TRACES = golden.traces()


def test_there_are_golden_traces():
    assert len(TRACES) >= 5


@pytest.mark.parametrize("path", TRACES, ids=[p.name[:-len(".json.gz")] for p in TRACES])
def test_robozoo_replays_the_real_engine_tick_for_tick(path):
    doc = golden.load(path)
    assert doc["rounds_recorded"] and all(r["ticks"] for r in doc["rounds_recorded"])
    diffs = golden.compare(doc)
    assert not diffs, f"{doc['name']} ({doc['quirk']}):\n" + "\n".join(diffs)


COMPLETE = [p for p in TRACES if golden.complete(golden.load(p))]


@pytest.mark.parametrize("path", COMPLETE, ids=[p.name[:-len(".json.gz")] for p in COMPLETE])
def test_robozoo_results_equal_the_real_results_file(path):
    # the whole battle is in the trace: the results Robocode printed must come out of robozoo too
    # (scores counted as they stood at the last death: see corners-walls-1200-score-freeze)
    doc = golden.load(path)
    diffs = golden.compare_results(doc)
    assert not diffs, f"{doc['name']}:\n" + "\n".join(diffs)
