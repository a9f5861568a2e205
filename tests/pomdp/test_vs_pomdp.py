"""Tests of the VS-POMDP: Bayes update properties, entropy, information gain, time model."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from pomdp.vs_pomdp import TimeModel, VSPomdp, bayes_update, entropy
from tests.pomdp.strategies import beliefs, edge_probs, sensing_models
from tests.pomdp.worlds import PARAMETRIC, office, one_room

SMALL = one_room(4)


def _valid(b):
    return np.all(np.isfinite(b)) and np.all(b >= 0) and np.isclose(b.sum(), 1.0)


@given(b=beliefs(12), lik=st.lists(edge_probs, min_size=12, max_size=12))
def test_bayes_update_stays_a_distribution(b, lik):
    """Any likelihood in [0, 1], 0 and 1 included, leaves a normalized non-negative belief."""
    post, ok = bayes_update(b, np.array(lik))
    assert _valid(post)
    assert ok or np.array_equal(post, b)


@settings(max_examples=60, deadline=None)
@given(model=sensing_models(), data=st.data())
def test_vs_update_properties(model, data):
    """Under drawn sensing models (edges 0/1) beliefs stay valid and ¬D never raises Λ's mass."""
    vs = VSPomdp(SMALL, model)
    if vs.actions.n_actions == 0:
        return
    b = data.draw(beliefs(SMALL.n_states))
    k = data.draw(st.integers(0, vs.actions.n_actions - 1))
    for detected in (True, False):
        post, _ = vs.update(b, k, detected)
        assert _valid(post)
    view = vs.actions.view_mask(k)
    post, _ = vs.update(b, k, False)
    assert post[view].sum() <= b[view].sum() + 1e-12
    gain = vs.info_gain(b)
    assert np.all(np.isfinite(gain)) and np.all(gain >= 0) and np.all(gain <= np.log(2) + 1e-12)


def test_info_gain_is_expected_entropy_reduction():
    """The sparse closed form equals p(D)ΔH(D) + p(¬D)ΔH(¬D) computed by brute force."""
    g = office()
    vs = VSPomdp(g, PARAMETRIC)
    b = np.random.default_rng(3).dirichlet(np.ones(g.n_states) * 0.5)
    gain = vs.info_gain(b)
    for k in (0, 17, 400, vs.actions.n_actions - 1):
        p_d = float(vs.likelihood(k, True) @ b)
        b_d, _ = vs.update(b, k, True)
        b_n, _ = vs.update(b, k, False)
        expect = entropy(b) - p_d * entropy(b_d) - (1 - p_d) * entropy(b_n)
        np.testing.assert_allclose(gain[k], expect, atol=1e-12)
        np.testing.assert_allclose(vs.p_detection(b)[k], p_d)


def test_sharpened_detection_only_explained_by_region():
    """With a region mask, a detection raises only the region's cells relative to the rest of Λ."""
    g = office()
    vs = VSPomdp(g, PARAMETRIC)
    k = 50
    view = vs.actions.view_states(k)
    region = np.zeros(g.n_states, dtype=bool)
    region[view[0]] = True
    from pomdp.vs_pomdp import VSObservation

    post, _ = vs.update(g.uniform_belief(), k, VSObservation(True, 0.9, region))
    others = view[1:]
    assert np.all(post[others] <= post[~vs.actions.view_mask(k)].max() + 1e-15)
    assert post[view[0]] > post[others].max()


def test_time_model_and_entropy():
    """An action costs 1 + 0.1 per cell driven; uniform entropy is ln N."""
    tm = TimeModel()
    np.testing.assert_allclose(tm.action_time([0.0, 10.0]), [1.0, 2.0])
    assert tm.question_units == 2.0
    g = office()
    assert np.isclose(entropy(g.uniform_belief()), np.log(g.n_states))
    vs = VSPomdp(g, PARAMETRIC)
    times = vs.action_times((0, 0))
    assert times.min() >= 1.0 and np.all(np.isfinite(times))
    assert VSPomdp.reward(g.uniform_belief(), vs.update(g.uniform_belief(), 0, True)[0]) > 0


def test_a_view_taken_is_not_offered_again():
    """After a look from a viewpoint at a cell, that action's time is infinite (its image is
    known), other views of the cell stay available."""
    g = office()
    vs = VSPomdp(g, PARAMETRIC)
    a = vs.action(10)
    same_cell = vs.actions.actions_for_target(a.target_state)
    before = vs.action_times(a.viewpoint_cell)
    vs.mark_taken(a.viewpoint_cell, a.target_cell)
    after = vs.action_times(a.viewpoint_cell)
    assert np.isinf(after[10]) and np.isfinite(before[10])
    others = [k for k in same_cell if k != 10 and np.isfinite(before[k])]
    assert others and np.isfinite(after[others]).all()


def test_one_actions_gain_and_time_are_the_vectors_entries():
    """info_gain_of and action_time_of give exactly (bit for bit) the entries of info_gain and
    action_times, taken views included: the SP's time value of a nat reads one action only."""
    g = office()
    vs = VSPomdp(g, PARAMETRIC)
    rng = np.random.default_rng(5)
    b = rng.dirichlet(np.ones(g.n_states) * 0.3)
    robot = vs.action(3).viewpoint_cell
    vs.mark_taken(vs.action(40).viewpoint_cell, vs.action(40).target_cell)
    gain, times = vs.info_gain(b), vs.action_times(robot)
    for k in (0, 3, 40, *rng.integers(vs.actions.n_actions, size=20).tolist()):
        assert vs.info_gain_of(b, int(k)) == gain[k]
        assert vs.action_time_of(robot, int(k)) == times[k]
    assert np.isinf(vs.action_time_of(robot, 40))
