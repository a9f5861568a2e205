"""Small test worlds for the pomdp tests, built from character maps without ``robot/``."""

from __future__ import annotations

import numpy as np

from pomdp.grid_model import SearchGrid
from pomdp.sensing import parse_sensing_model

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


# The parametric sensing model of the schema (the packaged default may be replaced by
# calibration output at any time, so tests that depend on values use this one).
PARAMETRIC_DOC = {
    "version": 1,
    "source": "parametric-default",
    "camera": {"horizontal_fov_deg": 60.0, "range_m": 4.0, "width_px": 320, "height_px": 240},
    "vs": {"p_max": 0.9, "mu_m": 1.5, "sigma_m": 1.5, "sigma_bearing_deg": 25.0,
           "false_positive": 0.05},
    "sp": {
        "regions": [3, 3],
        "operators": {
            "colour": {"tpr": 0.85, "fpr": 0.10, "cost_units": 0.05},
            "shape": {"tpr": 0.75, "fpr": 0.08, "cost_units": 0.10},
            "features": {"tpr": 0.90, "fpr": 0.05, "cost_units": 0.20},
        },
    },
    "samples": [],
}  # fmt: skip
PARAMETRIC = parse_sensing_model(PARAMETRIC_DOC, "<tests: parametric>")
