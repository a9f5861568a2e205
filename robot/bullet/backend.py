"""The ``bullet`` backend: :class:`robot.backend.Backend` on a PyBullet office.

The robot starts at the centre of ``world.robot_start`` facing east (yaw 0, REP 103) and only
ever moves by wheel torque: navigation (:mod:`robot.bullet.navigation`) and turning in place
to look (:meth:`BulletBackend.observe`). Cells found blocked by obstacles are remembered for
later navigations of the same backend.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from asppomdp.grid import Cell
from robot.backend import Pose2D
from robot.bullet.camera import CameraConfig, render
from robot.bullet.navigation import BulletNavigation, NavConfig, wrap_angle
from robot.bullet.robot import DiffDriveRobot
from robot.bullet.scene import BulletScene, SceneConfig, default_confidence
from robot.bullet.studio import appearance_model, instance_model
from robot.bullet.world import BulletWorld, PhysicsConfig
from robot.floorplan import FloorPlan
from robot.vision.appearance import AppearanceModel
from robot.vision.instances import InstanceModel
from robot.world import World


@dataclass(frozen=True)
class TurnConfig:
    """Turning in place to look: gains, tolerance and a time limit."""

    gain: float = 4.0
    max_rate_rad_s: float = 3.0
    tol_rad: float = 0.03
    settle_rate_rad_s: float = 0.05
    limit_s: float = 6.0


class BulletBackend:
    """A mission's robot and office in one PyBullet client (``DIRECT`` unless ``gui``)."""

    def __init__(
        self,
        world: World,
        gui: bool = False,
        *,
        start_yaw_rad: float = 0.0,
        camera: CameraConfig | None = None,
        nav: NavConfig | None = None,
        physics: PhysicsConfig | None = None,
        scene: SceneConfig | None = None,
        turn: TurnConfig | None = None,
        confidence: Callable[[float], float] | None = None,
    ) -> None:
        self.world = world
        # the recogniser's confidence at a distance (calibrated precision, from bt)
        self.confidence = confidence or default_confidence
        self.floorplan: FloorPlan = world.floorplan
        self.camera = camera or CameraConfig()
        self.nav_config = nav or NavConfig()
        self.scene_config = scene or SceneConfig()
        self.turn_config = turn or TurnConfig()
        self.sim = BulletWorld(world.floorplan, world.objects, gui=gui, config=physics)
        x, y = self.floorplan.cell_center_xy(world.robot_start)
        self.robot = DiffDriveRobot(self.sim.client, Pose2D(x, y, start_yaw_rad))
        self.sim.step(30)  # settle on the wheels
        self.blocked_cells: set[Cell] = set()
        self._hidden = frozenset(t.name for t in world.targets)
        # What the recogniser may name: the world's objects, the ones the KB is told of.
        self.candidates = tuple((o.name, o.cls) for o in world.objects)

    def robot_pose(self) -> Pose2D:
        return self.robot.pose()

    def robot_cell(self) -> Cell:
        pose = self.robot.pose()
        return self.floorplan.xy_to_cell(pose.x, pose.y)

    def navigate(self, goal: Cell, avoid_rooms: frozenset[str] = frozenset()) -> BulletNavigation:
        return BulletNavigation(
            self.sim, self.robot, goal, frozenset(avoid_rooms), self.blocked_cells, self.nav_config
        )

    def turn_to(self, yaw_rad: float) -> bool:
        """Turn in place under physics to ``yaw_rad``; whether it got there in the time limit."""
        cfg = self.turn_config
        dt = self.sim.config.time_step_s
        for _ in range(math.ceil(cfg.limit_s / dt)):
            err = wrap_angle(yaw_rad - self.robot.pose().yaw)
            _, rate = self.robot.twist()
            if abs(err) < cfg.tol_rad and abs(rate) < cfg.settle_rate_rad_s:
                self.robot.command(0.0, 0.0)
                return True
            omega = float(np.clip(cfg.gain * err, -cfg.max_rate_rad_s, cfg.max_rate_rad_s))
            self.robot.command(0.0, omega)
            self.sim.step(1)
        self.robot.command(0.0, 0.0)
        return False

    def model(self, cls: str) -> AppearanceModel:
        return appearance_model(cls, self.camera)

    def instance(self, name: str, cls: str) -> InstanceModel:
        return instance_model(name, cls, self.camera)

    def capture(self) -> BulletScene:
        """Render the camera as it points now."""
        image = render(self.sim.client, self.robot.world_from_camera(), self.camera)
        return BulletScene(
            image,
            self.floorplan,
            self.candidates,
            self._hidden,
            self.model,
            self.scene_config,
            instance_models=self.instance,
            confidence=self.confidence,
        )

    def observe(self, look_at: Cell) -> BulletScene:
        """Turn to face the centre of ``look_at`` (under physics), then capture a scene."""
        pose = self.robot.pose()
        cx, cy = self.floorplan.cell_center_xy(look_at)
        if math.hypot(cx - pose.x, cy - pose.y) > 1e-3:
            self.turn_to(math.atan2(cy - pose.y, cx - pose.x))
            self.sim.step(6)
        return self.capture()

    def is_room_open(self, room: str) -> bool:
        """Whether every door of ``room`` is open in the simulated world now."""
        return all(self.sim.door_open[d.cell] for d in self.floorplan.doors_of(room))

    def object_room(self, name: str) -> str | None:
        """Where ``name`` stands in the simulated world (None when it is not there)."""
        return self.world.room_of_object(name)

    def set_door(self, room: str, is_open: bool) -> None:
        """Open or shut every door of ``room`` in the simulated world."""
        for d in self.floorplan.doors_of(room):
            self.sim.set_door(d.cell, is_open)

    def close(self) -> None:
        self.sim.close()

    def __enter__(self) -> BulletBackend:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
