"""Drawing an env: whether ``render_mode="human"`` can open a window here, and ``render``/``close``.

Whether a window can open is asked before MuJoCo's GLFW is: without a display, GLFW's window
creation fails inside MuJoCo's viewer with a C assertion that aborts the interpreter (exit status
134, nothing to catch). The base env asks this first and raises a Python error that names the
offscreen alternative instead.
"""
from __future__ import annotations

import os
import sys

import gymnasium

OFFSCREEN_BACKENDS = frozenset({"egl", "osmesa"})


def human_render_problem(environ: dict[str, str] | None = None, platform: str | None = None) -> str | None:
    """Why a ``human`` window cannot open in this process, or None when it can be tried."""
    environ = os.environ if environ is None else environ
    platform = sys.platform if platform is None else platform
    backend = environ.get("MUJOCO_GL", "").lower()
    if backend in OFFSCREEN_BACKENDS:
        return f"MUJOCO_GL={backend} is an offscreen backend, which opens no window"
    if platform.startswith("linux") and not (environ.get("DISPLAY") or environ.get("WAYLAND_DISPLAY")):
        return "there is no display (DISPLAY and WAYLAND_DISPLAY are unset)"
    return None


def human_render_error(env_name: str, problem: str) -> str:
    return (
        f"{env_name}: render_mode='human' needs a window, but {problem}; use render_mode='rgb_array' "
        "for offscreen frames (with MUJOCO_GL=egl or MUJOCO_GL=osmesa on a machine without a display)"
    )


class Rendering:
    """``render`` and ``close`` of :class:`musclebench.envs.base.MuscleEnv` (a mixin): one MuJoCo
    renderer, made at the first frame, of the env's ``model`` and ``data`` with the render options
    the base's constructor took (``render_mode``, ``_render_width``, ``_render_height``,
    ``_camera_name``) and the task's ``default_camera_config``."""

    def render(self):
        if self.render_mode is None:
            gymnasium.logger.warn(
                f"{self._env_name()}: render() called without a render_mode; pass "
                "render_mode='rgb_array' (offscreen, set MUJOCO_GL=egl or osmesa on a headless "
                "machine) or 'human' to gymnasium.make"
            )
            return None
        if self._renderer is None:
            from gymnasium.envs.mujoco.mujoco_rendering import MujocoRenderer

            self._renderer = MujocoRenderer(
                self.model,
                self.data,
                default_cam_config=dict(self.default_camera_config),
                width=self._render_width,
                height=self._render_height,
                camera_name=self._camera_name,
                # Tendon-heavy models (700 muscles) draw thousands of visual geoms.
                max_geom=10000,
            )
            if self._camera_name is None:
                # Without a camera name Gymnasium's renderer passes camera id -1 to every offscreen
                # frame, which makes the camera free again and drops the type of
                # default_camera_config (a walk's tracking camera stayed where the episode began);
                # no id keeps the configured camera as it is.
                self._renderer.camera_id = None
        return self._renderer.render(self.render_mode)

    def close(self):
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None
