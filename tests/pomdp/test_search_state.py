"""Tests of the search state: rebasing onto a rebuilt grid, merging a new prior, observing."""

from __future__ import annotations

import numpy as np
import pytest

from pomdp.merging import make_merger
from pomdp.search_state import SearchState, carry_over
from pomdp.vs_pomdp import TimeModel, VSObservation
from tests.pomdp.worlds import PARAMETRIC, office

PRIOR = np.array([0.4, 0.3, 0.2, 0.1])


def _state(merge="bayesian", existence="paper", inaccessible=()):
    return SearchState(office(inaccessible), PARAMETRIC, TimeModel(), merge, existence)


def _searched(state, k=0, detected=False):
    """``state`` after the prior is merged and one look ``k`` saw ``detected``."""
    state.merge(PRIOR, 5.0, 0.2)
    state.observe(k, VSObservation(detected))
    return state


def test_closing_a_room_drops_its_cells_and_keeps_the_rest_in_proportion():
    """Rebasing onto a grid without the lab: the other cells keep their ratios, renormalized."""
    s = _searched(_state())
    before, old = s.belief.copy(), s.grid
    s.rebase(office(("lab",)))
    assert s.grid.n_states == old.n_states - 25
    assert s.belief.sum() == pytest.approx(1.0) and s.evidence.sum() == pytest.approx(1.0)
    kept = old.from_map(s.grid.to_map(s.belief))
    stay = old.state_room != old.room_names.index("lab")
    np.testing.assert_allclose(kept[stay], before[stay] / before[stay].sum(), rtol=1e-12)
    assert s.sibling_log_odds.shape == (s.grid.n_states,)
    assert s.merger.grid is s.grid and s.vs.grid is s.grid


def test_a_reopened_room_starts_from_an_even_share_and_a_prior_can_give_it_mass():
    """Cells of a room that came back hold 1/N each before normalizing, so the next merge
    (which only rescales rooms) can give the room what the prior says."""
    s = _state(inaccessible=("lab",))
    s.merge(PRIOR, 5.0, 0.2)
    s.rebase(office())
    lab = s.grid.room_names.index("lab")
    cells = s.grid.state_room == lab
    assert np.allclose(s.belief[cells], s.belief[cells][0]) and s.belief[cells][0] > 0
    rooms = s.grid.room_probs(s.evidence)
    assert rooms[lab] == pytest.approx(25 / s.grid.n_states / (1 + 25 / s.grid.n_states))
    s.merge(PRIOR, 5.0, 0.2)
    product = PRIOR * rooms
    assert s.room_belief()[lab] == pytest.approx(product[lab] / product.sum(), rel=1e-9)


def test_carry_over_with_nothing_left_is_uniform():
    """A belief whose every cell is dropped becomes uniform on the new grid."""
    old, new = office(), office(("lab",))
    b = np.where(old.state_room == old.room_names.index("lab"), 1.0, 0.0)
    out = carry_over(old, new, b / b.sum(), np.zeros(new.n_states, dtype=bool))
    np.testing.assert_allclose(out, new.uniform_belief())


def test_views_taken_stay_taken_after_a_rebase():
    """A view marked taken is not offered again on the rebuilt grid either."""
    s = _state()
    k = 0
    vp = tuple(int(v) for v in s.vs.actions.viewpoints[k])
    cell = s.grid.cell_of_state(int(s.vs.actions.target_states[k]))
    s.mark_taken(vp, cell)
    assert np.isinf(s.vs.action_times(vp)[k])
    s.rebase(office(("conference",)))
    k2 = int(np.flatnonzero(s.vs.taken)[0])
    assert s.grid.cell_of_state(int(s.vs.actions.target_states[k2])) == cell


@pytest.mark.parametrize("merge", ["bayesian", "none", "trust", "dirichlet"])
def test_merge_combines_the_evidence_with_the_accessible_rooms_prior(merge):
    """The belief after a merge is the strategy's combination of the evidence with the prior
    restricted to the accessible rooms; merging again changes nothing."""
    s = _searched(_state(merge, inaccessible=("office",)), detected=True)
    s.merge(PRIOR, 5.0, 0.2)  # a revision after the look
    once = s.belief.copy()
    s.merge(PRIOR, 5.0, 0.2)
    np.testing.assert_allclose(s.belief, once, atol=1e-12)
    room_prior = s.room_prior(PRIOR)
    assert room_prior[s.grid.room_names.index("office")] == 0.0
    assert room_prior.sum() == pytest.approx(1.0)
    expected = make_merger(merge, s.grid).combine(s.evidence, room_prior, 5.0)
    np.testing.assert_allclose(s.belief, expected, atol=1e-12)


def test_room_prior_of_nothing_accessible_is_even():
    """A prior that gives the accessible rooms nothing is replaced by an even share."""
    s = _state(inaccessible=("lab", "office"))
    np.testing.assert_allclose(s.room_prior([0.5, 0.5, 0.0, 0.0]), [0, 0, 0.5, 0.5])


def test_a_new_absence_prior_keeps_the_evidence_gathered_since():
    """p(¬E)'s evidence since the last prior is an odds ratio carried to the next prior."""
    s = _state()
    s.merge(PRIOR, 5.0, 0.2)
    for k in range(5):
        s.observe(k, VSObservation(False))
    ratio = (s.p_absent / (1 - s.p_absent)) / (0.2 / 0.8)
    assert ratio > 1.0
    s.merge(PRIOR, 5.0, 0.5)
    assert s.p_absent / (1 - s.p_absent) == pytest.approx(ratio * 1.0, rel=1e-9)


def test_existence_off_reads_zero_and_tracks_nothing():
    """With existence tracking off p(¬E) stays 0 through merges and observations."""
    s = _searched(_state(existence="off"))
    assert s.p_absent == 0.0 and s.existence.p_absent == 0.0


@pytest.mark.parametrize("own", ["off", "paper", "exact"])
def test_a_tracked_strategy_has_the_p_absent_its_own_state_would_have(own):
    """p(¬E) tracked beside another strategy, through merges (a new absence prior) and looks
    that see and miss, is bit for bit what a state of that strategy holds; the beliefs are
    the same whatever is tracked."""
    watcher = _state(existence=own)
    for mode in ("paper", "exact", "off"):
        watcher.track(mode)
    alone = {mode: _state(existence=mode) for mode in ("paper", "exact", "off")}
    for s in (watcher, *alone.values()):
        s.merge(PRIOR, 5.0, 0.2)
        for k, seen in ((0, False), (4, False), (9, True), (2, False)):
            s.observe(k, VSObservation(seen))
        s.merge(PRIOR[::-1], 5.0, 0.4)
        s.observe(5, VSObservation(False))
    for mode, s in alone.items():
        assert watcher.p_absent_of(mode) == s.p_absent
        assert np.array_equal(watcher.belief, s.belief)
    assert watcher.p_absent == alone[own].p_absent
    assert alone["paper"].p_absent != alone["exact"].p_absent  # the strategies differ here


def test_tracking_starts_before_the_first_merge_and_names_a_strategy():
    """A tracker added after a merge would start late, and an unknown strategy is refused."""
    s = _state(existence="off")
    with pytest.raises(ValueError, match="unknown existence strategy 'maybe'"):
        s.track("maybe")
    s.merge(PRIOR, 5.0, 0.2)
    with pytest.raises(RuntimeError, match="after the first merge"):
        s.track("exact")


def test_observe_updates_belief_and_evidence_by_the_same_likelihood():
    """One look updates both beliefs; with a uniform prior they stay equal."""
    s = _state(merge="none")
    s.merge(PRIOR, 5.0, 0.2)
    s.observe(3, VSObservation(True))
    np.testing.assert_allclose(s.belief, s.evidence)
    assert not np.allclose(s.belief, s.grid.uniform_belief())


def test_a_nat_is_worth_the_looks_time_over_its_information_clipped():
    """nat_value is time / expected information in [1, 50]; a taken view is worth 50."""
    s = _state()
    s.merge(PRIOR, 5.0, 0.2)
    robot = (0, 0)
    gain, t = s.vs.info_gain(s.belief), s.vs.action_times(robot)
    k = int(np.argmax(gain))
    assert s.nat_value(k, robot) == pytest.approx(np.clip(t[k] / gain[k], 1.0, 50.0))
    vp = tuple(int(v) for v in s.vs.actions.viewpoints[k])
    s.mark_taken(vp, s.grid.cell_of_state(int(s.vs.actions.target_states[k])))
    assert s.nat_value(k, robot) == 50.0
