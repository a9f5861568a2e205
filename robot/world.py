"""A concrete world drawn from a scenario: where every object is, what the KB knows, targets.

Objects that share a cell stand in its quadrants: ``slot`` 0..3 is the quadrant
(0 north-west, 1 north-east, 2 south-west, 3 south-east); at most four objects a cell.
"""

from __future__ import annotations

import math
import zlib
from dataclasses import dataclass

from asppomdp.grid import Cell
from reasoning.hierarchy import ClassHierarchy
from robot.floorplan import FloorPlan

MODEL_VARIANTS = 3  # models a class comes in (robot.bullet.models)


def model_variant(name: str) -> int:
    """The model variant an object instance uses, a stable function of its name."""
    return zlib.crc32(name.encode()) % MODEL_VARIANTS


def object_yaw(name: str) -> float:
    """A stable yaw for object ``name`` (rad): a multiple of 90°, as PyBullet stands it."""
    return float((zlib.crc32(name.encode()) // 7) % 4) * math.pi / 2


@dataclass(frozen=True)
class PlacedObject:
    name: str
    cls: str
    cell: Cell
    room: str
    slot: int = 0

    def offset_xy(self, cell_size_m: float) -> tuple[float, float]:
        """Offset of this object's quadrant centre from its cell centre in the map frame, m."""
        q = cell_size_m / 4.0
        dx = -q if self.slot in (0, 2) else q
        dy = q if self.slot in (0, 1) else -q
        return (dx, dy)


@dataclass(frozen=True)
class Target:
    """A search target: a placed object, or an absent one of class ``cls`` (``name`` is made up)."""

    name: str
    cls: str
    present: bool


@dataclass(frozen=True)
class World:
    floorplan: FloorPlan
    hierarchy: ClassHierarchy
    objects: tuple[PlacedObject, ...]
    targets: tuple[Target, ...]
    known: frozenset[str]  # names of objects whose room the KB knows at start
    robot_start: Cell
    seed: int
    robot_start_heading_deg: float = 0.0  # counter-clockwise from east (the map's +x)

    def object(self, name: str) -> PlacedObject:
        for o in self.objects:
            if o.name == name:
                return o
        raise KeyError(name)

    def room_of_object(self, name: str) -> str | None:
        """The room ``name`` stands in; None when no object of that name is in the world."""
        for o in self.objects:
            if o.name == name:
                return o.room
        return None

    @property
    def target(self) -> Target:
        return self.targets[0]

    def siblings(self, name: str, cls: str) -> list[PlacedObject]:
        """The objects of class ``cls`` other than ``name`` (a target's same-class siblings)."""
        return [o for o in self.objects if o.cls == cls and o.name != name]
