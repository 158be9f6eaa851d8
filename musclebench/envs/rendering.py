"""Whether ``render_mode="human"`` can open a window here, asked before MuJoCo's GLFW is.

Without a display, GLFW's window creation fails inside MuJoCo's viewer with a C assertion that
aborts the interpreter (exit status 134, nothing to catch). The base env asks this first and
raises a Python error that names the offscreen alternative instead.
"""
from __future__ import annotations

import os
import sys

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
