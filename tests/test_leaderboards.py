"""leaderboards/ holds curated reports only: each ``.md`` report, the figures it embeds and the raw
rows it names. A committed file there that no report (or the README) names by its path fails here,
and so does a figure a report embeds that is not there."""
import os
import re
import subprocess
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
BOARDS = ROOT / "leaderboards"


def committed() -> list[Path]:
    """The files under leaderboards/ as a clean clone has them (git's list; the folder without git)."""
    if (ROOT / ".git").exists():
        out = subprocess.run(["git", "ls-files", "-z", "leaderboards"], cwd=ROOT, capture_output=True, check=True)
        return [ROOT / p for p in out.stdout.decode().split("\0") if p]
    return [p for p in BOARDS.rglob("*") if p.is_file()]


def reports(files: list[Path]) -> dict[Path, str]:
    return {p: p.read_text(encoding="utf-8") for p in files if p.suffix == ".md"}


def named_by(path: Path, texts: dict[Path, str], readme: str) -> bool:
    """Named by its path relative to some report (``dqn/best/score.png`` from leaderboards/, or
    ``score.png`` from a report beside it) or relative to the checkout (``leaderboards/...``)."""
    if str(path.relative_to(ROOT)) in readme:
        return True
    return any(os.path.relpath(path, report.parent) in text or str(path.relative_to(ROOT)) in text
               for report, text in texts.items())


def test_every_committed_file_under_leaderboards_is_named_by_a_report():
    files = committed()
    texts = reports(files)
    readme = (ROOT / "README.md").read_text(encoding="utf-8")
    unnamed = [str(p.relative_to(ROOT)) for p in files if p.suffix != ".md" and not named_by(p, texts, readme)]
    assert not unnamed, (f"{len(unnamed)} files under leaderboards/ are named by no report (name each in the "
                         f"report it belongs to, or delete it):\n" + "\n".join(unnamed))


def test_every_figure_a_report_embeds_is_there():
    missing = []
    for report, text in reports(committed()).items():
        for target in re.findall(r"!\[[^\]]*\]\(([^)\s]+)\)", text):
            if "://" not in target and not (report.parent / target).is_file():
                missing.append(f"{report.relative_to(ROOT)}: {target}")
    assert not missing, "embedded figures that are not there:\n" + "\n".join(missing)
