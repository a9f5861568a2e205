"""Tests of the SP's scene context: expected objects per state, region distance and clutter."""

from __future__ import annotations

import numpy as np
import pytest

from pomdp.scene_context import expected_objects_per_state, scene_context
from pomdp.sp_pomdp import sibling_probability
from tests.pomdp.worlds import office

G = office(inaccessible=("conference",))  # rooms: lab, office, kitchen, conference


def test_placed_objects_stand_in_their_room_spread_over_its_cells():
    """Two siblings placed in the lab: 2/25 a lab cell, nothing elsewhere."""
    same, other = expected_objects_per_state(G, [2.0, 0, 0, 0], [0, 0, 0, 0.0], 0, 0)
    lab = G.state_room == 0
    np.testing.assert_allclose(same[lab], 2 / 25)
    assert same[~lab].sum() == 0 and other.sum() == 0


def test_unplaced_objects_spread_over_accessible_rooms_by_class_prior_or_evenly():
    """Unplaced siblings follow the class prior over accessible rooms (the closed room's
    share dropped); unplaced others spread evenly; each room's share over its cells."""
    prior = np.array([0.5, 0.2, 0.1, 0.2])  # conference is inaccessible: renormalized away
    same, other = expected_objects_per_state(G, np.zeros(4), np.zeros(4), 4, 3, prior)
    rooms_same = np.bincount(G.state_room, same, minlength=4)
    np.testing.assert_allclose(rooms_same, 4 * np.array([0.5, 0.2, 0.1, 0]) / 0.8)
    np.testing.assert_allclose(np.bincount(G.state_room, other, minlength=4), [1, 1, 1, 0])
    assert same.sum() == pytest.approx(4) and other.sum() == pytest.approx(3)
    even, _ = expected_objects_per_state(G, np.zeros(4), np.zeros(4), 3, 0)
    np.testing.assert_allclose(np.bincount(G.state_room, even, minlength=4), [1, 1, 1, 0])


def test_region_distance_is_belief_weighted_and_empty_regions_default():
    """A region's distance is its cells' belief-weighted mean; a region without states is 2 m
    and 0 degrees; the sibling probability is the one of the expected siblings."""
    n = G.n_states
    region = np.full(n, -1, dtype=np.int64)
    region[:2] = 0
    belief = np.zeros(n)
    belief[:2] = [0.75, 0.25]
    dist = np.zeros(n)
    dist[:2] = [1.0, 3.0]
    bearing = np.zeros(n)
    bearing[:2] = [10.0, 30.0]
    same = np.full(n, 0.1)
    ctx, q = scene_context(region, belief, dist, bearing, 2, same, np.zeros(n), np.zeros(n))
    assert ctx.distance_m[0] == pytest.approx(1.5, rel=1e-6)
    assert ctx.distance_m[1] == 2.0
    assert ctx.bearing_deg is not None
    assert ctx.bearing_deg[0] == pytest.approx(15.0, rel=1e-6) and ctx.bearing_deg[1] == 0.0
    np.testing.assert_allclose(q, sibling_probability(same, np.zeros(n)))
    p = ctx.p_state
    assert p.shape == (2, 3) and np.allclose(p.sum(axis=1), 1.0)
    assert p[0, 0] == pytest.approx(1 - (1 - q[0]) ** 2) and p[1, 0] == 0.0
