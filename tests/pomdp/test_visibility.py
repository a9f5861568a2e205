"""Tests of viewpoints, viewed sets (field of view, range, wall occlusion) and travel distances."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from asppomdp.grid import distance_field
from pomdp.visibility import ActionSet
from tests.pomdp.worlds import PARAMETRIC, grid_from_map, office

SENSING = PARAMETRIC


def _actions(grid, fov=60.0):
    cam = SENSING.camera.__class__(fov, SENSING.camera.range_m, 320, 240)
    return ActionSet(grid, cam, SENSING.vs)


def test_walls_occlude():
    """From the left room a wall hides the right room even within range and field of view."""
    g = grid_from_map(("aa#bb", "aa#bb", "aa#bb"), {"a": "left", "b": "right"})
    acts = _actions(g, fov=360.0)
    right = g.state_room == 1
    for k in range(acts.n_actions):
        vp = tuple(acts.viewpoints[k])
        view = acts.view_mask(k)
        if g.room_index[vp] == 0:
            assert not np.any(view & right)
    assert acts.n_actions > 0


def test_field_of_view_and_range():
    """Every viewed cell lies within half the FoV of the heading and within range."""
    g = office()
    acts = _actions(g)
    half = math.radians(30.0) + 1e-6
    assert np.all(np.abs(acts.bearing_rad) <= half)
    assert np.all(acts.distance_m <= SENSING.camera.range_m + 1e-9)
    sample = range(0, acts.n_actions, 97)
    assert len(sample) >= 10, "the sample of actions checked below is not empty"
    for k in sample:
        a = acts.action(k)
        view = acts.view_mask(k)
        assert view[a.target_state], "the target cell is always in its own view"
        dr = a.target_cell[0] - a.viewpoint_cell[0]
        dc = a.target_cell[1] - a.viewpoint_cell[1]
        assert math.atan2(-dr, dc) == pytest.approx(a.heading_rad)
        assert 1.0 <= math.hypot(dr, dc) <= 2.5


def test_p_detect_map_zero_outside_view():
    """The detection map is zero off Λ(a) and at least ε inside it."""
    g = office()
    acts = _actions(g)
    m = acts.p_detect_map(5)
    inside = g.to_map(acts.view_mask(5)) > 0
    assert np.all(m[~inside] == 0.0)
    assert np.all(m[inside] >= SENSING.vs.false_positive)


def test_travel_matches_shared_distance_field():
    """The sparse Dijkstra gives asppomdp.grid.distance_field's distances."""
    g = office()
    acts = _actions(g)
    for start in [(0, 0), (3, 3), (14, 7)]:
        ref = distance_field(np.asarray(g.passable), start).ravel()[acts.viewpoint_flat]
        np.testing.assert_allclose(acts.travel_cells(start), ref)


def test_viewpoints_avoid_inaccessible_rooms():
    """No viewpoint stands in an inaccessible room and no target lies in one."""
    g = office(inaccessible=("lab", "kitchen"))
    acts = _actions(g)
    vp_rooms = g.room_index[acts.viewpoints[:, 0], acts.viewpoints[:, 1]]
    assert not np.isin(vp_rooms, [0, 2]).any()
    assert not np.isin(g.state_room[acts.target_states], [0, 2]).any()


def test_regions_partition_the_view():
    """Region indices cover exactly Λ(a) and lie in range."""
    g = office()
    acts = _actions(g)
    reg = acts.region_of_states(40, (3, 3))
    assert np.array_equal(reg >= 0, acts.view_mask(40))
    assert reg.max() < 9


def test_regions_of_an_action_are_the_same_each_time_it_is_asked():
    """An action's regions are projected once: later calls give equal, independent arrays
    (a caller writing into one changes no other), for each camera and region grid."""
    g = office()
    acts, fresh = _actions(g), _actions(g)
    for k in (3, 40, 41):
        for regions, camera in (((3, 3), None), ((2, 4), SENSING.camera), ((3, 3), SENSING.camera)):
            first = acts.region_of_states(k, regions, camera)
            first[:] = 7
            again = acts.region_of_states(k, regions, camera)
            np.testing.assert_array_equal(again, fresh.region_of_states(k, regions, camera))
            assert again.max() < regions[0] * regions[1]
    # a different camera is a different projection, not the remembered one
    tilted = dataclasses.replace(SENSING.camera, pitch_deg=SENSING.camera.pitch_deg + 20.0)
    k = next(k for k in range(acts.n_actions) if not np.array_equal(
        fresh.region_of_states(k, (3, 3), tilted), acts.region_of_states(k, (3, 3), SENSING.camera)
    ))  # fmt: skip
    np.testing.assert_array_equal(
        acts.region_of_states(k, (3, 3), tilted), _actions(g).region_of_states(k, (3, 3), tilted)
    )


def test_viewed_sets_match_a_brute_force_ray_trace():
    """Λ(a) is every state cell within range and field of view whose ray, sampled every
    tenth of a cell from the viewpoint's centre, crosses no opaque cell: traced here one ray at
    a time against the action set's deduplicated, vectorised rays."""
    g = grid_from_map(
        ("aaaa#bbbb", "a#aa.bb#b", "aaa...bbb", "aa#a#bbbb", "aaaa#bbbb"),
        {"a": "left", "b": "right"},
    )
    acts = _actions(g, fov=90.0)
    range_cells = SENSING.camera.range_m / g.cell_size_m
    n = max(2, math.ceil(range_cells / 0.1))
    opaque = np.asarray(g.opaque)
    for k in range(0, acts.n_actions, 7):
        vr, vc = (int(x) for x in acts.viewpoints[k])
        expect = set()
        for s in range(g.n_states):
            tr, tc = g.cell_of_state(s)
            dr, dc = tr - vr, tc - vc
            dist = math.hypot(dr, dc)
            if dist == 0 or dist > range_cells + 1e-9:
                continue
            bearing = (math.atan2(-dr, dc) - acts.headings[k] + math.pi) % (2 * math.pi) - math.pi
            if abs(bearing) > acts.half_fov_rad:
                continue
            cells = {
                (vr + math.floor(0.5 + t / n * dr), vc + math.floor(0.5 + t / n * dc))
                for t in range(1, n)
            } - {(tr, tc)}
            if not any(opaque[c] for c in cells):
                expect.add(s)
        assert set(acts.view_states(k).tolist()) == expect, k
