"""The observation blocks every task shares: time, joint positions and velocities, and the muscles'
lengths, velocities, forces and activations.

:class:`CommonBlocks` is a mixin of :class:`musclebench.envs.base.MuscleEnv`: its methods read the
env's ``model``, ``data``, ``muscle_ids``, ``n_muscles`` and ``_ctrl_is_muscles`` (set by the base's
constructor) and return :class:`~musclebench.envs.observation.ObservationBlock` s that a task lists
in its ``_observation_blocks``.
"""
from __future__ import annotations

import numpy as np

from musclebench.envs.observation import ObservationBlock


class CommonBlocks:
    """Observation blocks read from a MuJoCo env's state (see the module docstring)."""

    def time_block(self) -> ObservationBlock:
        def write(out: np.ndarray) -> None:
            out[0] = self.data.time

        return ObservationBlock("time", 1, write, "simulation time (s)")

    def qpos_block(self, start: int = 0, stop: int | None = None, name: str = "qpos") -> ObservationBlock:
        stop = self.model.nq if stop is None else stop
        qpos = self.data.qpos

        def write(out: np.ndarray) -> None:
            out[:] = qpos[start:stop]

        return ObservationBlock(name, stop - start, write, f"joint positions qpos[{start}:{stop}]")

    def qvel_block(self, scale: float = 1.0, start: int = 0, stop: int | None = None, name: str = "qvel") -> ObservationBlock:
        stop = self.model.nv if stop is None else stop
        qvel = self.data.qvel

        def write(out: np.ndarray) -> None:
            np.multiply(qvel[start:stop], scale, out=out, casting="same_kind")

        suffix = "" if scale == 1.0 else f" x {scale:g}"
        return ObservationBlock(name, stop - start, write, f"joint velocities qvel[{start}:{stop}]{suffix}")

    def _actuator_block(self, name: str, source: np.ndarray, scale: float, clip: float | None, description: str) -> ObservationBlock:
        ids = self.muscle_ids
        contiguous = self._ctrl_is_muscles

        def write(out: np.ndarray) -> None:
            values = source if contiguous else source[ids]
            if scale != 1.0:
                np.multiply(values, scale, out=out, casting="same_kind")
            else:
                out[:] = values
            if clip is not None:  # two ufuncs: np.clip's Python wrapper costs more than both
                np.minimum(out, clip, out=out)
                np.maximum(out, -clip, out=out)

        return ObservationBlock(name, self.n_muscles, write, description)

    def muscle_length_block(self) -> ObservationBlock:
        return self._actuator_block("muscle_length", self.data.actuator_length, 1.0, None, "muscle-tendon lengths (m)")

    def muscle_velocity_block(self, clip: float | None = 100.0) -> ObservationBlock:
        return self._actuator_block(
            "muscle_velocity", self.data.actuator_velocity, 1.0, clip, f"muscle-tendon velocities (m/s), clipped to ±{clip:g}"
        )

    def muscle_force_block(self, scale: float = 1e-3, clip: float | None = 100.0) -> ObservationBlock:
        return self._actuator_block(
            "muscle_force", self.data.actuator_force, scale, clip, f"muscle forces (N) x {scale:g}, clipped to ±{clip:g}"
        )

    def muscle_activation_block(self) -> ObservationBlock:
        act = self.data.act
        act_ids = self.model.actuator_actadr[self.muscle_ids]
        contiguous = bool(np.all(act_ids == np.arange(self.n_muscles)))

        def write(out: np.ndarray) -> None:
            out[:] = act[: out.size] if contiguous else act[act_ids]

        return ObservationBlock("muscle_activation", self.n_muscles, write, "muscle activations in [0, 1]")

    def muscle_blocks(self, force_scale: float = 1e-3) -> list[ObservationBlock]:
        """The four muscle blocks in the order of the MyoSuite environments."""
        return [
            self.muscle_length_block(),
            self.muscle_velocity_block(),
            self.muscle_force_block(scale=force_scale),
            self.muscle_activation_block(),
        ]
