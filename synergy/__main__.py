"""``python -m synergy generate|analyze ...`` (see :mod:`synergy.cli`)."""
import sys

from synergy.cli import main

if __name__ == "__main__":
    sys.exit(main())
