"""``tournament train qbot|net|bl4ck [flags]``: dispatch to the bot's own trainer.

    python -m robozoo.bots.community.train qbot --battles 120
    python -m robozoo.bots.community.train bl4ck --help
"""
from __future__ import annotations

import importlib
import sys

TRAINERS = {"qbot": "robozoo.bots.community.qbot.train", "net": "robozoo.bots.community.net.train",
            "bl4ck": "robozoo.bots.community.bl4ck.train"}


def main(argv: list[str] | None = None) -> int:
    """``argv[0]`` is the bot (qbot, net or bl4ck), the rest its flags; returns the exit code."""
    argv = list(sys.argv[1:] if argv is None else argv)
    if not argv or argv[0] in ("-h", "--help"):
        print(f"usage: python -m robozoo.bots.community.train {{{','.join(TRAINERS)}}} [flags]   "
              f"(try `... qbot --help`)")
        return 0 if argv else 2
    bot = argv[0].lower()
    if bot not in TRAINERS:
        print(f"error: no community trainer for '{argv[0]}'; choose one of {', '.join(TRAINERS)}",
              file=sys.stderr)
        return 2
    return importlib.import_module(TRAINERS[bot]).main(argv[1:])


if __name__ == "__main__":
    raise SystemExit(main())
