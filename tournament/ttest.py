"""The paper's t-test evaluation (Tables 1 and 2), as ``tournament ttest`` runs it.

For each opponent O and each battle count N: N battles of O against itself, whose win percentage
is that of the first O; and N battles of the bot under test against O, whose win percentage is
the bot's. A battle is won by the higher total score. The two lists of win percentages (one
value per N) go into Welch's unequal-variance t-test; a negative t means the bot wins more
often against O than O does against itself.
"""
from __future__ import annotations

import math

from rich.console import Console
from rich.table import Table

from robozoo.arena.settings import DEFAULT
from robozoo.tournament import schedule, session, stats
from robozoo.tournament.runner import Runner
from robozoo.tournament.storage import Store


def _win_pct(results, label: str, other: str) -> float:
    wins = sum(1 for _s, r in results if r.won(label))      # in 1v1: a higher total than ``other``'s
    return 100.0 * wins / len(results) if results else math.nan


def run_ttest(bot: str, opponents: list[str], counts: list[int], rounds: int = 1, seed: int = 0,
              width: int = DEFAULT.width, height: int = DEFAULT.height, alpha: float = 0.05, db: str = "",
              runner: Runner | None = None, live: bool = True, console: Console | None = None) -> dict:
    """Play the protocol's battles (resumable through ``db``) and return the t-test report."""
    opponents = [o for o in opponents if o != bot]
    settings = schedule.Settings(rounds=rounds, width=width, height=height)
    ents = {e.spec: e for e in schedule.make_entrants([bot] + opponents)}
    groups, group_counts = [], []
    for o in opponents:
        for n in counts:
            groups += [(ents[o], ents[o]), (ents[bot], ents[o])]
            group_counts += [n, n]
    t = schedule.custom("ttest", groups, group_counts, settings, seed=seed)
    with Store(db) as store:
        session.execute(t, store, runner, command=None, live=live, console=console)
        done, failed = store.results(t.id)
    by_group: dict[str, list] = {}
    for spec, res in done:
        by_group.setdefault(spec.group, []).append((spec, res))
    tables = []
    for o in opponents:
        lo, lb = ents[o].label, ents[bot].label
        self_pct = [_win_pct(by_group.get(f"{lo}|{lo} (1)#{n}", []), lo, f"{lo} (1)") for n in counts]
        bot_pct = [_win_pct(by_group.get(f"{lb}|{lo}#{n}", []), lb, lo) for n in counts]
        w = stats.welch_ttest(self_pct, bot_pct, alpha=alpha)
        tables.append({"opponent": lo, "title": f"{lo} vs. {lb}", "battles": counts,
                       "opponent_self_win_pct": self_pct, "bot_win_pct": bot_pct, "welch": w.as_dict()})
    return {"bot": ents[bot].label, "opponents": [ents[o].label for o in opponents], "battles": counts,
            "rounds": rounds, "seed": seed, "alpha": alpha, "tournament": t.id,
            "failed_battles": len(failed), "tables": tables}


def show(report: dict, console: Console | None = None) -> None:
    """Each opponent's t-test in Excel's layout (as in the paper's Tables 1 and 2)."""
    from robozoo.tournament.views import wide_console
    console = console or wide_console()
    for tb in report["tables"]:
        w = tb["welch"]
        t = Table(title=f"{tb['title']}: Welch's t-test (alpha {report['alpha']:g}, "
                  f"{report['rounds']} round(s) a battle)")
        t.add_column("")
        t.add_column(f"{tb['opponent']} vs itself", justify="right")
        t.add_column(f"{report['bot']} vs {tb['opponent']}", justify="right")
        t.add_row("Battles", ", ".join(map(str, tb["battles"])), ", ".join(map(str, tb["battles"])))
        t.add_row("Win %", ", ".join(f"{v:.1f}" for v in tb["opponent_self_win_pct"]),
                  ", ".join(f"{v:.1f}" for v in tb["bot_win_pct"]))
        t.add_row("Mean", f"{w['mean_a']:.4f}", f"{w['mean_b']:.4f}")
        t.add_row("Variance", f"{w['var_a']:.4f}", f"{w['var_b']:.4f}")
        t.add_row("Observations", str(w["n_a"]), str(w["n_b"]))
        for label, key in (("df", "df"), ("t Stat", "t_stat"), ("P(T<=t) one-tail", "p_one_tail"),
                           ("t Critical one-tail", "t_critical_one_tail"),
                           ("P(T<=t) two-tail", "p_two_tail"), ("t Critical two-tail", "t_critical_two_tail")):
            v = w[key]
            t.add_row(label, "" if v is None else f"{v:.6g}", "")
        console.print(t)
