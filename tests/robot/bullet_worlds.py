"""Small worlds for the PyBullet tests: a hallway two cells wide above one room with one door."""

from __future__ import annotations

from asppomdp.grid import Cell
from reasoning.hierarchy import ClassHierarchy
from robot.floorplan import FloorPlan
from robot.world import PlacedObject, Target, World

HIERARCHY = ClassHierarchy.from_mapping({"electronics": ["printer", "laptop", "monitor"]})


def small_plan(door: str = "+") -> FloorPlan:
    rows = (
        ".........",
        ".........",
        f".###{door}###.",
        ".#aaaaa#.",
        ".#aaaaa#.",
        ".#aaaaa#.",
        ".#######.",
        ".........",
    )
    return FloorPlan(rows, 1.0, {"a": "lab"})


def small_world(
    door: str = "+",
    objects: tuple[PlacedObject, ...] = (),
    start: Cell = (0, 1),
    target: str = "ghost",
) -> World:
    return World(
        floorplan=small_plan(door),
        hierarchy=HIERARCHY,
        objects=objects,
        targets=(Target(target, "printer", present=False),),
        known=frozenset(),
        robot_start=start,
        seed=0,
    )
