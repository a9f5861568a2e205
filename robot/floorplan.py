"""The floor plan: a character grid of hallway, walls, doors and room cells.

Characters (DESIGN 3): ``.`` hallway, ``#`` wall, ``+`` open door, ``=`` closed door, a letter a
room cell (the legend maps letters to room names). Cell ``(row, col)``; row 0 is the top (north)
row. The ``map`` frame follows REP 103: x east, y north, z up, metres; the centre of cell
``(r, c)`` is at ``x = (c + 0.5) * s``, ``y = (rows - r - 0.5) * s`` for cell size ``s``.

The arrays the planners need are exposed read-only and typed:

- ``room_index``: int, ``k`` for a cell of room ``k`` (index into :attr:`FloorPlan.rooms`),
  ``-1`` elsewhere;
- ``walls``: bool, wall cells (``#``);
- ``passable``: bool, cells the robot may drive on with every door as the plan says
  (hallway, room cells, open doors);
- ``opaque``: bool, cells a camera ray cannot pass (walls and closed doors).
"""

from __future__ import annotations

import re
from collections.abc import Mapping
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np
import numpy.typing as npt

from asppomdp.errors import FloorPlanError
from asppomdp.grid import Cell

HALLWAY = "."
WALL = "#"
DOOR_OPEN = "+"
DOOR_CLOSED = "="
_STRUCTURAL = {HALLWAY, WALL, DOOR_OPEN, DOOR_CLOSED}


@dataclass(frozen=True)
class Door:
    """A door cell, the room it opens into, and whether it is open."""

    cell: Cell
    room: str
    is_open: bool


@dataclass(frozen=True)
class FloorPlan:
    """An immutable floor plan. Parse it from text with :meth:`parse` (as
    :func:`robot.scenario.load.load_scenario` does), or build it directly from rows already valid
    (rectangular, known characters, one room per door).
    """

    rows: tuple[str, ...]
    cell_size_m: float
    legend: dict[str, str] = field(hash=False)  # letter -> room name, in declaration order

    @classmethod
    def parse(
        cls,
        grid: str,
        cell_size_m: float,
        rooms: Mapping[str, str],
        room_name: re.Pattern[str] | None = None,
    ) -> FloorPlan:
        """The plan of a character ``grid`` (one row a line; blank lines and the spaces
        around a row are dropped) with ``rooms`` mapping letters to room names, in order.

        Raises :class:`~asppomdp.errors.FloorPlanError` naming ``grid`` or ``rooms.<letter>``:
        a ragged or empty grid, a character neither structural nor a room letter, a room key
        that is not one letter, a room name used twice or not matching ``room_name``, a letter
        with no cell, a door that does not border exactly one room.
        """
        rows = tuple(r.strip() for r in grid.strip("\n").splitlines() if r.strip())
        if not rows:
            raise FloorPlanError("grid", "the grid is empty")
        width = len(rows[0])
        for r, row in enumerate(rows):
            if len(row) != width:
                raise FloorPlanError("grid", f"row {r} has {len(row)} cells, row 0 has {width}")
        legend = _legend(rooms, room_name)
        used = set()
        for r, row in enumerate(rows):
            for c, ch in enumerate(row):
                if ch in _STRUCTURAL:
                    continue
                if ch not in legend:
                    raise FloorPlanError(
                        "grid", f"cell ({r}, {c}) has {ch!r}, not in map.rooms or .#+="
                    )
                used.add(ch)
        for letter in legend:
            if letter not in used:
                raise FloorPlanError(f"rooms.{letter}", "room letter has no cell in map.grid")
        plan = cls(rows, cell_size_m, legend)
        for r, c in zip(*np.nonzero(plan.door_mask)):
            near = {
                plan.room_index[r + dr, c + dc]
                for dr, dc in ((-1, 0), (1, 0), (0, -1), (0, 1))
                if 0 <= r + dr < len(rows) and 0 <= c + dc < width
            } - {-1}
            if len(near) != 1:
                raise FloorPlanError("grid", f"door at ({r}, {c}) must border exactly one room")
        return plan

    @property
    def shape(self) -> tuple[int, int]:
        return (len(self.rows), len(self.rows[0]))

    @property
    def rooms(self) -> tuple[str, ...]:
        """Room names in legend order; index ``k`` matches ``room_index == k``."""
        return tuple(self.legend.values())

    @cached_property
    def chars(self) -> npt.NDArray[np.str_]:
        arr = np.array([list(r) for r in self.rows], dtype="<U1")
        arr.setflags(write=False)
        return arr

    @cached_property
    def room_index(self) -> npt.NDArray[np.int64]:
        idx = np.full(self.shape, -1, dtype=np.int64)
        for k, letter in enumerate(self.legend):
            idx[self.chars == letter] = k
        idx.setflags(write=False)
        return idx

    @cached_property
    def walls(self) -> npt.NDArray[np.bool_]:
        w = self.chars == WALL
        w.setflags(write=False)
        return w

    @cached_property
    def passable(self) -> npt.NDArray[np.bool_]:
        p = (self.chars == HALLWAY) | (self.chars == DOOR_OPEN) | (self.room_index >= 0)
        p.setflags(write=False)
        return p

    @cached_property
    def opaque(self) -> npt.NDArray[np.bool_]:
        o = (self.chars == WALL) | (self.chars == DOOR_CLOSED)
        o.setflags(write=False)
        return o

    @cached_property
    def doors(self) -> tuple[Door, ...]:
        """Every door, with the room its cell borders (validated to be exactly one)."""
        out = []
        rows, cols = self.shape
        for r, c in zip(*np.nonzero((self.chars == DOOR_OPEN) | (self.chars == DOOR_CLOSED))):
            room = None
            for dr, dc in ((-1, 0), (1, 0), (0, -1), (0, 1)):
                nr, nc = r + dr, c + dc
                if 0 <= nr < rows and 0 <= nc < cols and self.room_index[nr, nc] >= 0:
                    room = self.rooms[self.room_index[nr, nc]]
            if room is not None:
                out.append(Door((int(r), int(c)), room, bool(self.chars[r, c] == DOOR_OPEN)))
        return tuple(out)

    @cached_property
    def door_mask(self) -> npt.NDArray[np.bool_]:
        """Door cells, open or closed."""
        m = (self.chars == DOOR_OPEN) | (self.chars == DOOR_CLOSED)
        m.setflags(write=False)
        return m

    def room_of(self, cell: Cell) -> str | None:
        """The room name of ``cell``, or ``None`` for hallway, wall and door cells."""
        k = int(self.room_index[cell])
        return self.rooms[k] if k >= 0 else None

    def cells_of(self, room: str) -> list[Cell]:
        """The cells of ``room`` in row-major order."""
        k = self.rooms.index(room)
        return [(int(r), int(c)) for r, c in zip(*np.nonzero(self.room_index == k))]

    def doors_of(self, room: str) -> tuple[Door, ...]:
        return tuple(d for d in self.doors if d.room == room)

    def passable_with(
        self, closed_rooms: frozenset[str] | set[str] = frozenset()
    ) -> npt.NDArray[np.bool_]:
        """``passable`` with the doors of ``closed_rooms`` shut as well."""
        p = self.passable.copy()
        for d in self.doors:
            if d.room in closed_rooms:
                p[d.cell] = False
        return p

    def with_doors(self, open_by_cell: dict[Cell, bool]) -> FloorPlan:
        """A copy of this plan with the given door cells opened or closed."""
        rows = [list(r) for r in self.rows]
        for (r, c), is_open in open_by_cell.items():
            rows[r][c] = DOOR_OPEN if is_open else DOOR_CLOSED
        return FloorPlan(tuple("".join(r) for r in rows), self.cell_size_m, dict(self.legend))

    def cell_center_xy(self, cell: Cell) -> tuple[float, float]:
        """Centre of ``cell`` in the ``map`` frame, metres (x east, y north)."""
        s = self.cell_size_m
        return ((cell[1] + 0.5) * s, (self.shape[0] - cell[0] - 0.5) * s)

    def cell_centers_xy(self, cells: npt.ArrayLike) -> npt.NDArray[np.float64]:
        """Centres of ``(row, col)`` cells in the ``map`` frame, ``(n, 2)`` metres (vectorized
        :meth:`cell_center_xy`)."""
        c = np.asarray(cells, dtype=np.float64).reshape(-1, 2)
        s = self.cell_size_m
        return np.stack([(c[:, 1] + 0.5) * s, (self.shape[0] - c[:, 0] - 0.5) * s], axis=1)

    def xy_to_cell(self, x: float, y: float) -> Cell:
        """The cell holding point ``(x, y)`` of the ``map`` frame (clipped to the grid)."""
        s = self.cell_size_m
        r = int(np.clip(self.shape[0] - 1 - np.floor(y / s), 0, self.shape[0] - 1))
        c = int(np.clip(np.floor(x / s), 0, self.shape[1] - 1))
        return (r, c)


def _legend(rooms: Mapping[str, str], room_name: re.Pattern[str] | None) -> dict[str, str]:
    """``rooms`` checked: single-letter keys that are not structural, names unique and, with
    ``room_name``, matching it."""
    legend: dict[str, str] = {}
    for letter, name in rooms.items():
        key = f"rooms.{letter}"
        if len(letter) != 1 or not letter.isalpha() or letter in _STRUCTURAL:
            raise FloorPlanError(key, "room keys are single letters")
        if room_name is not None and not room_name.match(name):
            rule = room_name.pattern.removeprefix("^").removesuffix("$")
            raise FloorPlanError(key, f"room name {name!r} is not a valid name ({rule})")
        if name in legend.values():
            raise FloorPlanError(key, f"room name {name!r} used twice")
        legend[letter] = name
    return legend


def range_bearing(
    origin_xy: npt.ArrayLike, heading_rad: float, points_xy: npt.ArrayLike
) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:
    """Distance (m) and bearing (deg, counter-clockwise from ``heading_rad``, in [-180, 180))
    of map-frame points seen from ``origin_xy``."""
    d = np.asarray(points_xy, dtype=np.float64).reshape(-1, 2) - np.asarray(origin_xy, float)
    dist = np.hypot(d[:, 0], d[:, 1])
    bearing = np.arctan2(d[:, 1], d[:, 0]) - heading_rad
    bearing = (bearing + np.pi) % (2 * np.pi) - np.pi
    return dist, np.degrees(bearing)
