"""What every SB3-based learner of ``agents/`` shares.

| module | job |
|---|---|
| ``agent`` | :class:`Agent`, the interface the harness calls (``docs/agent_api.md``), and the training envs |
| ``loop`` | :class:`MuscleSAC`: SB3's SAC loop with the run's learning-rate horizon and overlapped updates |
| ``update`` | the SAC gradient update: SB3's losses and draws, critics detached in the actor loss, fused Adam, float32 replay fetch |
| ``vec_env`` | the batched shared-memory sampler and the wrapper that runs queued updates between steps |
| ``replay`` | the compact replay buffer (no stored next observations) |
| ``precision`` | CPU bf16 detection and autocast of the networks |
| ``config`` | the paper's hyperparameters (``agents/configs/*.yaml``) resolved into a typed config |
| ``checkpoint`` | atomic checkpoints with a manifest of checksums, loaded without unpickling code |

Nothing here imports a learner (``agents.sac``, ``agents.dynsyn``, ``agents.sar``) or the registry.
"""
