"""``python -m agents.dynsyn generate|analyze ...``: the command the README documents.

The command line lives in :mod:`synergy.cli` (``python -m synergy`` is the same command).
"""
import sys

from synergy.cli import main

if __name__ == "__main__":
    sys.exit(main(prog="python -m agents.dynsyn"))
