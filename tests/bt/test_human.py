"""Asking a human: the trigger with the re-ask rule, and what an answer tells the KB."""

from __future__ import annotations

import numpy as np
import pytest

from bt.human import Asking
from bt.runner import RunOptions, build_run
from pomdp.human import Answer, HumanRates, Question, SimulatedHuman, normalized_entropy
from robot.scenario.load import load_scenario

ROOMS = ("lab", "office", "kitchen", "conference")
FLAT = np.full(100, 0.01)  # normalized entropy 1


def _asking():
    return Asking(SimulatedHuman(HumanRates(), np.random.default_rng(0), ROOMS))


@pytest.fixture
def kb():
    run = build_run(load_scenario("office"), RunOptions(sim="grid", seed=4))
    yield run.mission.kb
    run.mission.kb.close()


def test_the_trigger_needs_a_human_near_and_a_high_entropy():
    """No human or a peaked belief: no question; the reason says which."""
    a, rooms = _asking(), np.full(4, 0.25)
    assert a.need(True, FLAT, rooms, set(), 0.6, 0.3)
    assert not a.need(False, FLAT, rooms, set(), 0.6, 0.3) and "away" in a.reason
    peaked = np.r_[1.0, np.zeros(99)]
    assert not a.need(True, peaked, rooms, set(), 0.6, 0.3) and "H/lnN=0.00" in a.reason


def test_the_threshold_range_holds_every_threshold_that_decides_the_same():
    """Only triggers with a human near count; the range is [highest H at or below the
    threshold, lowest H above it), and a threshold in it decides each of them the same."""
    a, rooms = _asking(), np.full(4, 0.25)
    assert a.threshold_range() == (-np.inf, np.inf)
    beliefs = [np.r_[np.full(k, 0.5 / k), np.full(100 - k, 0.5 / (100 - k))] for k in (2, 10, 40)]
    hs = [normalized_entropy(b) for b in beliefs]
    a.need(False, FLAT, rooms, set(), 0.6, None)  # away: H = 1 is not compared
    asked = [a.need(True, b, rooms, set(), hs[1], None) for b in beliefs]
    assert asked == [False, False, True]  # H equal to the threshold does not ask
    lo, hi = a.threshold_range()
    assert (lo, hi) == (hs[1], hs[2])
    for t in (lo, (lo + hi) / 2, np.nextafter(hi, 0)):
        assert [h > t for h in hs] == asked
    assert [h > hi for h in hs] != asked and [h > np.nextafter(lo, 0) for h in hs] != asked


def test_a_mission_decides_as_human_settings_that_would_have_decided_each_trigger_the_same():
    """decides_as: the same "near and H above the threshold" at every trigger (the presence
    draws below the other probability), and the re-ask bound only once a trigger asked."""
    a, rooms = _asking(), np.full(4, 0.25)
    rng = np.random.default_rng(3)
    for belief in (FLAT, np.r_[0.9, np.full(99, 0.1 / 99)], FLAT):
        a.look(rng, 0.5)
        a.need(a.near, belief, rooms, set(), 0.6, None)
    draws = [d for d, _, _ in a.triggers]
    asked = [d < 0.5 and h > 0.6 for d, h, _ in a.triggers]
    assert a.decides_as(0.5, 0.6, None)
    for p, t in ((0.0, 0.6), (1.0, 0.6), (0.5, 0.0), (0.5, 1.0), (min(draws), 0.6)):
        same = all(x == (d < p and h > t) for x, (d, h, _) in zip(asked, a.triggers))
        assert a.decides_as(p, t, None) is same
    assert a.decides_as(0.5, 0.6, 0.3) is not any(asked)  # the bound only matters once asked
    b = _asking()
    b.look(rng, 0.0)  # no human near at any trigger
    b.need(b.near, FLAT, rooms, set(), 0.6, None)
    assert b.decides_as(0.0, 0.6, 0.3) and b.decides_as(0.9, 1.0, None)
    assert not b.decides_as(1.0, 0.6, None)  # a sure human and a flat belief would have asked
    c = _asking()
    c.need(True, FLAT, rooms, set(), 0.6, None)  # told of a human no draw made
    assert not c.decides_as(0.0, 0.6, None) and not c.decides_as(1.0, 0.6, None)


def test_a_heard_answer_holds_the_question_until_the_room_belief_moves(kb):
    """After a "where" answer the KB already held, the human is asked again only once the
    room belief has moved by more than reask_tv; a closed room not yet answered for asks."""
    a = _asking()
    rooms = np.array([0.7, 0.1, 0.1, 0.1])
    kb.tell_location(kb.target, "lab", "human", 0.7)
    told, event = a.take_in(kb, Answer(Question("where"), False, room="lab"), rooms, 0.7, False)
    assert not told and event["repeat"] is True and event["answer_room"] == "lab"
    assert a.belief_moved(rooms) == 0.0
    assert not a.need(True, FLAT, rooms, set(), 0.6, 0.3) and "answered" in a.reason
    assert a.need(True, FLAT, rooms, {"kitchen"}, 0.6, 0.3)  # a doubtful room may be asked
    assert a.need(True, FLAT, rooms, set(), 0.6, None)  # the paper's rule: always
    moved = np.array([0.1, 0.7, 0.1, 0.1])
    assert a.belief_moved(moved) == pytest.approx(0.6)
    assert a.need(True, FLAT, moved, set(), 0.6, 0.3)


def test_a_new_answer_waits_for_its_merge_before_the_clock_starts(kb):
    """A "where" answer that tells the KB a new fact counts from the belief once merged."""
    a = _asking()
    told, _ = a.take_in(kb, Answer(Question("where"), False, room="office"), FLAT[:4], 0.7, False)
    assert told and a.belief_moved(np.full(4, 0.25)) is None
    merged = np.array([0.1, 0.7, 0.1, 0.1])
    a.merged(merged)
    assert a.belief_moved(merged) == 0.0


def test_an_accessibility_answer_is_told_once_and_the_room_is_no_longer_doubtful(kb):
    """Answering for a closed room tells the KB and takes the room off the doubtful list."""
    a = _asking()
    q = Question("accessible", "kitchen")
    told, event = a.take_in(kb, Answer(q, False, accessible=False), FLAT[:4], 0.7, False)
    assert told and event["kind"] == "accessible" and "kitchen" in a.answered_access
    run = build_run(load_scenario("office"), RunOptions(sim="grid"))
    grid = run.mission.search.grid
    run.mission.kb.close()
    assert a.question(grid.uniform_belief(), grid, {"kitchen"}, np.full(4, 0.25)).kind == "where"


def test_a_fixed_kb_learns_no_location_and_an_unknown_tells_nothing(kb):
    """H3's fixed KB is told no "where" answer; "I do not know" tells nothing either."""
    a = _asking()
    where = Question("where")
    assert a.take_in(kb, Answer(where, False, room="office"), FLAT[:4], 0.7, True)[0] is False
    assert a.take_in(kb, Answer(where, True), FLAT[:4], 0.7, False)[0] is False
