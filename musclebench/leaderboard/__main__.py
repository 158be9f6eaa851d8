"""``python -m musclebench.leaderboard``: see :mod:`musclebench.leaderboard.cli`."""
import sys

from musclebench.leaderboard.cli import main

sys.exit(main())
