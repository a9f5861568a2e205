"""The robot interface that both backends (``bullet`` and ``grid``) implement.

The behaviour tree drives a backend through these calls only, so one tree serves both. Long
actions are split into steps: :meth:`Navigation.step` advances a bounded amount of (simulated)
time and returns at once, so a behaviour can return RUNNING between ticks.

Navigation plans on the floor plan with every door assumed open except those of rooms in
``avoid_rooms`` (what the robot believes); a door that turns out to be closed is discovered on
the way and reported as ``blocked`` with its room, never a hang.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal, Protocol

import numpy as np
import numpy.typing as npt

from asppomdp.grid import Cell
from robot.floorplan import FloorPlan

NavState = Literal["running", "arrived", "blocked", "stuck", "unreachable"]


@dataclass(frozen=True)
class Pose2D:
    """Planar pose in the ``map`` frame: metres and radians (REP 103)."""

    x: float
    y: float
    yaw: float


@dataclass(frozen=True)
class NavStatus:
    """Where a navigation stands after one step.

    ``state``: ``running`` (call ``step`` again), ``arrived``, ``blocked`` (a closed door;
    ``blocked_room`` names the room behind it), ``stuck`` (no progress even after replanning),
    ``unreachable`` (no path on the believed map). ``path_length_m`` is the distance driven so
    far by this navigation.
    """

    state: NavState
    cell: Cell
    path_length_m: float
    blocked_room: str | None = None
    message: str = ""


@dataclass(frozen=True)
class OperatorResult:
    """Outcome of one vision operator on one image region: a detection and its score in [0, 1]."""

    detected: bool
    score: float


@dataclass(frozen=True)
class SeenObject:
    """A non-target object recognised in a scene, for KB revision (confidence in [0, 1])."""

    name: str
    cls: str
    cell: Cell
    confidence: float


class Navigation(Protocol):
    def step(self) -> NavStatus: ...

    def cancel(self) -> None: ...


class Scene(Protocol):
    """One camera view, split into ``regions_shape`` (rows, cols) image regions."""

    @property
    def regions_shape(self) -> tuple[int, int]: ...

    def region_of_cells(self, cells: npt.NDArray[np.int64]) -> npt.NDArray[np.int64]:
        """Region index (row-major) of each ``(row, col)`` cell in the image, or -1 if unseen."""
        ...

    def apply(
        self, operator: str, region: int, target_class: str, target_name: str | None = None
    ) -> OperatorResult:
        """Run ``operator`` on ``region`` looking for ``target_class``. ``target_name`` names
        the target instance, for backends whose instance-level operators can tell instances
        apart; ``None`` (and every backend so far) looks for the class."""
        ...

    def seen_objects(self) -> list[SeenObject]: ...


class Backend(Protocol):
    floorplan: FloorPlan

    def robot_cell(self) -> Cell: ...

    def robot_pose(self) -> Pose2D: ...

    def navigate(self, goal: Cell, avoid_rooms: frozenset[str] = frozenset()) -> Navigation: ...

    def observe(self, look_at: Cell) -> Scene:
        """Turn to face ``look_at`` (under physics on bullet) and capture a scene."""
        ...

    def is_room_open(self, room: str) -> bool:
        """The simulator's truth, for a simulated human who is asked "is ``room``
        accessible?": whether every door of ``room`` is open in the world now. The robot's own
        belief comes from navigation and the KB, never from here."""
        ...

    def object_room(self, name: str) -> str | None:
        """The simulator's truth, for a simulated human who is asked "where is ``name``?": the
        room it is in, None if it is not in the world (an absent target). The robot's belief
        never reads it."""
        ...

    def set_door(self, room: str, is_open: bool) -> None:
        """The simulator's act, for a simulated human who is asked to open ``room``'s door (and
        for tests): open or shut every door of ``room`` in the world. The robot learns of it
        only from the human's answer and from driving."""
        ...

    def close(self) -> None: ...
