"""The PyBullet office: floor, walls, door leaves and objects built from a floor plan.

The world owns its physics client (a :class:`BulletClient`, so no client id is passed around),
runs in ``DIRECT`` mode unless asked for the GUI and a display exists, and never steps in real
time. Walls are merged row runs of ``#`` cells, a full cell thick; the map's outer edge gets a
thin wall all round whether or not a hallway runs along it. A closed door (``=``) has a leaf
across its cell; an open door's leaf stands folded along one side of the cell, clear of the way.
Objects stand, fixed, at their cell-quadrant centres, turned by a multiple of 90° drawn from
their name (so footprints stay inside the quadrant), wearing their name's label
(:mod:`robot.bullet.labels`).
"""

from __future__ import annotations

import contextlib
import os
import sys
from collections.abc import Iterable, Iterator, Sequence
from dataclasses import dataclass

import numpy as np
import pybullet as p
from pybullet_utils.bullet_client import BulletClient

from asppomdp.grid import Cell
from robot.bullet.assets import object_urdf_path, variant_of
from robot.bullet.labels import LabelTextures
from robot.floorplan import FloorPlan
from robot.world import PlacedObject, object_yaw

FLOOR_RGBA = (0.78, 0.78, 0.76, 1.0)
WALL_RGBA = (0.86, 0.84, 0.8, 1.0)
DOOR_RGBA = (0.55, 0.47, 0.4, 1.0)
BOX_RGBA = (0.45, 0.42, 0.38, 1.0)


@dataclass(frozen=True)
class PhysicsConfig:
    """Simulation settings: fixed step, no real-time stepping."""

    time_step_s: float = 1.0 / 120.0
    solver_iterations: int = 30
    gravity_m_s2: float = 9.81
    wall_height_m: float = 1.2
    door_thickness_m: float = 0.05
    outer_wall_thickness_m: float = 0.1


@contextlib.contextmanager
def _stdout_silenced() -> Iterator[None]:
    """Point file descriptor 1 at /dev/null: PyBullet's C code prints on connect, and stdout
    must stay clean for ``--json`` output."""
    sys.stdout.flush()
    saved = os.dup(1)
    devnull = os.open(os.devnull, os.O_WRONLY)
    try:
        os.dup2(devnull, 1)
        yield
    finally:
        os.dup2(saved, 1)
        os.close(saved)
        os.close(devnull)


class _StdoutOnStderr:
    """Point file descriptor 1 at stderr until :meth:`restore`: the GUI's threads print on
    stdout at any time from connect to disconnect (``ven = Mesa/X.org``, ``stopping threads``),
    and stdout must stay clean for ``--json`` output."""

    def __init__(self) -> None:
        sys.stdout.flush()
        self._saved: int | None = os.dup(1)
        os.dup2(2, 1)

    def restore(self) -> None:
        if self._saved is None:
            return
        sys.stdout.flush()
        os.dup2(self._saved, 1)
        os.close(self._saved)
        self._saved = None


def display_available() -> bool:
    return bool(os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))


class BulletWorld:
    """A physics client holding one office. Bodies are looked up by the ids kept here."""

    def __init__(
        self,
        floorplan: FloorPlan,
        objects: Sequence[PlacedObject] = (),
        *,
        gui: bool = False,
        config: PhysicsConfig | None = None,
    ) -> None:
        self.floorplan = floorplan
        self.config = config or PhysicsConfig()
        mode = p.GUI if gui and display_available() else p.DIRECT
        self._gui_stdout: _StdoutOnStderr | None = None
        if mode == p.GUI:
            self._gui_stdout = _StdoutOnStderr()
            try:
                self.client = BulletClient(connection_mode=mode)
            except BaseException:
                self._gui_stdout.restore()
                raise
        else:
            with _stdout_silenced():
                self.client = BulletClient(connection_mode=mode)
        c = self.client
        self._step_simulation = c.stepSimulation  # looked up once (see step)
        c.setRealTimeSimulation(0)
        c.setGravity(0, 0, -self.config.gravity_m_s2)
        c.setTimeStep(self.config.time_step_s)
        c.setPhysicsEngineParameter(numSolverIterations=self.config.solver_iterations)
        if mode == p.GUI:
            c.configureDebugVisualizer(p.COV_ENABLE_GUI, 0)
            # the window redraws after every body loaded while rendering is on: build the
            # office unseen, then show it (the usual PyBullet idiom)
            c.configureDebugVisualizer(p.COV_ENABLE_RENDERING, 0)
        self.sim_time_s = 0.0
        self.floor = self._build_floor()
        self.walls = self._build_walls()
        self.door_leaves: dict[int, Cell] = {}  # body id -> door cell
        self.door_body: dict[Cell, int] = {}
        self.door_open: dict[Cell, bool] = {}  # the true state of every door, now
        for door in floorplan.doors:
            body = self._build_door(door.cell, door.is_open)
            self.door_leaves[body] = door.cell
            self.door_body[door.cell] = body
            self.door_open[door.cell] = door.is_open
        self.labels = LabelTextures(c)
        self.object_body: dict[str, int] = {}
        self.body_object: dict[int, PlacedObject] = {}
        for obj in objects:
            self.place_object(obj)
        if mode == p.GUI:
            c.configureDebugVisualizer(p.COV_ENABLE_RENDERING, 1)

    # -- building ------------------------------------------------------------------------
    def add_box(
        self,
        half_extents_m: tuple[float, float, float],
        position: tuple[float, float, float],
        *,
        yaw: float = 0.0,
        mass_kg: float = 0.0,
        rgba: tuple[float, float, float, float] = BOX_RGBA,
    ) -> int:
        """A box body (static when ``mass_kg`` is 0); returns its body id."""
        c = self.client
        col = c.createCollisionShape(p.GEOM_BOX, halfExtents=list(half_extents_m))
        vis = c.createVisualShape(p.GEOM_BOX, halfExtents=list(half_extents_m), rgbaColor=rgba)
        body = c.createMultiBody(
            baseMass=mass_kg,
            baseCollisionShapeIndex=col,
            baseVisualShapeIndex=vis,
            basePosition=list(position),
            baseOrientation=p.getQuaternionFromEuler([0, 0, yaw]),
        )
        c.changeDynamics(body, -1, lateralFriction=0.8)
        return int(body)

    def _build_floor(self) -> int:
        c = self.client
        rows, cols = self.floorplan.shape
        s = self.floorplan.cell_size_m
        half = [cols * s / 2 + 1.0, rows * s / 2 + 1.0, 0.01]
        col = c.createCollisionShape(p.GEOM_PLANE)
        vis = c.createVisualShape(p.GEOM_BOX, halfExtents=half, rgbaColor=FLOOR_RGBA)
        body = c.createMultiBody(0, col, vis, basePosition=[cols * s / 2, rows * s / 2, 0.0])
        c.changeDynamics(body, -1, lateralFriction=1.0)
        return int(body)

    def _build_walls(self) -> list[int]:
        plan, cfg = self.floorplan, self.config
        s, h = plan.cell_size_m, cfg.wall_height_m
        rows, cols = plan.shape
        bodies = []
        walls = np.asarray(plan.walls)
        for r in range(rows):
            # Row runs of wall cells: starts and ends from the difference of the padded row.
            edges = np.diff(np.concatenate([[0], walls[r].astype(np.int8), [0]]))
            for c0, c1 in zip(np.flatnonzero(edges == 1), np.flatnonzero(edges == -1)):
                x0, y = plan.cell_center_xy((r, int(c0)))
                length = (c1 - c0) * s
                bodies.append(
                    self.add_box(
                        (length / 2, s / 2, h / 2),
                        (x0 - s / 2 + length / 2, y, h / 2),
                        rgba=WALL_RGBA,
                    )
                )
        t = cfg.outer_wall_thickness_m
        width, height = cols * s, rows * s
        for half, pos in (
            ((width / 2 + t, t / 2, h / 2), (width / 2, -t / 2, h / 2)),
            ((width / 2 + t, t / 2, h / 2), (width / 2, height + t / 2, h / 2)),
            ((t / 2, height / 2 + t, h / 2), (-t / 2, height / 2, h / 2)),
            ((t / 2, height / 2 + t, h / 2), (width + t / 2, height / 2, h / 2)),
        ):
            bodies.append(self.add_box(half, pos, rgba=WALL_RGBA))
        return bodies

    def door_axis_is_y(self, cell: Cell) -> bool:
        """Whether one passes through the door cell along y (north-south)."""
        plan = self.floorplan
        rows, _ = plan.shape
        r, c = cell
        north = r > 0 and bool(plan.passable[r - 1, c])
        south = r < rows - 1 and bool(plan.passable[r + 1, c])
        return north or south

    def door_leaf_pose(self, cell: Cell, is_open: bool) -> tuple[list[float], list[float]]:
        """Position and orientation of the leaf of the door at ``cell``, shut or folded open."""
        s, t = self.floorplan.cell_size_m, self.config.door_thickness_m
        x, y = self.floorplan.cell_center_xy(cell)
        h = self.config.wall_height_m * 0.9
        along_y = self.door_axis_is_y(cell)
        if not is_open:  # across the passage
            yaw = 0.0 if along_y else np.pi / 2
            pos = [x, y, h / 2]
        else:  # folded along a side, parallel to the passage
            yaw = np.pi / 2 if along_y else 0.0
            off = s / 2 - t / 2 - 0.01
            pos = [x - off, y, h / 2] if along_y else [x, y + off, h / 2]
        return pos, list(p.getQuaternionFromEuler([0, 0, yaw]))

    def _build_door(self, cell: Cell, is_open: bool) -> int:
        s, t = self.floorplan.cell_size_m, self.config.door_thickness_m
        h = self.config.wall_height_m * 0.9
        pos, quat = self.door_leaf_pose(cell, is_open)
        body = self.add_box((s / 2 - 0.01, t / 2, h / 2), (0, 0, 0), rgba=DOOR_RGBA)
        self.client.resetBasePositionAndOrientation(body, pos, quat)
        return body

    def set_door(self, cell: Cell, is_open: bool) -> None:
        """Open or shut the door at ``cell`` (someone else does it; the robot only finds out)."""
        pos, quat = self.door_leaf_pose(cell, is_open)
        self.client.resetBasePositionAndOrientation(self.door_body[cell], pos, quat)
        self.door_open[cell] = is_open

    def place_object(self, obj: PlacedObject, *, variant: int | None = None) -> int:
        """Load ``obj``'s model, fixed, at its cell quadrant; returns its body id."""
        x, y = self.floorplan.cell_center_xy(obj.cell)
        dx, dy = obj.offset_xy(self.floorplan.cell_size_m)
        v = variant_of(obj.name) if variant is None else variant
        body = self.load_object(obj.name, obj.cls, v, (x + dx, y + dy), object_yaw(obj.name))
        self.object_body[obj.name] = body
        self.body_object[body] = obj
        return body

    def load_object(
        self, name: str, cls: str, variant: int, xy: tuple[float, float], yaw: float
    ) -> int:
        """Load a fixed model of ``cls`` variant ``variant`` wearing ``name``'s label (the one
        path by which missions and the studio put objects down); returns its body id."""
        body = int(
            self.client.loadURDF(
                str(object_urdf_path(cls, variant)),
                basePosition=[xy[0], xy[1], 0.0],
                baseOrientation=p.getQuaternionFromEuler([0, 0, yaw]),
                useFixedBase=True,
            )
        )
        self.labels.apply(body, name, cls, variant)
        return body

    # -- running -------------------------------------------------------------------------
    def step(self, n: int = 1) -> None:
        # the client's stepSimulation, bound once: BulletClient makes a new partial on every
        # attribute access, and a mission steps tens of thousands of times
        step = self._step_simulation
        for _ in range(n):
            step()
        self.sim_time_s += n * self.config.time_step_s

    def ray_test(
        self, start: Iterable[float], end: Iterable[float]
    ) -> tuple[int, np.ndarray] | None:
        """The first body on the segment and the hit point, or ``None``."""
        hit = self.client.rayTest(list(start), list(end))[0]
        if hit[0] < 0:
            return None
        return int(hit[0]), np.asarray(hit[3], dtype=np.float64)

    def close(self) -> None:
        if self.client is not None:
            try:
                self.client.disconnect()
            except p.error:
                pass
            self.client = None
        if self._gui_stdout is not None:
            self._gui_stdout.restore()
