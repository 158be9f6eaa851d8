"""The checks of an env's render options and ``reset(options=...)``, one error naming the env.

:class:`~musclebench.envs.base.MuscleEnv` calls them: the render options at construction, before
any renderer exists, so that a wrong frame size or camera fails where it was passed, not at the
first frame (or never: Gymnasium's renderer draws an unknown camera name from the free camera
without a word); the reset options at every ``reset``, since an option nobody reads is a request
silently ignored. The reward weights are checked where they are parsed
(:func:`musclebench.envs.rewards.checked_weight`).
"""
from __future__ import annotations

import numbers
from collections.abc import Mapping
from typing import Any

import mujoco

MAX_FRAME_SIZE = 8192
"""The largest render width or height in pixels (an offscreen frame of 8192 x 8192 RGB bytes is
192 MiB; nothing here records frames larger than a few hundred pixels)."""


def check_render_options(owner: str, model: mujoco.MjModel, width: Any, height: Any, camera_name: Any) -> None:
    """``width`` and ``height`` whole numbers in ``[1, MAX_FRAME_SIZE]``, ``camera_name`` None or
    the name of one of ``model``'s cameras.

    Raises:
        TypeError: a size that is not a whole number, a camera name that is not text.
        ValueError: a size out of range, a camera the model does not have (its cameras named).
    """
    for name, value in (("width", width), ("height", height)):
        if isinstance(value, bool) or not isinstance(value, numbers.Integral):
            raise TypeError(f"{owner}(): {name} must be a whole number of pixels, got {value!r} ({type(value).__name__})")
        if not 1 <= value <= MAX_FRAME_SIZE:
            raise ValueError(f"{owner}(): {name} must be between 1 and {MAX_FRAME_SIZE} pixels, got {value}")
    if camera_name is None:
        return
    if not isinstance(camera_name, str):
        raise TypeError(f"{owner}(): camera_name must be the name of a camera of the model or None, got "
                        f"{camera_name!r} ({type(camera_name).__name__})")
    if mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_CAMERA, camera_name) < 0:
        cameras = [model.camera(i).name for i in range(model.ncam)]
        known = f"its cameras are {cameras}" if cameras else "the model has no camera"
        raise ValueError(f"{owner}(): camera_name {camera_name!r} names no camera of the model ({known}); pass one "
                         "of them, or None for the default view")


def check_reset_options(owner: str, options: Any, accepted: Mapping[str, str]) -> None:
    """``options`` of ``reset``: None, or a mapping whose keys are all in ``accepted`` (name ->
    what it does, as the env documents it).

    Raises:
        TypeError: not a mapping.
        ValueError: a key the env does not document (the documented ones named, or none).
    """
    if options is None:
        return
    if not isinstance(options, Mapping):
        raise TypeError(f"{owner}.reset(): options must be a dict or None, got {options!r} ({type(options).__name__})")
    unknown = sorted(str(key) for key in options if key not in accepted)
    if unknown:
        known = f"it accepts only {sorted(accepted)}" if accepted else "it takes no reset options"
        raise ValueError(f"{owner}.reset(): unknown option(s) {unknown}; {known} (reset(seed=...) sets the seed)")
