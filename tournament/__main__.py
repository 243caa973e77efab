import sys

from robozoo.tournament.cli import main

if __name__ == "__main__":
    sys.exit(main())
