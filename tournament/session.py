"""One tournament run: resume from the database, play what is missing, store it, build the tables."""
from __future__ import annotations

import json
from pathlib import Path

from rich.console import Console

from robozoo.tournament import tables
from robozoo.tournament.runner import Outcome, Runner
from robozoo.tournament.schedule import Settings, Tournament
from robozoo.tournament.storage import Store
from robozoo.tournament.views import LiveView, console_text


def play(t: Tournament, store: Store, runner: Runner, command: str | None = None,
         live: bool = True, console: Console | None = None, verbose: bool = False) -> tables.Leaderboard:
    """Play every battle of ``t`` not yet in ``store`` and return the leaderboard of all of them
    (``verbose``: print each bot's console as its battle ends)."""
    execute(t, store, runner, command, live, console, verbose)
    return leaderboard(store, t.id)


def execute(t: Tournament, store: Store, runner: Runner, command: str | None = None,
            live: bool = True, console: Console | None = None, verbose: bool = False) -> None:
    """Play (with the live view) every battle of ``t`` not yet in ``store``, storing each as it ends."""
    store.register(t.id, t.mode, t.config(), list(t.battles), command)
    done = store.done(t.id)
    if getattr(runner, "record", False):      # --record: battles stored without a replay play again
        from robozoo.tournament.replay import recorded
        done -= {i for i in done if i not in recorded(store, t.id)}
    todo = [b for b in t.battles if b.index not in done]
    with LiveView(total=len(t.battles), done=len(done), rounds_per_battle=t.settings.rounds,
                  console=console, enabled=live) as view:
        if done and todo:
            view.note(f"resuming tournament {t.id}: {len(done)} of {len(t.battles)} battles already played")

        def on_outcome(o: Outcome) -> None:
            if o.result is not None:
                store.save(t.id, o.spec, o.result, attempts=o.attempts, wall_s=o.wall_s,
                           replay=getattr(o, "replay", None))
                if verbose:
                    for name, entries in tables.consoles([(o.spec, o.result)]).items():
                        view.note(console_text(name, entries[0], list(o.spec.labels)))
                view.battle_done(len(o.result.rounds))
            else:
                store.save_failed(t.id, o.spec, o.attempts, o.error or "failed")
                view.note(f"battle {o.spec.index} ({' vs '.join(o.spec.labels)}) not scored: {o.error}")
                view.battle_done(0)

        runner.run(todo, t.settings, on_outcome)


def leaderboard(store: Store, tid: str | None = None) -> tables.Leaderboard:
    """The leaderboard of a stored tournament (the latest one when ``tid`` is None)."""
    row = store.tournament(tid)
    cfg = row["config"]
    names = [label for label, _spec in cfg["entrants"]]
    results, failed = store.results(row["id"])
    failed = [f for f in failed if f[0].index not in {s.index for s, _ in results}]
    lb = tables.build(row["mode"], Settings(**cfg["settings"]).rounds, cfg["seed"], names, results,
                      failed, worker_retries=store.attempts(row["id"]))
    lb.extra = {"tournament": row["id"], "battles_per_pairing": cfg["battles_per_pairing"],
                "field": f"{cfg['settings']['width']}x{cfg['settings']['height']}",
                "settings": cfg["settings"], "battles_scheduled": len(row["schedule"]),
                "battles_played": len(results), "command": row["command"]}
    return lb


def write_outputs(lb: tables.Leaderboard, json_path: str | None = None, out_dir: str | None = None,
                  stem: str | None = None, results_path: str | None = None,
                  battles: list | None = None) -> list[Path]:
    """Write the ``--json`` document, the Markdown/CSV tables and Robocode's results file."""
    written: list[Path] = []
    if json_path:
        p = Path(json_path)
        p.parent.mkdir(parents=True, exist_ok=True)
        p.write_text(json.dumps(clean_nan(tables.to_json(lb)), indent=2) + "\n")
        written.append(p)
    if out_dir:
        d = Path(out_dir)
        d.mkdir(parents=True, exist_ok=True)
        stem = stem or f"{lb.mode}-{lb.extra.get('tournament', 'tournament')[:8]}"
        cmd = lb.extra.get("command")
        head = f"# {lb.mode} tournament, {lb.rounds} rounds a battle, seed {lb.seed}\n\n"
        if cmd:
            head += f"Made with `{cmd}`.\n\n"
        md = (head + "## Robocode results\n\n"
              + tables.markdown(tables.ROBOCODE_HEADER, tables.robocode_rows(lb))
              + f"\n## {tables.rumble_title(lb)}\n\n"
              + tables.markdown(tables.rumble_header(lb), tables.rumble_rows(lb)))
        for name, text in ((f"{stem}.md", md), (f"{stem}.robocode.csv", tables.robocode_csv(lb)),
                           (f"{stem}.rumble.csv", tables.rumble_csv(lb))):
            (d / name).write_text(text)
            written.append(d / name)
    if results_path:
        p = Path(results_path)
        p.parent.mkdir(parents=True, exist_ok=True)
        blocks = [tables.results_file(tables.battle_rows(res), len(res.rounds)) for _spec, res in battles or []]
        p.write_text("\n".join(blocks))
        written.append(p)
    return written


def clean_nan(obj):
    """JSON has no NaN: undefined statistics (e.g. a t-test of two constant samples) become null."""
    if isinstance(obj, float) and obj != obj:
        return None
    if isinstance(obj, dict):
        return {k: clean_nan(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [clean_nan(v) for v in obj]
    return obj
