"""Small test worlds for the pomdp tests, built from character maps without ``robot/``."""

from __future__ import annotations

import numpy as np

from pomdp.grid_model import SearchGrid

OFFICE_MAP = (
    "...............",
    ".####+###+####.",
    ".#aaaaa#bbbbb#.",
    ".#aaaaa#bbbbb#.",
    ".#aaaaa#bbbbb#.",
    ".#aaaaa#bbbbb#.",
    ".#aaaaa#bbbbb#.",
    ".#############.",
    ".#ccccc#ddddd#.",
    ".#ccccc#ddddd#.",
    ".#ccccc#ddddd#.",
    ".#ccccc#ddddd#.",
    ".#ccccc#ddddd#.",
    ".####+###+####.",
    "...............",
)
OFFICE_ROOMS = {"a": "lab", "b": "office", "c": "kitchen", "d": "conference"}


def grid_from_map(
    rows: tuple[str, ...],
    legend: dict[str, str],
    inaccessible: tuple[str, ...] = (),
    cell_size_m: float = 1.0,
) -> SearchGrid:
    """'.' hallway, '#' wall, '+' open door, '=' closed door, letters room cells."""
    chars = np.array([list(r) for r in rows])
    room_index = np.full(chars.shape, -1, dtype=np.int64)
    for k, letter in enumerate(legend):
        room_index[chars == letter] = k
    opaque = (chars == "#") | (chars == "=")
    passable = (chars == ".") | (chars == "+") | (room_index >= 0)
    return SearchGrid.from_arrays(
        room_index, opaque, passable, cell_size_m, legend.values(), inaccessible=inaccessible
    )


def office(inaccessible: tuple[str, ...] = ()) -> SearchGrid:
    return grid_from_map(OFFICE_MAP, OFFICE_ROOMS, inaccessible)


def one_room(n: int = 8) -> SearchGrid:
    """A single walled n x n room with a hallway ring and one door."""
    size = n + 4
    rows = []
    for r in range(size):
        if r in (0, size - 1):
            rows.append("." * size)
        elif r in (1, size - 2):
            line = "." + "#" * (size - 2) + "."
            if r == 1:
                line = line[: size // 2] + "+" + line[size // 2 + 1 :]
            rows.append(line)
        else:
            rows.append(".#" + "a" * n + "#.")
    return grid_from_map(tuple(rows), {"a": "room"})
