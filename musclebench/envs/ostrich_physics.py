"""The ostrich as a dm_control ``Physics``: the quantities of the run task, by name.

Used by both forms of Ostrich-Run (:mod:`musclebench.envs.ostrich`): the dm_control
environment steps it, the Gymnasium env wraps its own ``MjData`` in it.
"""
from __future__ import annotations

import mujoco
import numpy as np
from dm_control import mujoco as dm_mujoco
from dm_control.mujoco import wrapper

from musclebench.models import ostrich as ostrich_model


class OstrichPhysics(dm_mujoco.Physics):
    """dm_control Physics of the ostrich, with the quantities of the run task by name.

    Build it from a model with :meth:`from_mujoco_model`, or around an existing ``MjData`` with
    :meth:`wrap` (what the Gymnasium env does: the physics then reads and writes that data).
    Every accessor reads the current ``data``; position-dependent values (heights) are those of
    MuJoCo's last kinematics pass, as everywhere in MuJoCo after ``mj_step``.
    """

    HEAD_BODY = "head"
    PELVIS_GEOM = "pelvis"
    FEET_BODIES = ("r_pes", "l_pes")
    TORSO_ANGLE_JOINT = "root_rot_y"  # pitch of the root: the torso's forward/backward tilt
    ROOT_X_JOINT = "root_x"
    ROOT_JOINTS = ("root_x", "root_y", "root_z", "root_rot_x", "root_rot_y", "root_rot_z")

    @classmethod
    def from_mujoco_model(cls, model: mujoco.MjModel) -> OstrichPhysics:
        return cls.wrap(mujoco.MjData(model))

    @classmethod
    def wrap(cls, data: mujoco.MjData) -> OstrichPhysics:
        """A physics that shares ``data`` (and its model) instead of copying it."""
        return cls(wrapper.MjData(data))

    def _reload_from_data(self, data):
        super()._reload_from_data(data)
        self._bind()

    def after_reset(self):
        # dm_control's default recomputes with actuation disabled, which would report zero
        # muscle force at reset; the passive force of a stretched muscle is real, and the
        # Gymnasium path (plain mj_forward) reports it, so do the same here.
        self.forward()

    def _bind(self) -> None:
        """Resolve names to indices and keep views of the data arrays, once."""
        model, data = self.model.ptr, self.data.ptr
        if not np.all(model.actuator_dyntype == mujoco.mjtDyn.mjDYN_MUSCLE) or model.na != model.nu:
            raise ValueError("OstrichPhysics: every actuator of the ostrich must be a muscle with one activation")
        root_joints = [model.joint(name).id for name in self.ROOT_JOINTS]
        if [int(model.jnt_qposadr[j]) for j in root_joints] != list(range(6)) or model.nq != model.nv:
            raise ValueError("OstrichPhysics: the model's first six coordinates must be the root's slides and hinges")
        self._head_id = model.body(self.HEAD_BODY).id
        self._pelvis_geom_id = model.geom(self.PELVIS_GEOM).id
        self._feet_ids = np.array([model.body(name).id for name in self.FEET_BODIES])
        self._torso_angle_adr = int(model.jnt_qposadr[model.joint(self.TORSO_ANGLE_JOINT).id])
        self._root_x_adr = int(model.jnt_qposadr[model.joint(self.ROOT_X_JOINT).id])
        sensor = model.sensor(ostrich_model.COM_VELOCITY_SENSOR)
        adr = int(sensor.adr[0])
        self._xpos, self._geom_xpos = data.xpos, data.geom_xpos
        self._qpos, self._qvel, self._act = data.qpos, data.qvel, data.act
        self._com_velocity = data.sensordata[adr : adr + 3]
        self._muscle_force = data.actuator_force
        self._muscle_length = data.actuator_length
        self._muscle_velocity = data.actuator_velocity
        self.n_muscles = int(model.nu)
        # Hinge joints after the root, with their ranges, for the reset pose.
        self.joint_qpos = np.arange(6, model.nq)
        self.joint_ranges = model.jnt_range[6:].copy()

    # ------------------------------------------------------------------ named quantities
    def head_height(self) -> float:
        """Height of the ``head`` body's frame above the floor (m)."""
        return float(self._xpos[self._head_id, 2])

    def pelvis_height(self) -> float:
        """Height of the ``pelvis`` geom's centre (m)."""
        return float(self._geom_xpos[self._pelvis_geom_id, 2])

    def feet_heights(self, out: np.ndarray | None = None) -> np.ndarray:
        """Heights of the right and left foot (``r_pes``, ``l_pes`` bodies) (m)."""
        out = np.empty(2) if out is None else out
        out[0] = self._xpos[self._feet_ids[0], 2]
        out[1] = self._xpos[self._feet_ids[1], 2]
        return out

    def torso_angle(self) -> float:
        """Pitch of the root (``root_rot_y``, rad): positive tilts the head down."""
        return float(self._qpos[self._torso_angle_adr])

    def center_of_mass_velocity(self) -> np.ndarray:
        """Linear velocity of the whole body's centre of mass, world frame (m/s); a view."""
        return self._com_velocity

    def horizontal_velocity(self) -> float:
        """Centre-of-mass velocity along world x (m/s): the rewarded quantity."""
        return float(self._com_velocity[0])

    def joint_positions(self) -> np.ndarray:
        """qpos without the root's x position (its value is arbitrary in a run); a view."""
        return self._qpos[self._root_x_adr + 1 :]

    def joint_velocities(self) -> np.ndarray:
        return self._qvel

    def muscle_activations(self) -> np.ndarray:
        return self._act

    def muscle_forces(self) -> np.ndarray:
        return self._muscle_force

    def muscle_lengths(self) -> np.ndarray:
        return self._muscle_length

    def muscle_velocities(self) -> np.ndarray:
        return self._muscle_velocity
