"""SAC (paper Table A.3): SB3's SAC with the paper's settings, VecNormalize observations, compact replay."""
from __future__ import annotations

from agents.common.agent import Agent
from agents.common.config import SACConfig


class SACAgent(Agent):
    """Soft Actor-Critic on all muscles; everything it needs is in :class:`agents.common.agent.Agent`."""

    name = "sac"
    config_files = ("sac",)
    config_class = SACConfig
