"""Rendering without a display: ``human`` is refused with a Python error, ``check_env`` passes on every id."""
from __future__ import annotations

import subprocess
import sys
import warnings

import gymnasium
import pytest

from musclebench import registry
from musclebench.envs.rendering import human_render_problem

IDS = [entry.id for entry in registry.entries()]


@pytest.mark.parametrize(
    ("environ", "platform", "expected"),
    [
        ({"MUJOCO_GL": "egl", "DISPLAY": ":0"}, "linux", "MUJOCO_GL=egl"),
        ({"MUJOCO_GL": "OSMesa"}, "darwin", "MUJOCO_GL=osmesa"),
        ({}, "linux", "no display"),
        ({"DISPLAY": ":0"}, "linux", None),
        ({"WAYLAND_DISPLAY": "wayland-0", "MUJOCO_GL": "glfw"}, "linux", None),
        ({}, "darwin", None),
    ],
)
def test_a_window_is_judged_possible_only_with_a_display_and_a_windowing_backend(environ, platform, expected):
    problem = human_render_problem(environ, platform)
    assert (problem is None) if expected is None else (expected in problem)


@pytest.mark.parametrize("backend", ["egl", None])
def test_human_rendering_without_a_display_raises_and_the_interpreter_lives(backend):
    """In a child process without DISPLAY: GLFW's abort (exit 134) would end it; a ValueError must not."""
    code = (
        "import gymnasium, musclebench\n"
        "try:\n"
        "    env = gymnasium.make('musclebench/MyoHandReorient100-v0', render_mode='human')\n"
        "    env.reset(seed=0); env.render()\n"
        "except ValueError as error:\n"
        "    print('refused:', error)\n"
        "print('alive')\n"
    )
    environ = {k: v for k, v in __import__("os").environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY", "MUJOCO_GL")}
    if backend is not None:
        environ["MUJOCO_GL"] = backend
    if sys.platform != "linux" and backend is None:
        pytest.skip("a missing DISPLAY means no display only on Linux")
    run = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=environ, timeout=300)
    assert run.returncode == 0, f"rc {run.returncode}: {run.stderr[-1500:]}"
    refused = [line for line in run.stdout.splitlines() if line.startswith("refused:")]
    assert refused and "rgb_array" in refused[0] and "MUJOCO_GL" in refused[0]
    assert run.stdout.rstrip().endswith("alive")


@pytest.mark.slow
@pytest.mark.parametrize("env_id", IDS)
def test_gymnasiums_check_env_with_its_render_check_passes(env_id, monkeypatch):
    from gymnasium.utils.env_checker import check_env

    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    env = gymnasium.make(env_id)
    try:
        probe = gymnasium.make(env_id, render_mode="rgb_array", width=32, height=24)
        try:
            probe.reset(seed=0)
            probe.render()
        except Exception as error:  # no offscreen GL here: the render check cannot run
            pytest.skip(f"no offscreen GL backend (set MUJOCO_GL=egl or osmesa): {error}")
        finally:
            probe.close()
        assert "human" not in env.metadata["render_modes"]
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # unbounded observation boxes: Gymnasium's advice, not an error
            check_env(env.unwrapped, skip_render_check=False)
    finally:
        env.close()


def _move_root(env, distance: float) -> None:
    """Translate the walker's root ``distance`` m along the task's forward direction (free or slide joints)."""
    import mujoco
    import numpy as np

    model, data = env.model, env.data
    forward = np.asarray(env._forward, dtype=float)
    first = model.body_jntadr[env._root_id]
    for joint in range(first, first + model.body_jntnum[env._root_id]):
        address = model.jnt_qposadr[joint]
        if model.jnt_type[joint] == mujoco.mjtJoint.mjJNT_FREE:
            data.qpos[address:address + 2] += distance * forward[:2]
        elif model.jnt_type[joint] == mujoco.mjtJoint.mjJNT_SLIDE:
            data.qpos[address] += distance * float(np.dot(model.jnt_axis[joint][:2], forward[:2]))
    mujoco.mj_forward(model, data)


@pytest.mark.parametrize("env_id", ["musclebench/LegsWalk-v0", "musclebench/MyoLegsWalk-v0"])
def test_a_walks_frames_follow_the_walker(env_id):
    """The walk's side view tracks the root: 5 m on, the camera looks at the walker, not where it began
    (Gymnasium's renderer made every offscreen camera free again, and a walking policy left the frame)."""
    import numpy as np

    env = gymnasium.make(env_id, render_mode="rgb_array", width=160, height=120)
    try:
        env.reset(seed=0)
        walk = env.unwrapped
        try:
            start = env.render().astype(int)
        except Exception as error:  # noqa: BLE001 - no offscreen GL here
            pytest.skip(f"no offscreen GL backend (set MUJOCO_GL=egl or osmesa): {error}")
        _move_root(walk, 5.0)
        moved = env.render().astype(int)
        camera = walk._renderer.viewer.cam
        com = walk.data.subtree_com[walk._root_id]
        assert np.linalg.norm(camera.lookat[:2] - com[:2]) < 0.05, (camera.lookat, com)
        if env_id == "musclebench/LegsWalk-v0":  # a plain floor: the walker is drawn where it was
            changed = (np.abs(moved - start).max(axis=-1) > 40)[30:90, 50:110].mean()
            assert changed < 0.05, changed  # a camera left behind changes 13 % of the centre
    finally:
        env.close()


def test_arm_locates_view_holds_the_bottle_and_every_target():
    """Arm-Locate's camera looks at the table: the bottle moved 10 cm changes at least 0.5 % of the
    frame (the base's 3 m side view: 0.15 %), and the target marker at each corner of the box the
    task draws targets from is drawn whole inside the frame (no changed pixel on its border)."""
    import itertools

    import mujoco
    import numpy as np

    env = gymnasium.make("musclebench/ArmLocate-v0", render_mode="rgb_array", width=160, height=120)
    try:
        env.reset(seed=0)
        locate = env.unwrapped
        start = locate.data.xpos[locate._object_id].copy()

        def frame():
            mujoco.mj_forward(locate.model, locate.data)
            return env.render().astype(int)

        def changed(a, b):
            return np.abs(a - b).max(axis=-1) > 40

        locate.set_target(start + np.array([0.0, 0.0, 20.0]), np.zeros(2))  # far out of view
        try:
            away = frame()
        except Exception as error:  # noqa: BLE001 - no offscreen GL here
            pytest.skip(f"no offscreen GL backend (set MUJOCO_GL=egl or osmesa): {error}")
        for corner in itertools.product(*zip(locate.target_position_low, locate.target_position_high)):
            locate.set_target(start + np.array(corner), np.zeros(2))
            marker = changed(frame(), away)
            assert marker.any(), corner
            border = np.concatenate([marker[0], marker[-1], marker[:, 0], marker[:, -1]])
            assert not border.any(), corner
        locate.set_target(start + np.array([0.0, 0.0, 20.0]), np.zeros(2))
        bottle_z = locate.model.jnt_qposadr[locate.model.body_jntadr[locate._object_id] + 2]
        locate.data.qpos[bottle_z] += 0.1
        assert changed(frame(), away).mean() >= 0.005
    finally:
        env.close()
