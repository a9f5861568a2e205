"""Tests of belief merging: the paper's Bayesian equation, combining the evidence-only belief
with the prior at each revision, and the baselines."""

from __future__ import annotations

import numpy as np
import pytest

from pomdp.merging import _rescale_rooms, make_merger, merge_bayesian, merge_weighted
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


def _observe(b, lik):
    out = b * lik
    return out / out.sum()


def test_bayesian_combination_is_the_old_divide_out_path():
    """The Bayesian path gives the belief it gave before the evidence-only belief: merging A,
    observing, then dividing A's factor out and merging B (the old re-merge) equals combining
    the evidence-only belief (uniform, then the same observations) with B."""
    rng = np.random.default_rng(2)
    b0 = G.uniform_belief()
    a = np.array([0.7, 0.1, 0.1, 0.1])
    new = np.array([0.1, 0.2, 0.3, 0.4])
    liks = [rng.random(G.n_states) + 0.05 for _ in range(3)]
    old = merge_bayesian(b0, a, G)
    for lik in liks:
        old = _observe(old, lik)
    inv = 1.0 / a
    old = merge_bayesian(_rescale_rooms(old, G, inv * G.room_probs(old)), new, G)
    evidence = b0
    for lik in liks:
        evidence = _observe(evidence, lik)
    np.testing.assert_allclose(make_merger("bayesian", G).combine(evidence, new), old, atol=1e-12)


@pytest.mark.parametrize("name", ["bayesian", "none", "trust", "dirichlet"])
def test_between_revisions_observations_commute_with_the_bayesian_factor_only(name):
    """Observing the combined belief equals combining the observed evidence for the product
    (Bayesian, none); the mixing baselines differ, which is why every strategy recombines from
    the evidence-only belief at a revision instead of re-mixing the current belief."""
    lik = np.where(G.state_room == 0, 0.02, 1.0)  # room 0 searched in vain
    prior = np.array([0.7, 0.1, 0.1, 0.1])
    m = make_merger(name, G)
    b0 = G.uniform_belief()
    observed_combined = _observe(m.combine(b0, prior, 3.0), lik)
    combined_observed = m.combine(_observe(b0, lik), prior, 3.0)
    same = np.allclose(observed_combined, combined_observed, atol=1e-12)
    assert same == (name in ("bayesian", "none"))
    if name in ("trust", "dirichlet"):  # re-mixing puts the prior back into room 0
        assert G.room_probs(combined_observed)[0] > G.room_probs(observed_combined)[0]


@pytest.mark.parametrize(
    ("name", "alpha0", "w"),
    [("trust", 0.0, 0.5), ("dirichlet", 3.0, 0.75), ("dirichlet", 9.0, 0.9)],
)
def test_weighted_baselines(name, alpha0, w):
    """trust mixes with w = 0.5; dirichlet with w = α0/(α0+1)."""
    b = _belief_with_rooms([0.4, 0.3, 0.2, 0.1])
    prior = np.array([0.1, 0.1, 0.1, 0.7])
    out = make_merger(name, G).combine(b, prior, alpha0)
    np.testing.assert_allclose(G.room_probs(out), w * prior + (1 - w) * G.room_probs(b))
    np.testing.assert_allclose(merge_weighted(b, prior, G, w), out)


def test_none_and_unknown():
    """'none' leaves the belief alone; unknown names are refused."""
    b = _belief_with_rooms([0.4, 0.3, 0.2, 0.1])
    m = make_merger("none", G)
    np.testing.assert_array_equal(m.combine(b, [1, 0, 0, 0]), b)
    with pytest.raises(ValueError):
        make_merger("average", G)
    with pytest.raises(ValueError):
        merge_bayesian(b, [0.5, 0.5], G)
