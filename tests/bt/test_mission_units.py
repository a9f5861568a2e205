"""Mission steps in isolation: accessibility changes, merging on revision, what the KB learns."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from bt.runner import RunOptions, build_run, run_mission
from pomdp.human import HumanRates, SimulatedHuman
from robot.scenario.load import load_scenario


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
    n = m.search.grid.n_states
    m._set_inaccessible(frozenset({"lab"}))
    assert m.search.grid.n_states == n - 25
    assert m.search.belief.sum() == pytest.approx(1.0)
    m.merge_prior()  # the prior merged while the lab was closed gave it nothing
    m._set_inaccessible(frozenset())
    lab = m.search.grid.room_names.index("lab")
    assert m.search.grid.room_probs(m.search.belief)[lab] > 0
    m.merge_prior()  # dividing out the old factor must not wipe the reopened room
    assert m.search.grid.room_probs(m.search.belief)[lab] > 0.01
    assert m.search.belief.sum() == pytest.approx(1.0)


def test_remerge_does_not_count_the_prior_twice(mission):
    """Merging the same prior again after a (no-op) revision leaves the belief unchanged."""
    m = mission
    before = m.search.belief.copy()
    m.merge_prior()
    np.testing.assert_allclose(m.search.belief, before, atol=1e-12)


@pytest.mark.parametrize("merge", ["bayesian", "none", "trust", "dirichlet"])
def test_no_strategy_loses_or_recounts_evidence_at_a_revision(merge):
    """After some searching, a revision recombines the evidence-only belief with the prior:
    revising once or three times with the same KB gives the same belief (a mixing baseline
    re-mixed into its own belief would drift toward the prior each time), and the room that
    was searched in vain keeps what it lost (the evidence belief's share, combined)."""
    run = build_run(load_scenario("office"), RunOptions(sim="grid", seed=7, merge=merge))
    m = run.mission
    while m.steps < 3:  # some search steps: looks, their observations
        run.tree.tick()
    assert not np.allclose(m.search.evidence, m.search.grid.uniform_belief())
    m.merge_prior()
    once = m.search.belief.copy()
    m.merge_prior()
    m.merge_prior()
    np.testing.assert_allclose(m.search.belief, once, atol=1e-12)
    expected = m.search.merger.combine(
        m.search.evidence, m.search.room_prior(m.prior.dirichlet), m.prior.alpha0
    )
    np.testing.assert_allclose(once, expected, atol=1e-12)
    if merge == "none":
        np.testing.assert_allclose(once, m.search.evidence, atol=1e-12)
    m.kb.close()


def test_found_target_is_told_to_the_kb():
    """A mission that finds its target leaves the target's room in the KB."""
    run = build_run(load_scenario("office"), RunOptions(sim="grid"))
    doc = run_mission(run)
    assert doc["outcome"] == "found"
    room = run.world.object(doc["target"]).room
    assert run.mission.kb.known_locations().get(doc["target"]) == room


def _asking_mission(reask_tv):
    """A mission whose human is always near and always right, asked whenever H > 0."""
    run = build_run(load_scenario("office"), RunOptions(sim="grid", seed=4))
    m = run.mission
    m.config = replace(m.config, entropy_threshold=0.0, human_presence_prob=1.0, reask_tv=reask_tv)
    m.asking.human = SimulatedHuman(HumanRates(1.0, 0.0, 0.0), m.streams.human, m.plan.rooms)
    m.query_kb()
    m.generate_prior()
    m.merge_prior()
    return m


def _refresh(m):
    if m.kb_dirty:
        m.query_kb()
        m.generate_prior()
        m.merge_prior()


def _move_belief_out_of(m, room):
    """What searching ``room`` in vain does to the belief: its cells lose their mass."""
    k = m.search.grid.room_names.index(room)
    b = m.search.belief.copy()
    b[m.search.grid.state_room == k] *= 0.05
    m.search.belief = b / b.sum()


def test_a_human_with_the_same_answer_is_not_asked_again_until_the_belief_moves():
    """Asked once, the human is not asked again while the room belief stays where the answer
    left it; once searching the answered room in vain has moved it, the human is asked again,
    and the same answer again tells the KB nothing new and leaves the belief as it was."""
    m = _asking_mission(reask_tv=0.3)
    room = m.world.object(m.target.name).room
    assert m.need_human(m.look_for_human())
    revisions = m.kb.revisions
    q, a = m.ask_human()
    assert q.kind == "where" and a.room == room
    _refresh(m)
    assert m.kb.revisions == revisions + 1  # the first answer is a revision
    assert m.asking.belief_moved(m.search.room_belief()) == pytest.approx(0.0)
    for _ in range(5):  # nothing has changed: no question, however high the entropy
        assert not m.need_human(m.look_for_human())
        assert "answered" in m.asking.reason
    _move_belief_out_of(m, room)
    assert m.asking.belief_moved(m.search.room_belief()) > 0.3
    assert m.need_human(m.look_for_human())
    before = m.search.belief.copy()
    q, a = m.ask_human()
    assert a.room == room
    assert m.events[-1]["repeat"] is True
    assert not m.kb_dirty  # a source already heard: no fact, no re-merge
    _refresh(m)
    assert m.kb.revisions == revisions + 1
    np.testing.assert_array_equal(m.search.belief, before)
    assert not m.need_human(m.look_for_human())  # and the clock starts again from this belief
    assert m.human_queries == 2


def test_without_the_reask_rule_the_entropy_trigger_alone_decides():
    """``reask_tv=None`` is the paper's rule: a high entropy asks every time."""
    m = _asking_mission(reask_tv=None)
    m.ask_human()
    _refresh(m)
    assert all(m.need_human(m.look_for_human()) for _ in range(5))
