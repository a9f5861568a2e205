"""The room planner's inputs, from the floor plan, the KB's doors and the belief.

See docs/ARCHITECTURE.md, "Planning over rooms".

:func:`rooms_problem` turns what a mission holds into a :class:`reasoning.rooms.RoomsProblem`:

- doors are named by their cell (``"door r,c"``), their state from the rooms the KB knows
  closed (``closed``) or seen open (``open``), else ``unknown``; a closed door is askable unless
  its room is among ``asked_rooms`` (a human was asked to open it already);
- travel (time units): driving distance in cells, times the time model's ``travel_cost``, from
  the start cell (or a room's centre cell) to the door and on to the centre of the door's room,
  on the plan with every door open (a door's state is the encoding's, not the distances');
- a room's search time: one look (``action_units``) per ``cells_per_look`` of its cells, plus
  the drive between looks, which covers the room about once (its cells times ``travel_cost``
  over the cells a look sees across);
- masses: each target's share of the belief in each room, as given.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping
from functools import cached_property

import numpy as np

from asppomdp.grid import Cell
from pomdp.visibility import TravelGraph
from pomdp.vs_pomdp import TimeModel
from reasoning.rooms import START, DoorState, RoomDoor, RoomsProblem
from robot.floorplan import FloorPlan


def door_name(cell: Cell) -> str:
    return f"door {cell[0]},{cell[1]}"


class FloorRooms:
    """What does not change over a mission: distances between doors and room centres."""

    def __init__(self, plan: FloorPlan) -> None:
        self.plan = plan
        self.graph = TravelGraph(np.asarray(plan.passable | plan.door_mask), cache_size=4096)

    @cached_property
    def centres(self) -> dict[str, Cell]:
        """The cell of each room nearest its centroid."""
        out = {}
        for room in self.plan.rooms:
            cells = np.asarray(self.plan.cells_of(room), dtype=np.float64)
            k = int(np.argmin(((cells - cells.mean(axis=0)) ** 2).sum(axis=1)))
            out[room] = (int(cells[k, 0]), int(cells[k, 1]))
        return out

    @cached_property
    def sizes(self) -> dict[str, int]:
        return {r: len(self.plan.cells_of(r)) for r in self.plan.rooms}

    def cells(self, a: Cell, b: Cell) -> float:
        """Driving distance in cells from ``a`` to ``b``."""
        return float(self.graph.distances_from(a)[b[0] * self.plan.shape[1] + b[1]])

    def search_units(self, room: str, time_model: TimeModel, cells_per_look: float) -> float:
        n = self.sizes[room]
        looks = math.ceil(n / cells_per_look)
        drive = n / math.sqrt(cells_per_look)
        return looks * time_model.action_units + drive * time_model.travel_cost


def rooms_problem(
    floor: FloorRooms,
    start: Cell,
    rooms: Iterable[str],
    mass: Mapping[str, Mapping[str, float]],
    closed_rooms: frozenset[str] = frozenset(),
    open_rooms: frozenset[str] = frozenset(),
    human_near: bool = False,
    asked_rooms: frozenset[str] = frozenset(),
    time_model: TimeModel | None = None,
    cells_per_look: float = 12.0,
    absence_units: float = 0.0,
) -> RoomsProblem:
    """The planner's problem: search ``rooms`` from ``start`` (see the module docstring)."""
    tm = time_model or TimeModel()
    todo = tuple(r for r in floor.plan.rooms if r in set(rooms))
    doors = []
    for d in floor.plan.doors:
        if d.room not in todo:
            continue
        state: DoorState = (
            "closed" if d.room in closed_rooms else "open" if d.room in open_rooms else "unknown"
        )
        doors.append(RoomDoor(door_name(d.cell), d.room, state, d.room not in asked_rooms))
    cell_of = {door_name(d.cell): d for d in floor.plan.doors}
    travel: dict[tuple[str, str], float] = {}
    places = [(START, start)] + [(r, floor.centres[r]) for r in todo]
    for door in doors:
        d = cell_of[door.name]
        inward = floor.cells(d.cell, floor.centres[d.room])
        for place, cell in places:
            if place == door.room:
                continue
            cells = floor.cells(d.cell, cell) + inward
            if math.isfinite(cells):
                travel[(place, door.name)] = cells * tm.travel_cost
    return RoomsProblem(
        rooms=todo,
        search_units={r: floor.search_units(r, tm, cells_per_look) for r in todo},
        doors=tuple(doors),
        travel_units=travel,
        mass={g: {r: p for r, p in by.items() if r in todo} for g, by in mass.items()},
        human_near=human_near,
        question_units=tm.question_units,
        absence_units=absence_units,
    )
