"""Where the research tools find and write the curated reports: ``leaderboards/`` of the checkout.

Only the tools write there (the installed package never does: its outputs go to ``runs/``,
``robozoo.arena.settings.runs_dir``)."""
from __future__ import annotations

from pathlib import Path

CHECKOUT = Path(__file__).resolve().parent.parent


def curated(*parts: str) -> Path:
    """A curated, committed report (or a figure it embeds) under ``leaderboards/``."""
    return CHECKOUT.joinpath("leaderboards", *parts)
