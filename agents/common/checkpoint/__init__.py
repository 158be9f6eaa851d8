"""Checkpoints that survive being killed at any moment, and that are only data.

Layout of a checkpoint directory ``D``::

    D/latest.json                  {"step_dir": "step_000123456", "num_timesteps": 123456}
    D/step_000123456/state.pt      policy (actor, critics, target critics), optimizers, entropy
                                   coefficient, step/update counters, VecNormalize statistics,
                                   RNG states (python, numpy, torch, action-space sampler), extras
    D/step_000123456/replay_<m>/   the filled part of each replay buffer: every array as chunk
                                   files <array>.<k>.npy of a fixed number of rows, and
                                   replay.json (shapes, chunking, position, snapshot id)
    D/step_000123456/manifest.json agent name, env id, seed, resolved config, step counter, and
                                   the size and SHA-256 of every other file; written last

One module a layer:

- :mod:`.format`: what one step directory holds and how it is read back: the manifest and its
  check, ``state.pt`` as tensors and plain data only.
- :mod:`.store`: the checkpoint root: writing a step directory atomically (unchanged replay
  chunks hardlinked from the previous one), ``latest.json``, pruning, the candidates to load.
- :mod:`.sb3`: an agent's SB3 models, their replay buffers and RNG states into a checkpoint and
  back, and the callback that saves during ``learn``.

The replay arrays themselves are written and read by
:class:`agents.common.replay.CompactReplayBuffer` (chunk files; the whole-file layout of format 2).
"""
