"""Tests of belief merging: the paper's Bayesian equation, re-merging, and the baselines."""

from __future__ import annotations

import numpy as np
import pytest

from pomdp.merging import BeliefMerger, make_merger, merge_bayesian, merge_weighted
from tests.pomdp.worlds import office

G = office()


def _belief_with_rooms(rooms):
    """A belief whose room masses are ``rooms``, non-uniform inside each room."""
    rng = np.random.default_rng(1)
    b = rng.random(G.n_states) + 0.1
    rp = G.room_probs(b)
    return b * (np.asarray(rooms) / rp)[G.state_room]


def test_bayesian_equation_hand_numbers():
    """p'(E_k) ∝ p(E_k|D)p(E_k): rooms [.25,.75,0,0] with prior [.6,.4,0,0] give [1/3, 2/3]."""
    b = _belief_with_rooms([0.25, 0.75, 1e-300, 1e-300])
    out = merge_bayesian(b, [0.6, 0.4, 0.0, 0.0], G)
    np.testing.assert_allclose(G.room_probs(out)[:2], [1 / 3, 2 / 3], atol=1e-12)
    # the distribution inside a room is kept
    lab = G.state_room == 0
    np.testing.assert_allclose(out[lab] / out[lab].sum(), b[lab] / b[lab].sum())


def test_inaccessible_rooms_get_nothing():
    """A prior on an inaccessible room is dropped; its room holds no states anyway."""
    g = office(inaccessible=("lab",))
    b = g.uniform_belief()
    out = merge_bayesian(b, [0.97, 0.01, 0.01, 0.01], g)
    assert np.isclose(out.sum(), 1.0)
    np.testing.assert_allclose(g.room_probs(out), [0, 1 / 3, 1 / 3, 1 / 3])


def test_remerge_does_not_count_evidence_twice():
    """Merge A, observe, re-merge with B equals merging B alone into the observed belief."""
    b0 = G.uniform_belief()
    a = np.array([0.7, 0.1, 0.1, 0.1])
    new = np.array([0.1, 0.2, 0.3, 0.4])
    lik = np.random.default_rng(2).random(G.n_states) + 0.05
    m = BeliefMerger(G)
    b1 = m.merge(b0, a)
    b1 = b1 * lik / (b1 * lik).sum()
    b2 = m.remerge(b1, new)
    ref = b0 * lik / (b0 * lik).sum()
    ref = merge_bayesian(ref, new, G)
    np.testing.assert_allclose(b2, ref, atol=1e-12)
    np.testing.assert_allclose(m.factor, new)
    # merging the same prior twice without remerge does count it twice
    twice = make_merger("bayesian", G)
    np.testing.assert_allclose(
        G.room_probs(twice.merge(twice.merge(b0, a), a)), a**2 / (a**2).sum()
    )


@pytest.mark.parametrize(
    ("name", "alpha0", "w"),
    [("trust", 0.0, 0.5), ("dirichlet", 3.0, 0.75), ("dirichlet", 9.0, 0.9)],
)
def test_weighted_baselines(name, alpha0, w):
    """trust mixes with w = 0.5; dirichlet with w = α0/(α0+1)."""
    b = _belief_with_rooms([0.4, 0.3, 0.2, 0.1])
    prior = np.array([0.1, 0.1, 0.1, 0.7])
    out = make_merger(name, G).merge(b, prior, alpha0)
    np.testing.assert_allclose(G.room_probs(out), w * prior + (1 - w) * G.room_probs(b))
    np.testing.assert_allclose(merge_weighted(b, prior, G, w), out)


def test_none_and_unknown():
    """'none' leaves the belief alone; unknown names are refused."""
    b = _belief_with_rooms([0.4, 0.3, 0.2, 0.1])
    m = make_merger("none", G)
    np.testing.assert_array_equal(m.merge(b, [1, 0, 0, 0]), b)
    np.testing.assert_array_equal(m.remerge(b, [1, 0, 0, 0]), b)
    with pytest.raises(ValueError):
        make_merger("average", G)
    with pytest.raises(ValueError):
        merge_bayesian(b, [0.5, 0.5], G)
