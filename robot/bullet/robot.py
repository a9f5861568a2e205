"""The differential-drive robot in a PyBullet world: pose, twist, wheel commands, camera pose.

Units and frames follow REP 103/105: ``base_link`` on the floor between the wheel contacts,
``camera_link`` at the top of the mast. Commands are a body twist (``v`` forward m/s, ``omega``
rad/s, counter-clockwise) turned into wheel speeds: ``ω_l = (v - ω b / 2) / r``,
``ω_r = (v + ω b / 2) / r`` for wheel radius ``r`` and separation ``b``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import pybullet as p
from pybullet_utils.bullet_client import BulletClient

from robot.backend import Pose2D
from robot.bullet.assets import robot_urdf_path
from robot.bullet.camera import Transform


@dataclass(frozen=True)
class DriveConfig:
    """The drive train (matches ``urdf/robot.urdf``) and its limits."""

    wheel_radius_m: float = 0.035
    wheel_separation_m: float = 0.18
    max_wheel_torque_nm: float = 1.5
    max_wheel_speed_rad_s: float = 20.0


@dataclass(frozen=True)
class JointInfo:
    """The fields of ``getJointInfo`` that we use."""

    index: int
    name: str
    link_name: str

    @classmethod
    def from_pybullet(cls, info: tuple[object, ...]) -> JointInfo:
        index, name, link_name = info[0], info[1], info[12]
        # pybullet hands back the index as int and the names as bytes
        assert isinstance(index, int) and isinstance(name, bytes) and isinstance(link_name, bytes)
        return cls(index, name.decode(), link_name.decode())


class DiffDriveRobot:
    """The loaded robot body; all calls go through the owning world's client."""

    def __init__(
        self, client: BulletClient, pose: Pose2D, config: DriveConfig | None = None
    ) -> None:
        self.client = client
        self.config = config or DriveConfig()
        # the client's calls of every physics step, looked up once: BulletClient builds a new
        # partial (bound to its physics client) on every attribute access
        self._base_pose = client.getBasePositionAndOrientation
        self._motors = client.setJointMotorControlArray
        self.body = client.loadURDF(
            str(robot_urdf_path()),
            basePosition=[pose.x, pose.y, 0.002],
            baseOrientation=p.getQuaternionFromEuler([0.0, 0.0, pose.yaw]),
        )
        joints = [
            JointInfo.from_pybullet(client.getJointInfo(self.body, j))
            for j in range(client.getNumJoints(self.body))
        ]
        self.link_index = {j.link_name: j.index for j in joints}
        self.wheels = [self.link_index["left_wheel_link"], self.link_index["right_wheel_link"]]
        self.camera_link = self.link_index["camera_link"]
        for w in self.wheels:
            client.changeDynamics(self.body, w, lateralFriction=1.0, rollingFriction=0.0)
        for name in ("front_caster_link", "rear_caster_link"):
            client.changeDynamics(
                self.body,
                self.link_index[name],
                lateralFriction=0.0,
                rollingFriction=0.0,
                spinningFriction=0.0,
            )
        self.command(0.0, 0.0)

    def pose(self) -> Pose2D:
        pos, quat = self._base_pose(self.body)
        yaw = p.getEulerFromQuaternion(quat)[2]
        return Pose2D(float(pos[0]), float(pos[1]), float(yaw))

    def twist(self) -> tuple[float, float]:
        """Forward speed (m/s, in the heading direction) and yaw rate (rad/s)."""
        lin, ang = self.client.getBaseVelocity(self.body)
        yaw = self.pose().yaw
        return float(lin[0] * math.cos(yaw) + lin[1] * math.sin(yaw)), float(ang[2])

    def command(self, v_m_s: float, omega_rad_s: float) -> None:
        """Set wheel velocity targets for the body twist ``(v, ω)`` (clipped to the limits)."""
        c = self.config
        half = omega_rad_s * c.wheel_separation_m / 2
        top = c.max_wheel_speed_rad_s
        # clipped as np.clip does (the same floats, signed zeros included), without NumPy's
        # cost per call: this runs every physics step
        speeds = [min(max(w / c.wheel_radius_m, -top), top) for w in (v_m_s - half, v_m_s + half)]
        self._motors(
            self.body,
            self.wheels,
            p.VELOCITY_CONTROL,
            targetVelocities=speeds,
            forces=[c.max_wheel_torque_nm] * 2,
        )

    def world_from_camera(self) -> Transform:
        state = self.client.getLinkState(self.body, self.camera_link, computeForwardKinematics=True)
        return Transform.from_pybullet(state[4], state[5])
