"""SAC (paper Table A.3): SB3's SAC with the paper's settings, VecNormalize observations, compact replay."""
from __future__ import annotations

from agents.base import Agent


class SACAgent(Agent):
    """Soft Actor-Critic on all muscles; everything it needs is in :class:`agents.base.Agent`."""

    name = "sac"
