"""Tests of the shared grid moves: the array form of :func:`asppomdp.grid.neighbours`."""

from __future__ import annotations

import numpy as np
import pytest

from asppomdp.grid import distance_field, neighbours, shared_distance_field, step_edges


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_step_edges_are_the_neighbours_loop(seed):
    """Same moves, costs and order as looping over the cells and each one's neighbours, on
    random grids with walls at the borders and corners to cut."""
    passable = np.random.default_rng(seed).random((17, 23)) > 0.35
    width = passable.shape[1]
    loop = [
        (r * width + c, nr * width + nc, cost)
        for r, c in np.argwhere(passable)
        for (nr, nc), cost in neighbours(passable, (int(r), int(c)))
    ]
    src, dst, cost = step_edges(passable)
    assert list(zip(src.tolist(), dst.tolist(), cost.tolist())) == loop
    assert src.dtype == dst.dtype == np.int64


def test_step_edges_of_a_closed_grid_are_empty():
    src, dst, cost = step_edges(np.zeros((4, 5), dtype=bool))
    assert src.size == dst.size == cost.size == 0


def test_a_shared_distance_field_is_the_grids_own_and_read_only():
    rng = np.random.default_rng(3)
    grid = rng.random((9, 11)) > 0.25
    grid[0, 0] = True
    shared = shared_distance_field(grid, (0, 0))
    np.testing.assert_array_equal(shared, distance_field(grid, (0, 0)))
    assert shared_distance_field(grid.copy(), (0, 0)) is shared  # keyed by content
    with pytest.raises(ValueError):
        shared[0, 0] = 1.0
    walled = grid.copy()
    walled[:, 1] = False  # a changed grid is a new field, not the cached one
    np.testing.assert_array_equal(
        shared_distance_field(walled, (0, 0)), distance_field(walled, (0, 0))
    )
    assert np.isinf(shared_distance_field(walled, (0, 0))[0, 5])
