"""Generated floor plans: walled rooms off hallways, one door each (``asppomdp scenario generate``).

Layout. A hallway runs round the map's edge, and straight hallway lines, each from edge to edge,
split the inside into a grid of blocks (``block_rows`` × ``block_cols``). A block is walled and
holds one or two rows of rooms side by side (neighbouring rooms share a wall), so every room
touches its block's outline; its one door is an outline cell between one of its cells and the
hallway. Every hallway cell therefore reaches every other, and every room is reached through its
door. The whole layout may be transposed (hallway lines running north-south, rooms in columns).

Choice. Every (orientation, block rows, block columns, room rows per block) that holds the rooms
with at least :data:`MIN_ROOM_CELLS` cells a side is a candidate; its cost is the mean
``|ln(width / height)|`` of its rooms at an even split plus the hallway's share of the cells
(square rooms, little corridor). One candidate is drawn uniformly among those within
:data:`COST_TOLERANCE` of the cheapest; then block sizes and room sizes are drawn within
±:data:`SPREAD` of an even split, and each room's door side and position uniformly. Every draw
comes from the one ``numpy.random.Generator`` passed in, in that order, so one seed gives one plan.
"""

from __future__ import annotations

import math
import string
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from asppomdp.grid import Cell
from robot.floorplan import DOOR_OPEN, HALLWAY, WALL

MIN_ROOM_CELLS = 3  # a room's interior is at least 3 x 3 cells
ROOM_LETTERS = string.ascii_lowercase + string.ascii_uppercase  # one letter a room in map.grid
MAX_ROOMS = len(ROOM_LETTERS)
MIN_SIDE = MIN_ROOM_CELLS + 4  # edge hallway (2) + walls (2) + one room
COST_TOLERANCE = 0.05
SPREAD = 0.3

_HALL, _WALL, _DOOR = -1, -2, -3


@dataclass(frozen=True)
class FloorLayout:
    """A generated plan: map rows (DESIGN 3 characters), legend letter -> room name (in reading
    order of the rooms' top-left cells), and a hallway cell for the robot to start on."""

    rows: tuple[str, ...]
    legend: dict[str, str]
    start: Cell


@dataclass(frozen=True)
class _Candidate:
    transposed: bool
    block_rows: int
    block_cols: int
    room_rows: int  # rows of rooms in each block: 1 or 2
    cost: float


def _block_height_min(room_rows: int) -> int:
    return room_rows * MIN_ROOM_CELLS + (room_rows - 1) + 2


def _block_width_min(rooms_in_row: int) -> int:
    return rooms_in_row * (MIN_ROOM_CELLS + 1) + 1


def _candidate(h: int, w: int, n_rooms: int, nr: int, nc: int, rb: int) -> float | None:
    """Cost of ``nr`` × ``nc`` blocks of ``rb`` room rows on an ``h`` × ``w`` map, or ``None``
    if the rooms cannot fit (checked for the row holding the most rooms)."""
    avail_h, avail_w = h - 2 - (nr - 1), w - 2 - (nc - 1)
    n_rows = nr * nc * rb
    if n_rows > n_rooms or avail_h < nr * _block_height_min(rb):
        return None
    most = -(-n_rooms // n_rows)  # rooms of the fullest row
    if avail_w < nc * _block_width_min(most):
        return None
    room_h = (avail_h / nr - 2 - (rb - 1)) / rb
    counts = [n_rooms // n_rows + (1 if i < n_rooms % n_rows else 0) for i in range(n_rows)]
    aspect = sum(k * abs(math.log((avail_w / nc - 2 - (k - 1)) / k / room_h)) for k in counts)
    hall = 2 * (h + w) - 4 + (nr - 1) * (w - 2) + (nc - 1) * (h - 2) - (nr - 1) * (nc - 1)
    return aspect / n_rooms + hall / (h * w)


def candidates(n_rooms: int, shape: tuple[int, int]) -> list[_Candidate]:
    """Every layout that holds ``n_rooms`` rooms on a map of ``shape``, cheapest first."""
    out = []
    for transposed in (False, True):
        h, w = (shape[1], shape[0]) if transposed else shape
        # a block and the hallway line after it take at least (block minimum + 1) cells
        for nr in range(1, (h - 1) // (_block_height_min(1) + 1) + 1):
            for nc in range(1, (w - 1) // (_block_width_min(1) + 1) + 1):
                for rb in (1, 2):
                    cost = _candidate(h, w, n_rooms, nr, nc, rb)
                    if cost is not None:
                        out.append(_Candidate(transposed, nr, nc, rb, cost))
    out.sort(key=lambda c: (c.cost, c.transposed, c.block_rows, c.block_cols, c.room_rows))
    return out


def max_rooms(shape: tuple[int, int]) -> int:
    """The most rooms :func:`generate_layout` can fit on a map of ``shape`` (0 if none)."""
    return max((n for n in range(1, MAX_ROOMS + 1) if candidates(n, shape)), default=0)


def split_sizes(total: int, minimums: list[int], rng: np.random.Generator) -> list[int]:
    """``len(minimums)`` sizes summing to ``total``, each at least its minimum, drawn within
    about ±SPREAD of an even split (largest remainders take the leftover cells)."""
    n = len(minimums)
    slack = total - sum(minimums)
    assert slack >= 0, (total, minimums)
    even = total / n
    want = even * (1 + SPREAD * rng.uniform(-1.0, 1.0, n)) - np.asarray(minimums)
    want = np.clip(want, 0.0, None) + 1e-9
    share = slack * want / want.sum()
    sizes = np.floor(share).astype(int)
    for i in np.argsort(-(share - sizes), kind="stable")[: slack - int(sizes.sum())]:
        sizes[i] += 1
    return [int(m + s) for m, s in zip(minimums, sizes)]


def generate_layout(n_rooms: int, shape: tuple[int, int], rng: np.random.Generator) -> FloorLayout:
    """A random plan of ``n_rooms`` rooms on a map of ``shape`` (rows, cols).

    Raises ``ValueError`` if they cannot fit (callers check :func:`max_rooms` first and name
    their option).
    """
    if not 1 <= n_rooms <= MAX_ROOMS:
        raise ValueError(f"{n_rooms} rooms: between 1 and {MAX_ROOMS}")
    options = candidates(n_rooms, shape)
    if not options:
        raise ValueError(f"{n_rooms} rooms do not fit a {shape[0]}x{shape[1]} map")
    near = [c for c in options if c.cost <= options[0].cost + COST_TOLERANCE]
    choice = near[int(rng.integers(len(near)))]
    h, w = (shape[1], shape[0]) if choice.transposed else shape
    grid, doors = _draw(h, w, n_rooms, choice, rng)
    if choice.transposed:
        grid = grid.T.copy()
        doors = [tuple(tuple((c, r) for r, c in side) for side in sides) for sides in doors]
    return _finish(grid, doors, rng)


# Where a room's door may go: per outline side the room touches, the outline cells along it.
_DoorSides = tuple[tuple[Cell, ...], ...]


def _draw(
    h: int, w: int, n_rooms: int, c: _Candidate, rng: np.random.Generator
) -> tuple[npt.NDArray[np.int64], list[_DoorSides]]:
    nr, nc, rb = c.block_rows, c.block_cols, c.room_rows
    heights = split_sizes(h - 2 - (nr - 1), [_block_height_min(rb)] * nr, rng)
    n_rows = nr * nc * rb
    counts = np.full(n_rows, n_rooms // n_rows)
    extra = rng.choice(n_rows, size=n_rooms % n_rows, replace=False)
    counts[extra] += 1
    per_row = counts.reshape(nr, nc, rb)
    col_mins = [_block_width_min(int(per_row[:, j, :].max())) for j in range(nc)]
    widths = split_sizes(w - 2 - (nc - 1), col_mins, rng)

    grid = np.full((h, w), _HALL, dtype=np.int64)
    doors: list[_DoorSides] = []
    top = 1
    for i in range(nr):
        left = 1
        for j in range(nc):
            b_r0, b_r1 = top, top + heights[i] - 1  # the block's outline rows and cols
            b_c0, b_c1 = left, left + widths[j] - 1
            grid[b_r0 : b_r1 + 1, b_c0 : b_c1 + 1] = _WALL
            if rb == 2:
                row_h = split_sizes(heights[i] - 3, [MIN_ROOM_CELLS] * 2, rng)
            else:
                row_h = [heights[i] - 2]
            r0 = b_r0 + 1
            for t in range(rb):
                k = int(per_row[i, j, t])
                room_w = split_sizes(widths[j] - 2 - (k - 1), [MIN_ROOM_CELLS] * k, rng)
                c0 = b_c0 + 1
                for room_width in room_w:
                    r1, c1 = r0 + row_h[t] - 1, c0 + room_width - 1
                    grid[r0 : r1 + 1, c0 : c1 + 1] = len(doors)
                    sides = []
                    if r0 == b_r0 + 1:
                        sides.append(tuple((b_r0, cc) for cc in range(c0, c1 + 1)))
                    if r1 == b_r1 - 1:
                        sides.append(tuple((b_r1, cc) for cc in range(c0, c1 + 1)))
                    if c0 == b_c0 + 1:
                        sides.append(tuple((rr, b_c0) for rr in range(r0, r1 + 1)))
                    if c1 == b_c1 - 1:
                        sides.append(tuple((rr, b_c1) for rr in range(r0, r1 + 1)))
                    doors.append(tuple(sides))
                    c0 = c1 + 2
                r0 += row_h[t] + 1
            left = b_c1 + 2
        top += heights[i] + 1
    return grid, doors


def _finish(
    grid: npt.NDArray[np.int64], doors: list[_DoorSides], rng: np.random.Generator
) -> FloorLayout:
    """Doors (in drawing order), letters in reading order, the robot's start."""
    for k, sides in enumerate(doors):
        side = sides[int(rng.integers(len(sides)))]
        door = side[int(rng.integers(len(side)))]
        assert grid[door] == _WALL, (k, door)
        grid[door] = _DOOR
    # reading order: a room's first cell in row-major order
    first: dict[int, int] = {}
    for flat, v in enumerate(grid.ravel()):
        if v >= 0 and int(v) not in first:
            first[int(v)] = flat
    order = sorted(first, key=first.__getitem__)
    letter_of = {room: ROOM_LETTERS[i] for i, room in enumerate(order)}
    chars = np.full(grid.shape, WALL, dtype="<U1")
    chars[grid == _HALL] = HALLWAY
    chars[grid == _DOOR] = DOOR_OPEN
    for room, letter in letter_of.items():
        chars[grid == room] = letter
    hall = np.argwhere(grid == _HALL)
    r, c = hall[int(rng.integers(len(hall)))]
    return FloorLayout(
        rows=tuple("".join(row) for row in chars),
        legend={ROOM_LETTERS[i]: f"room{i + 1}" for i in range(len(order))},
        start=(int(r), int(c)),
    )
