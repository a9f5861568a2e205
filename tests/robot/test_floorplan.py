"""FloorPlan.parse: a character grid and its room letters in, a plan or a keyed error out."""

from __future__ import annotations

import pickle
import re

import pytest

from asppomdp.errors import FloorPlanError
from robot.floorplan import FloorPlan

GRID = """
  .......
  .##+##.
  .#aa#b+
  .#aa#b#
  .######
"""
ROOMS = {"a": "lab", "b": "office"}


def test_parse_matches_the_rows_built_directly():
    """Blank lines and the spaces around rows are dropped; the legend keeps its order."""
    plan = FloorPlan.parse(GRID, 0.5, ROOMS)
    rows = tuple(r.strip() for r in GRID.strip().splitlines())
    assert plan == FloorPlan(rows, 0.5, ROOMS)
    assert plan.rooms == ("lab", "office")
    assert {d.room for d in plan.doors} == {"lab", "office"}


@pytest.mark.parametrize(
    ("grid", "rooms", "key", "says"),
    [
        ("\n \n", ROOMS, "grid", "the grid is empty"),
        (GRID.replace(".......", "..", 1), ROOMS, "grid", "row 1 has 7 cells, row 0 has 2"),
        (GRID.replace("aa#b+", "ax#b+", 1), ROOMS, "grid", "cell (2, 3) has 'x'"),
        (GRID, {**ROOMS, "ab": "attic"}, "rooms.ab", "room keys are single letters"),
        (GRID, {**ROOMS, "#": "attic"}, "rooms.#", "room keys are single letters"),
        (GRID, {"a": "lab", "b": "lab"}, "rooms.b", "room name 'lab' used twice"),
        (GRID, {**ROOMS, "z": "attic"}, "rooms.z", "room letter has no cell in map.grid"),
        (GRID.replace(".#aa#b#", ".#aa+b#", 1), ROOMS, "grid", "door at (3, 4) must border"),
        (GRID.replace("  .......", "  ...+...", 1), ROOMS, "grid", "door at (0, 3) must border"),
    ],
)
def test_bad_grids_name_their_key(grid, rooms, key, says):
    """Each malformed plan raises FloorPlanError naming ``grid`` or ``rooms.<letter>``."""
    with pytest.raises(FloorPlanError) as info:
        FloorPlan.parse(grid, 1.0, rooms)
    assert info.value.key == key
    assert says in info.value.detail
    assert str(info.value) == f"{key}: {info.value.detail}"


def test_room_names_follow_the_given_rule():
    """With ``room_name``, a name that does not match it is refused, quoting the rule."""
    rule = re.compile(r"^[a-z][a-z0-9_]*$")
    FloorPlan.parse(GRID, 1.0, ROOMS, room_name=rule)
    with pytest.raises(FloorPlanError, match=r"room name 'Lab' is not a valid name \(\[a-z\]"):
        FloorPlan.parse(GRID, 1.0, {**ROOMS, "a": "Lab"}, room_name=rule)


def test_error_survives_a_process_boundary():
    """A FloorPlanError pickles with its key and detail (worker pools re-raise it)."""
    err = pickle.loads(pickle.dumps(FloorPlanError("rooms.a", "bad")))
    assert (err.key, err.detail, str(err)) == ("rooms.a", "bad", "rooms.a: bad")
