"""Mission steps in isolation: accessibility changes, merging on revision, what the KB learns."""

from __future__ import annotations

import numpy as np
import pytest

from bt.runner import RunOptions, build_run, run_mission
from robot.scenario import load_scenario


@pytest.fixture
def mission():
    run = build_run(load_scenario("office"), RunOptions(sim="grid"))
    m = run.mission
    m.query_kb()
    m.generate_prior()
    m.merge_prior()
    yield m
    m.kb.close()


def test_inaccessible_room_leaves_the_search_and_can_come_back(mission):
    """Closing the lab drops its cells from the states; reopening gives them mass again."""
    m = mission
    n = m.grid.n_states
    m._set_inaccessible(frozenset({"lab"}))
    assert m.grid.n_states == n - 25
    assert m.belief.sum() == pytest.approx(1.0)
    m.merge_prior()  # the prior merged while the lab was closed gave it nothing
    m._set_inaccessible(frozenset())
    lab = m.grid.room_names.index("lab")
    assert m.grid.room_probs(m.belief)[lab] > 0
    m.merge_prior()  # dividing out the old factor must not wipe the reopened room
    assert m.grid.room_probs(m.belief)[lab] > 0.01
    assert m.belief.sum() == pytest.approx(1.0)


def test_remerge_does_not_count_the_prior_twice(mission):
    """Merging the same prior again after a (no-op) revision leaves the belief unchanged."""
    m = mission
    before = m.belief.copy()
    m.merge_prior()
    np.testing.assert_allclose(m.belief, before, atol=1e-12)


def test_found_target_is_told_to_the_kb():
    """A mission that finds its target leaves the target's room in the KB."""
    run = build_run(load_scenario("office"), RunOptions(sim="grid"))
    doc = run_mission(run)
    assert doc["outcome"] == "found"
    room = run.world.object(doc["target"]).room
    assert run.mission.kb.kb.known_locations().get(doc["target"]) == room
