"""Generated floor plans: the rooms asked for, one door each, every room reachable."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from asppomdp.grid import distance_field
from robot.floorplan import FloorPlan
from robot.scenario.floors import (
    MAX_ROOMS,
    MIN_ROOM_CELLS,
    MIN_SIDE,
    FloorLayout,
    generate_layout,
    max_rooms,
    split_sizes,
)


def _plan(layout: FloorLayout) -> FloorPlan:
    return FloorPlan(layout.rows, 1.0, layout.legend)


def check_layout(layout: FloorLayout, n_rooms: int, shape: tuple[int, int]) -> None:
    """Shape, rooms, doors, room sizes and reachability of one generated plan."""
    plan = _plan(layout)
    assert plan.shape == shape
    assert len(plan.rooms) == n_rooms
    assert set("".join(layout.rows)) <= set(".#+") | set(layout.legend)
    # the edge is hallway all round, so the hallway is one piece
    assert set(layout.rows[0] + layout.rows[-1]) == {"."}
    assert {row[0] for row in layout.rows} | {row[-1] for row in layout.rows} == {"."}
    assert plan.passable[layout.start] and plan.room_of(layout.start) is None
    assert plan.chars[layout.start] == "."
    reach = distance_field(plan.passable, layout.start)
    assert np.isfinite(reach[plan.passable]).all(), "a passable cell cannot be reached"
    for room in plan.rooms:
        doors = plan.doors_of(room)
        assert len(doors) == 1, room
        cells = np.array(plan.cells_of(room))
        r0, c0 = cells.min(axis=0)
        r1, c1 = cells.max(axis=0)
        # a solid rectangle of at least MIN_ROOM_CELLS a side
        assert len(cells) == (r1 - r0 + 1) * (c1 - c0 + 1)
        assert min(r1 - r0, c1 - c0) + 1 >= MIN_ROOM_CELLS
        # the door opens onto the hallway on its other side
        (dr, dc) = doors[0].cell
        outside = [
            plan.chars[dr + a, dc + b]
            for a, b in ((-1, 0), (1, 0), (0, -1), (0, 1))
            if plan.room_of((dr + a, dc + b)) is None and plan.chars[dr + a, dc + b] != "#"
        ]
        assert outside == ["."], (room, doors[0].cell)


@pytest.mark.parametrize(
    "n_rooms, shape",
    [(1, (7, 7)), (4, (15, 15)), (8, (25, 25)), (20, (41, 56)), (30, (60, 60)), (52, (60, 60))],
)
def test_layouts_hold_their_rooms_and_connect(n_rooms, shape):
    """Each size of the scale benchmark (and the extremes) gives a valid, connected plan."""
    for seed in range(3):
        check_layout(generate_layout(n_rooms, shape, np.random.default_rng(seed)), n_rooms, shape)


@settings(max_examples=40, deadline=None)
@given(
    rows=st.integers(MIN_SIDE, 45),
    cols=st.integers(MIN_SIDE, 45),
    pick=st.floats(0, 1),
    seed=st.integers(0, 2**32 - 1),
)
def test_any_fitting_request_gives_a_valid_plan(rows, cols, pick, seed):
    """Any room count up to max_rooms of any size gives a plan that passes every check."""
    most = max_rooms((rows, cols))
    assert most >= 1
    n = 1 + int(pick * (most - 1))
    check_layout(generate_layout(n, (rows, cols), np.random.default_rng(seed)), n, (rows, cols))


@pytest.mark.parametrize("shape", [(7, 7), (15, 15), (12, 30), (41, 56)])
def test_max_rooms_is_the_limit(shape):
    """max_rooms(shape) rooms fit; one more does not."""
    most = max_rooms(shape)
    generate_layout(most, shape, np.random.default_rng(0))
    if most < MAX_ROOMS:
        with pytest.raises(ValueError, match="do not fit"):
            generate_layout(most + 1, shape, np.random.default_rng(0))


def test_same_seed_same_plan_other_seed_differs():
    """One seed gives one plan; another seed gives another."""
    a = generate_layout(8, (25, 25), np.random.default_rng(4))
    b = generate_layout(8, (25, 25), np.random.default_rng(4))
    c = generate_layout(8, (25, 25), np.random.default_rng(5))
    assert a == b
    assert a.rows != c.rows


@settings(max_examples=50, deadline=None)
@given(
    minimums=st.lists(st.integers(1, 12), min_size=1, max_size=8),
    slack=st.integers(0, 60),
    seed=st.integers(0, 1000),
)
def test_split_sizes_respects_minimums_and_total(minimums, slack, seed):
    """Sizes sum to the total and none is below its minimum."""
    total = sum(minimums) + slack
    sizes = split_sizes(total, minimums, np.random.default_rng(seed))
    assert sum(sizes) == total
    assert all(s >= m for s, m in zip(sizes, minimums))
