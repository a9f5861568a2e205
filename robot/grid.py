"""The fast grid backend: the same robot interface as PyBullet, without rendering.

Motion follows A* paths one cell a step (time comes from path length). Sensing samples the
calibrated models: whoever builds the backend passes a :class:`GridSensing` (the behaviour-tree
layer builds it from ``pomdp``'s sensing model, since ``robot`` never imports ``pomdp``).

- A scene's image regions (``rows x cols``, default 3x3) come with the view: the sensing's
  ``view`` function maps each cell in view to the region it projects into, as a camera would
  (bearing splits the columns, distance the rows).
- Operator ``o`` on region ``r`` reports the target with probability
  ``fpr_o + (tpr_o - fpr_o) * v`` when the target stands in a cell of ``r``, where
  ``v = min(1, p(D|cell) / p_max)`` is the cell's visibility under the VS sensing model, and
  with probability ``fpr_o`` otherwise.
- Non-target objects in view are recognised with probability ``p(D|cell)`` and reported with
  that probability as their confidence (for KB revision).
- Doors: paths are planned with every door open except those of ``avoid_rooms``; stepping into a
  door that is closed in the true world ends the navigation ``blocked`` with the door's room.

All randomness comes from the one ``numpy.random.Generator`` passed in.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from asppomdp.grid import Cell, astar
from robot.backend import NavStatus, OperatorResult, Pose2D, SeenObject
from robot.world import World

ViewFn = Callable[
    [Cell, Cell],
    tuple[npt.NDArray[np.bool_], npt.NDArray[np.float64], npt.NDArray[np.int64]],
]


@dataclass(frozen=True)
class GridSensing:
    """What the grid backend samples from.

    ``view(viewpoint, look_at)`` returns ``(in_view, p_detect, region)``: HxW arrays of the
    viewed set Λ, of p(D | target in cell) and of the image region of each cell (-1 outside
    Λ) for a camera at ``viewpoint`` facing ``look_at``.
    ``operators`` maps an operator name to ``(tpr, fpr)``.
    """

    view: ViewFn
    operators: Mapping[str, tuple[float, float]]
    p_max: float
    regions_shape: tuple[int, int] = (3, 3)


class GridNavigation:
    """Drive along an A* path, one cell per :meth:`step`."""

    def __init__(self, backend: GridBackend, goal: Cell, avoid_rooms: frozenset[str]) -> None:
        self._b = backend
        self._goal = goal
        self._driven_m = 0.0
        self._done: NavStatus | None = None
        believed = backend.floorplan.passable.copy()
        for d in backend.floorplan.doors:
            believed[d.cell] = d.room not in avoid_rooms
        path = astar(believed, backend.robot_cell(), goal)
        self._path = path[1:] if path else None
        if path is None:
            self._done = NavStatus("unreachable", backend.robot_cell(), 0.0, message="no path")

    def step(self) -> NavStatus:
        if self._done is not None:
            return self._done
        assert self._path is not None
        here = self._b.robot_cell()
        if not self._path:
            self._done = NavStatus("arrived", here, self._driven_m)
            return self._done
        nxt = self._path[0]
        door = self._b.door_at(nxt)
        if door is not None and not self._b.is_door_open(nxt):
            self._done = NavStatus(
                "blocked", here, self._driven_m, blocked_room=door, message=f"door of {door} closed"
            )
            return self._done
        self._path.pop(0)
        self._driven_m += self._b.move_to(nxt)
        state = "arrived" if not self._path else "running"
        status = NavStatus(state, nxt, self._driven_m)
        if state == "arrived":
            self._done = status
        return status

    def cancel(self) -> None:
        self._done = NavStatus("arrived", self._b.robot_cell(), self._driven_m, message="cancelled")


class GridScene:
    """One sampled view: region projection, operator outcomes, recognised objects."""

    def __init__(self, backend: GridBackend, viewpoint: Cell, look_at: Cell) -> None:
        s = backend.sensing
        self._b = backend
        self._in_view, self._p, self._regions = s.view(viewpoint, look_at)
        self._seen = self._recognise()

    @property
    def regions_shape(self) -> tuple[int, int]:
        return self._b.sensing.regions_shape

    def region_of_cells(self, cells: npt.NDArray[np.int64]) -> npt.NDArray[np.int64]:
        cells = np.asarray(cells, dtype=np.int64).reshape(-1, 2)
        reg = self._regions[cells[:, 0], cells[:, 1]]
        return np.where(self._in_view[cells[:, 0], cells[:, 1]], reg, -1).astype(np.int64)

    def _target_region(self) -> tuple[int, float]:
        t = self._b.target_cell
        if t is None or not self._in_view[t]:
            return -1, 0.0
        v = min(1.0, float(self._p[t]) / max(self._b.sensing.p_max, 1e-9))
        return int(self._regions[t]), v

    def apply(
        self, operator: str, region: int, target_class: str, target_name: str | None = None
    ) -> OperatorResult:
        tpr, fpr = self._b.sensing.operators[operator]
        t_region, v = self._target_region()
        p = fpr + (tpr - fpr) * v if region == t_region else fpr
        detected = bool(self._b.rng.random() < p)
        score = float(np.clip(p if detected else 1.0 - p, 0.0, 1.0))
        return OperatorResult(detected, score)

    def _recognise(self) -> list[SeenObject]:
        out = []
        for o in self._b.world.objects:
            if o.name == self._b.world.target.name or not self._in_view[o.cell]:
                continue
            p = float(self._p[o.cell])
            if self._b.rng.random() < p:
                out.append(SeenObject(o.name, o.cls, o.cell, p))
        return out

    def seen_objects(self) -> list[SeenObject]:
        return list(self._seen)


class GridBackend:
    """The grid world: true door states and object cells, the robot's cell, sampled sensing."""

    def __init__(self, world: World, sensing: GridSensing, rng: np.random.Generator) -> None:
        self.world = world
        self.floorplan = world.floorplan
        self.sensing = sensing
        self.rng = rng
        self._cell = world.robot_start
        self._yaw = 0.0
        self._doors = {d.cell: d for d in world.floorplan.doors}
        self._open = {d.cell: d.is_open for d in world.floorplan.doors}
        t = world.target
        self.target_cell: Cell | None = world.object(t.name).cell if t.present else None

    # -- world queries used by navigation
    def door_at(self, cell: Cell) -> str | None:
        d = self._doors.get(cell)
        return d.room if d else None

    def is_door_open(self, cell: Cell) -> bool:
        return self._open.get(cell, True)

    def is_room_open(self, room: str) -> bool:
        """Whether every door of ``room`` is open in the true world."""
        return all(self._open[c] for c, d in self._doors.items() if d.room == room)

    def set_door(self, room: str, is_open: bool) -> None:
        """Open or close the doors of ``room`` in the true world (fault injection in tests)."""
        for cell, d in self._doors.items():
            if d.room == room:
                self._open[cell] = is_open

    def move_to(self, cell: Cell) -> float:
        """Step to a neighbouring cell; returns the distance driven in metres."""
        dr, dc = cell[0] - self._cell[0], cell[1] - self._cell[1]
        self._yaw = math.atan2(-dr, dc)
        self._cell = cell
        return math.hypot(dr, dc) * self.floorplan.cell_size_m

    # -- the Backend protocol
    def robot_cell(self) -> Cell:
        return self._cell

    def robot_pose(self) -> Pose2D:
        x, y = self.floorplan.cell_center_xy(self._cell)
        return Pose2D(x, y, self._yaw)

    def navigate(self, goal: Cell, avoid_rooms: frozenset[str] = frozenset()) -> GridNavigation:
        return GridNavigation(self, goal, frozenset(avoid_rooms))

    def observe(self, look_at: Cell) -> GridScene:
        vp = self._cell
        if look_at != vp:
            self._yaw = math.atan2(-(look_at[0] - vp[0]), look_at[1] - vp[1])
        return GridScene(self, vp, look_at)

    def close(self) -> None:
        """Nothing to release: the grid backend holds no external resources."""
