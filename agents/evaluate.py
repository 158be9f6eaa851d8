"""``python -m agents.evaluate AGENT [options]``: the harness's command line under the name users know.

The harness (``harness/``, the floor above the learners: ``docs/design.md``) owns the protocol;
this module is only its entry point and holds no code of its own. Nothing in ``agents/``
imports it, so the learners still never import the harness.
"""
from __future__ import annotations

import sys

from harness.cli import build_parser, main

__all__ = ["build_parser", "main"]

if __name__ == "__main__":
    sys.exit(main())
