"""The SB3 callbacks the agents train with: a plain function called every vectorized step (the
harness's ``on_step``, DynSyn's weight bound) and the learner's scalars on the agent's step axis
(docs/agents.md, "Training logs")."""
from __future__ import annotations

import time

import numpy as np
from stable_baselines3.common.callbacks import BaseCallback


class CallEveryStep(BaseCallback):
    """A plain function as an SB3 callback, called after every vectorized step (and, with
    ``at_start``, once when training starts); ``False`` from it stops training."""

    def __init__(self, function, *, at_start: bool = False):
        super().__init__()
        self._function, self._at_start = function, at_start

    def _on_training_start(self) -> None:
        if self._at_start:
            self._function()

    def _on_step(self) -> bool:
        return self._function() is not False


class LogScalars(BaseCallback):
    """Writes the model's logger every ``every`` steps of ``step_of()`` (the agent's step count, so
    SAR's training phase continues its play phase's axis). SB3 writes it only every
    ``log_interval`` episodes and only with a ``log_interval``; this also records what its
    ``dump_logs`` records (training episodes' return and length, steps per second)."""

    def __init__(self, every: int, step_of):
        super().__init__()
        self.every, self.step_of = int(every), step_of

    def _next_after(self, step: int) -> int:
        return (step // self.every + 1) * self.every

    def _on_training_start(self) -> None:
        self._start_step, self._start_time = self.step_of(), time.perf_counter()
        self._next = self._next_after(self._start_step)

    def _on_step(self) -> bool:
        step = self.step_of()
        if step >= self._next:
            model, logger = self.model, self.model.logger
            episodes = model.ep_info_buffer or ()
            if episodes:
                logger.record("rollout/ep_rew_mean", float(np.mean([episode["r"] for episode in episodes])))
                logger.record("rollout/ep_len_mean", float(np.mean([episode["l"] for episode in episodes])))
            elapsed = max(time.perf_counter() - self._start_time, 1e-9)
            logger.record("time/fps", int((step - self._start_step) / elapsed))
            logger.record("time/total_timesteps", step, exclude="tensorboard")
            logger.dump(step=step)
            self._next = self._next_after(step)
        return True
