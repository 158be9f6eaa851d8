"""DEP-RL (Schumacher et al., ICLR 2023): DEP exploration interventions on SAC (docs/agents.md, "DEP-RL")."""
from agents.deprl.agent import DepRLAgent, DepRLConfig, DepSAC, DepSwitchVecWrapper
from agents.deprl.dep import DEP, InterventionSchedule
from agents.deprl.replay import NStepCompactReplayBuffer

__all__ = ["DEP", "DepRLAgent", "DepRLConfig", "DepSAC", "DepSwitchVecWrapper", "InterventionSchedule",
           "NStepCompactReplayBuffer"]
