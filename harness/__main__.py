"""``python -m harness AGENT [options]``: the same command line as ``python -m agents.evaluate``."""
import sys

from harness.cli import main

sys.exit(main())
