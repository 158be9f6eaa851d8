"""The training envs' episodes in progress, for a checkpoint that resumes exactly.

A checkpoint is written while the training envs are in the middle of their episodes. Without
their state a resumed run resets them and goes on with fresh episodes: a valid run of the same
protocol, but not the one an uninterrupted run would have been. With it (checkpoint format 4),
the resumed run is the uninterrupted one, bit for bit: every env's simulation, random generator
and task state (:meth:`musclebench.envs.base.MuscleEnv.get_sim_state`), what its wrappers count
(Gymnasium's ``TimeLimit`` steps, SB3's ``Monitor`` rewards), and the learner's side of the
sampler (SB3's last observation; what its vec wrappers carry between steps, such as the return
that ``VecNormalize`` accumulates for the reward normalization or DEP-RL's last observation).

An env that cannot save its episode (it has no ``get_sim_state``) makes :func:`sampler_state`
return ``None`` with the reason; such a checkpoint resumes as before, with fresh episodes, and
says so.
"""
from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import gymnasium as gym
import numpy as np
from stable_baselines3.common.vec_env import DummyVecEnv, VecEnv, VecEnvWrapper

from musclebench.envs.state import SimStateError, plain_attributes, restore_attributes

__all__ = ["NOT_STARTED", "NotRestorable", "env_state", "restore_env_state", "sampler_state", "restore_sampler_state"]


NOT_STARTED = "no episode has started yet"
"""Why a checkpoint taken before the first reset holds no episodes: the resumed run's first
``learn`` resets the envs with the seeds the uninterrupted run's does (seed + step 0)."""


class NotRestorable(RuntimeError):
    """An env (or vec env) that cannot save an episode in progress."""


def _layers(outer: Any, wrapper_class: type, inner: str) -> tuple[list[Any], Any]:
    """The wrappers of ``outer`` (a gym env or a vec env), outermost first, and what they wrap."""
    wrappers = []
    while isinstance(outer, wrapper_class):
        wrappers.append(outer)
        outer = getattr(outer, inner)
    return wrappers, outer


def _save_layers(wrappers: Sequence[Any]) -> list[dict[str, Any]]:
    return [{"class": type(w).__qualname__, "attributes": plain_attributes(w)} for w in wrappers]


def _restore_layers(wrappers: Sequence[Any], saved: Sequence[Mapping[str, Any]], what: str) -> None:
    """Put :func:`_save_layers`'s record back, refusing a record of other wrappers."""
    names = [type(w).__qualname__ for w in wrappers]
    if [layer["class"] for layer in saved] != names:
        raise SimStateError(f"the saved {what} was wrapped in {[layer['class'] for layer in saved]}, this one in {names}")
    for wrapper, layer in zip(wrappers, saved, strict=True):
        restore_attributes(wrapper, layer["attributes"], type(wrapper).__qualname__)


def env_state(env: gym.Env) -> dict[str, Any]:
    """One training env's episode in progress: its wrappers' plain attributes, outermost first,
    and the base env's :meth:`get_sim_state`."""
    wrappers, base = _layers(env, gym.Wrapper, "env")
    if not callable(getattr(base, "get_sim_state", None)):
        raise NotRestorable(f"the env {type(base).__qualname__} cannot save an episode in progress (no get_sim_state)")
    return {
        "wrappers": _save_layers(wrappers),
        "env": base.get_sim_state(),
    }


def restore_env_state(env: gym.Env, state: Mapping[str, Any]) -> None:
    """Put :func:`env_state`'s record back into an env built the same way."""
    wrappers, base = _layers(env, gym.Wrapper, "env")
    _restore_layers(wrappers, state["wrappers"], "env")
    base.set_sim_state(state["env"])


def _base_vec_env(venv: VecEnv) -> VecEnv:
    return _layers(venv, VecEnvWrapper, "venv")[1]


def vec_env_states(venv: VecEnv) -> list[dict[str, Any]]:
    """:func:`env_state` of every env of ``venv`` (in-process or in worker processes)."""
    base = _base_vec_env(venv)
    if isinstance(base, DummyVecEnv):
        return [env_state(env) for env in base.envs]
    getter = getattr(base, "get_env_states", None)
    if getter is None:
        raise NotRestorable(f"the vec env {type(base).__qualname__} cannot save its envs' episodes")
    return getter()


def set_vec_env_states(venv: VecEnv, states: Sequence[Mapping[str, Any]]) -> None:
    base = _base_vec_env(venv)
    if len(states) != base.num_envs:
        raise SimStateError(f"the checkpoint holds {len(states)} envs' episodes, this sampler has {base.num_envs} envs")
    if isinstance(base, DummyVecEnv):
        for env, state in zip(base.envs, states, strict=True):
            restore_env_state(env, state)
        return
    base.set_env_states(list(states))


def sampler_state(model, vec_normalize) -> tuple[dict[str, Any] | None, str | None]:
    """(the sampler's state, None), or (None, why not) when an env cannot save its episode.

    ``model``: the SB3 model whose ``env`` chain ends in ``vec_normalize``'s envs; its last
    observation (normalized and raw) is where its next step starts."""
    if model._last_obs is None:
        return None, NOT_STARTED
    try:
        envs = vec_env_states(vec_normalize)
    except NotRestorable as exc:
        return None, str(exc)
    state = {
        "envs": envs,
        "vec_wrappers": _save_layers(_vec_wrappers(model.env)),
        "last_obs": np.array(model._last_obs),
        "last_original_obs": None if model._last_original_obs is None else np.array(model._last_original_obs),
        "last_episode_starts": np.array(model._last_episode_starts),
    }
    return state, None


def _vec_wrappers(venv: VecEnv) -> list[VecEnvWrapper]:
    """The vec wrappers between the learner and the envs, outermost first. Their plain attributes
    are what they carry from one step to the next: ``VecNormalize``'s discounted return of each
    env (its running statistics are saved with the model), DEP-RL's last observation and
    intervention mask (agents.deprl), none for a pass-through."""
    return _layers(venv, VecEnvWrapper, "venv")[0]


def restore_sampler_state(model, vec_normalize, state: Mapping[str, Any]) -> None:
    """Continue the sampler where :func:`sampler_state` left it: the next ``learn`` does not reset."""
    set_vec_env_states(vec_normalize, state["envs"])
    last_obs = np.asarray(state["last_obs"])
    expected = (vec_normalize.num_envs, *vec_normalize.observation_space.shape)
    if last_obs.shape != expected:
        raise SimStateError(f"the checkpoint's last observation has shape {last_obs.shape}, this sampler's {expected}")
    model._last_obs = last_obs.copy()
    original = state["last_original_obs"]
    model._last_original_obs = None if original is None else np.asarray(original).copy()
    model._last_episode_starts = np.asarray(state["last_episode_starts"]).copy()
    _restore_layers(_vec_wrappers(model.env), state["vec_wrappers"], "sampler")
