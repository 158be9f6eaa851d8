"""SAR (Berg et al. 2023), the paper's synergy baseline: the agent and its synergy representation."""
from agents.sar.agent import ActivationInfo, SARAgent, SARConfig, SynergyVecWrapper, collect_activations
from agents.sar.synergies import Synergies

__all__ = ["ActivationInfo", "SARAgent", "SARConfig", "Synergies", "SynergyVecWrapper", "collect_activations"]
