"""Tests of the search grid: states, conversions and room aggregation."""

from __future__ import annotations

import numpy as np
import pytest

from pomdp.grid_model import SearchGrid
from tests.pomdp.worlds import office


def test_states_are_cells_of_accessible_rooms_only():
    """An inaccessible room contributes no states; hallway and walls never do."""
    g = office(inaccessible=("office",))
    assert g.n_states == 75
    rooms = {g.room_of_state(i) for i in range(g.n_states)}
    assert rooms == {"lab", "kitchen", "conference"}
    assert np.all(g.room_index[g.state_mask] >= 0)


def test_map_round_trip_and_room_probs():
    """to_map/from_map invert each other and room_probs sums the cells of each room."""
    g = office()
    b = np.random.default_rng(0).dirichlet(np.ones(g.n_states))
    m = g.to_map(b)
    assert m.shape == (15, 15)
    assert m[0, 0] == 0.0
    np.testing.assert_allclose(g.from_map(m), b)
    rp = g.room_probs(b)
    for k in range(4):
        np.testing.assert_allclose(rp[k], m[g.room_index == k].sum())
    assert g.state_index(g.cell_of_state(17)) == 17


def test_from_arrays_validates_and_names_inaccessible_rooms():
    """Shape mismatches and unknown rooms are refused; keys differ when accessibility differs."""
    ri = np.zeros((2, 2), dtype=int)
    with pytest.raises(ValueError):
        SearchGrid.from_arrays(ri, np.zeros((3, 2), bool), np.ones((2, 2), bool), 1.0, ["a"])
    with pytest.raises(ValueError):
        SearchGrid.from_arrays(ri, np.zeros((2, 2), bool), np.ones((2, 2), bool), 1.0, ["a"],
                               inaccessible=["b"])  # fmt: skip
    g = office()
    assert g.key != g.with_accessible((True, False, True, True)).key
    assert g.with_accessible((True, False, True, True)).n_states == 75
