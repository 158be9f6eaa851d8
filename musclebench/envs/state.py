"""An episode in progress as plain data, and back: what a checkpoint needs to resume mid-episode.

A training run is checkpointed while its environments are in the middle of episodes. Resuming
it as the uninterrupted run would have gone on needs each env's whole state: MuJoCo's
integration state (``mjSTATE_INTEGRATION``: time, positions, velocities, activations, controls,
the solver's warm start, mocap poses), the env's random generator, and what the task keeps
between steps (a target drawn at reset, the start's root orientation, a rough terrain's
heights, a step counter). :meth:`musclebench.envs.base.MuscleEnv.get_sim_state` gathers them,
:meth:`~musclebench.envs.base.MuscleEnv.set_sim_state` puts them back; the helpers here do the
part that is the same for every object: its attributes that are plain data.

Everything returned is numbers, strings, ``None``, NumPy arrays of numbers, and lists and dicts
of those, so that a checkpoint stores it with ``torch.load(weights_only=True)`` in mind
(``agents.common.checkpoint.format``): nothing here is code, and restoring runs none.
"""
from __future__ import annotations

from collections.abc import Iterable, Mapping
from typing import Any, ClassVar

import mujoco
import numpy as np

__all__ = ["EpisodeState", "SimStateError", "plain_attributes", "restore_attributes", "generator_state", "set_generator_state"]

_SCALARS = (bool, int, float, str, type(None))


class SimStateError(ValueError):
    """A saved episode state that does not fit the env (or wrapper) asked to take it."""


def _plain_sequence(value: Any) -> bool:
    return isinstance(value, (list, tuple)) and all(isinstance(item, _SCALARS) for item in value)


def plain_attributes(obj: Any, exclude: Iterable[str] = ()) -> dict[str, Any]:
    """A copy of every attribute of ``obj`` (its ``__dict__``) that is plain data: numbers,
    strings, ``None``, NumPy numbers, arrays that hold no objects, and lists or tuples of
    scalars. Attributes holding other objects (the MuJoCo model and data, renderers, tasks,
    wrapped envs) are left out; their owner saves what of them is state."""
    skip = set(exclude)
    saved: dict[str, Any] = {}
    for name, value in vars(obj).items():
        if name in skip:
            continue
        if isinstance(value, np.ndarray):
            if not value.dtype.hasobject:
                saved[name] = value.copy()
        elif isinstance(value, np.generic):
            saved[name] = value.item()
        elif isinstance(value, _SCALARS):
            saved[name] = value
        elif _plain_sequence(value):
            saved[name] = list(value) if isinstance(value, list) else tuple(value)
    return saved


def restore_attributes(obj: Any, saved: Mapping[str, Any], where: str) -> None:
    """Put :func:`plain_attributes`'s copy back into ``obj``.

    An array attribute of the same shape and dtype is written in place, so that views of it (an
    observation vector that is a slice of a buffer) keep seeing it; any other value is assigned
    (an array that its owner replaces as it goes, such as a buffer still empty before the first
    step). ``where`` names ``obj`` in the error for a saved record that is not a mapping of names."""
    if not isinstance(saved, Mapping) or not all(isinstance(name, str) for name in saved):
        raise SimStateError(f"{where}: the saved attributes are not a mapping of names to values")
    current = vars(obj)
    for name, value in saved.items():
        present = current.get(name)
        if isinstance(present, np.ndarray) and isinstance(value, np.ndarray) \
                and present.shape == value.shape and present.dtype == value.dtype:
            present[...] = value
            continue
        if isinstance(value, np.ndarray):
            value = value.copy()
        elif isinstance(value, list):
            value = list(value)
        setattr(obj, name, value)


def generator_state(generator: np.random.Generator | None) -> dict[str, Any] | None:
    """The bit generator's state of ``generator`` (``None`` when there is none yet)."""
    return None if generator is None else dict(generator.bit_generator.state)


def set_generator_state(generator: np.random.Generator, state: Mapping[str, Any], where: str) -> None:
    name = type(generator.bit_generator).__name__
    if state.get("bit_generator") != name:
        raise SimStateError(f"{where}: the saved random generator is a {state.get('bit_generator')!r}, "
                            f"this env's a {name!r}")
    generator.bit_generator.state = dict(state)


class EpisodeState:
    """A mixin of :class:`musclebench.envs.base.MuscleEnv`: the episode in progress out and back.

    Uses the env's ``model``, ``data``, ``_state_spec`` (``mjSTATE_INTEGRATION``), ``_np_random``
    and ``_env_name``; a task that changes its MuJoCo model during episodes overrides
    :meth:`_model_state` and :meth:`_restore_model`.
    """

    _NOT_SIM_STATE: ClassVar[frozenset[str]] = frozenset({"render_mode", "_render_width", "_render_height",
                                                          "_camera_name", "_saved_state", "_excitation"})
    """Plain attributes that are not where the episode is: how the env is drawn, and a step's
    scratch written before it is read in every step (``_saved_state``, the physics copy a step
    that diverges returns to; ``_excitation``, the action as excitations)."""

    def _constant_attributes(self) -> frozenset[str]:
        """Plain attributes of this env's configuration that no episode changes, left out of
        :meth:`get_sim_state` (a flat or hilly walk's terrain heights: 78 KiB an env); none here."""
        return frozenset()

    def get_sim_state(self) -> dict[str, Any]:
        """The episode in progress as plain data: :meth:`set_sim_state` on an env of the same id
        and configuration makes its next steps, given the same actions, this env's bit for bit.

        Holds MuJoCo's integration state (``mjSTATE_INTEGRATION``), the random generator's
        state and every attribute of the env that is plain data (:func:`musclebench.envs.state.plain_attributes`):
        what the task keeps between steps (a target drawn at reset, a start orientation, a rough
        terrain's heights, the step counter), and what it recomputes each step, harmlessly
        restored too. What a task changes in its MuJoCo *model* (an object's shape, a terrain)
        comes back through :meth:`_restore_model`."""
        physics = np.empty(mujoco.mj_stateSize(self.model, self._state_spec))
        mujoco.mj_getState(self.model, self.data, physics, self._state_spec)
        return {
            "env": type(self).__qualname__,
            "physics": physics,
            "rng": generator_state(self._np_random),
            "attributes": plain_attributes(self, exclude=self._NOT_SIM_STATE | self._constant_attributes()),
            "model": self._model_state(),
        }

    def set_sim_state(self, state: Mapping[str, Any]) -> None:
        """Continue the episode :meth:`get_sim_state` saved, in this env.

        Raises:
            SimStateError: the state is of another env class, or its physics or arrays have
                other sizes (another model or configuration).
        """
        where = self._env_name()
        if state.get("env") != type(self).__qualname__:
            raise SimStateError(f"{where}: the saved episode state is of a {state.get('env')!r} env, "
                                f"this is a {type(self).__qualname__!r}")
        physics = np.asarray(state["physics"], dtype=np.float64)
        size = mujoco.mj_stateSize(self.model, self._state_spec)
        if physics.shape != (size,):
            raise SimStateError(f"{where}: the saved physics state has {physics.size} numbers, this model's "
                                f"{size}: the state comes from another model")
        restore_attributes(self, state["attributes"], where)
        if state["rng"] is not None:
            set_generator_state(self.np_random, state["rng"], where)
        self._restore_model(state["model"])  # may use data as scratch: before the physics
        mujoco.mj_setState(self.model, self.data, physics, self._state_spec)
        # Derived quantities (positions of bodies, forces) for whoever reads data before the
        # next step (a renderer); the step itself starts from the integration state alone.
        mujoco.mj_forward(self.model, self.data)

    def _model_state(self) -> dict[str, Any]:
        """What of the MuJoCo model this task changes during episodes, as plain data (none here)."""
        return {}

    def _restore_model(self, saved: Mapping[str, Any]) -> None:
        """Make the model the episode ran on from :meth:`_model_state`'s record and the restored
        attributes (a task that changes its model at reset overrides it)."""
