"""SB3's SAC loop with the run's learning-rate horizon, gradient updates overlapped with sampling,
and the leaner update of :mod:`agents.common.update`.

See ``docs/agents.md`` ("Training speed", "The learner's update") for what ``overlap`` and the
update change and what they keep.
"""
from __future__ import annotations

import functools

from stable_baselines3 import SAC

from agents.common.update import sac_update
from agents.common.vec_env import OverlapVecEnv


class ScheduleByRun:
    """Learning-rate schedule over the configured run, not over one ``learn()`` call.

    SB3 passes ``progress_remaining``; :class:`MuscleSAC` computes it from the configured
    horizon so that calling ``learn`` in chunks follows the same schedule as one long call.
    """

    def __init__(self, initial: float, kind: str):
        if kind not in ("linear", "constant"):
            raise ValueError(f"learning_rate_schedule must be 'linear' or 'constant', got {kind!r}")
        self.initial, self.kind = float(initial), kind

    def __call__(self, progress_remaining: float) -> float:
        if self.kind == "constant":
            return self.initial
        return self.initial * max(progress_remaining, 0.0)


class MuscleSAC(SAC):
    """SB3 SAC with the run's learning-rate horizon and, optionally, updates overlapped with sampling.

    * Progress (for the learning-rate schedule) is measured against ``schedule_horizon``.
    * ``overlap``: the gradient updates of vectorized step k run while the workers step k + 1.
      ``learn`` queues them on the :class:`agents.common.vec_env.OverlapVecEnv` at the top of the env
      chain instead of running them, and the next ``env.step`` runs them between handing the
      actions to the workers and collecting the results. Step k + 1's actions therefore come
      from the policy before step k's updates (a lag of one vectorized step); everything else
      is as in SB3's loop: the updates of step k sample the replay buffer as it is after step k
      (k + 1 is stored after ``step_wait``), at step k's learning rate and DynSyn weight bound
      (both are set after step k and before k + 1 is stored). The queue is flushed at the end
      of every ``learn`` call and before a checkpoint, so neither ever leaves updates behind.
      ``overlap = False`` is SB3's order exactly.
    * ``train``: SB3's losses and draws in :func:`agents.common.update.sac_update`, with the
      critics detached in the actor loss, fused Adam and a float32 replay fetch.
    """

    schedule_horizon: int = 0
    overlap: bool = False
    precision: str = "fp32"  # "bf16": one autocast region per loss in the update (agents.common.update)

    def train(self, gradient_steps: int, batch_size: int = 64) -> None:
        """SB3's SAC update, leaner (:func:`agents.common.update.sac_update`); SB3's own with gSDE."""
        if self.use_sde:
            return super().train(gradient_steps, batch_size)
        sac_update(self, gradient_steps, batch_size)

    def _update_current_progress_remaining(self, num_timesteps: int, total_timesteps: int) -> None:
        horizon = self.schedule_horizon or total_timesteps
        self._current_progress_remaining = 1.0 - float(num_timesteps) / float(horizon)

    def flush_updates(self) -> None:
        """Run the queued gradient updates now (no-op when none are queued)."""
        if isinstance(self.env, OverlapVecEnv):
            self.env.flush()

    def learn(self, total_timesteps: int, callback=None, log_interval: int = 4, tb_log_name: str = "run",
              reset_num_timesteps: bool = True, progress_bar: bool = False):
        """SB3's off-policy loop (``OffPolicyAlgorithm.learn``) with the updates optionally deferred."""
        total_timesteps, callback = self._setup_learn(total_timesteps, callback, reset_num_timesteps,
                                                      tb_log_name, progress_bar)
        callback.on_training_start(locals(), globals())
        overlap = self.overlap and isinstance(self.env, OverlapVecEnv)
        while self.num_timesteps < total_timesteps:
            rollout = self.collect_rollouts(
                self.env, train_freq=self.train_freq, action_noise=self.action_noise, callback=callback,
                learning_starts=self.learning_starts, replay_buffer=self.replay_buffer, log_interval=log_interval,
            )
            if not rollout.continue_training:
                break
            if self.num_timesteps > 0 and self.num_timesteps > self.learning_starts:
                gradient_steps = self.gradient_steps if self.gradient_steps >= 0 else rollout.episode_timesteps
                if gradient_steps > 0:
                    update = functools.partial(self.train, batch_size=self.batch_size, gradient_steps=gradient_steps)
                    if overlap:
                        self.env.defer(update)
                    else:
                        update()
        self.flush_updates()
        callback.on_training_end()
        return self
