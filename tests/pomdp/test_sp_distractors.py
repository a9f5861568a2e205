"""The SP-POMDP with distractor states: siblings are told from the target, a pair runs once,
and the scene's evidence reaches the VS belief with its strength."""

from __future__ import annotations

import numpy as np
import pytest

from pomdp.sensing import REGION_STATES, OperatorModel, RateTable, SPSensing
from pomdp.sp_pomdp import SceneContext, SceneProcessor, SPAction, SPConfig
from pomdp.vs_pomdp import VSObservation, VSPomdp
from tests.pomdp.sp_brute import brute_q
from tests.pomdp.worlds import PARAMETRIC, office

EDGES = (0.0, 2.5, 4.0)


def _op(name, level, cost, rates):
    table = RateTable(EDGES, tuple((tuple(rates[s]),) for s in REGION_STATES))
    return OperatorModel(name, rates["target"][0], rates["empty"][0], cost, level, table)


OPS = (
    _op("colour", "class", 0.05, {"target": [0.9, 0.8], "distractor": [0.9, 0.8],
                                  "other": [0.05, 0.05], "empty": [0.01, 0.01]}),
    _op("shape", "class", 0.1, {"target": [0.6, 0.4], "distractor": [0.6, 0.4],
                                "other": [0.1, 0.1], "empty": [0.02, 0.02]}),
    _op("features", "instance", 0.2, {"target": [0.85, 0.2], "distractor": [0.04, 0.03],
                                      "other": [0.01, 0.01], "empty": [0.005, 0.005]}),
)  # fmt: skip
CFG = SPConfig.from_sensing(SPSensing((3, 3), OPS))


def _scene(states, rng, p_sibling=0.3):
    """Run the controller on a scene whose regions hold ``states``; answers drawn once a pair."""
    prior = np.r_[np.full(9, 0.5 / 9), 0.5]
    ctx = SceneContext(np.full(9, 1.8), np.tile([p_sibling, 0.3, 0.7 - p_sibling], (9, 1)))
    sp = SceneProcessor(CFG, prior, ctx)
    answers = {}
    while True:
        a = sp.next_action()
        if a.terminal:
            return sp
        o = a.index // 9
        key = (o, a.region)
        if key not in answers:
            answers[key] = bool(rng.random() < OPS[o].p_positive(states[a.region], 1.8))
        sp.update(a, answers[key])


def test_target_among_three_siblings_is_declared_not_a_sibling():
    """The target in region 4 with siblings in regions 3, 5 and 7: the controller runs feature
    matching where colour fired and declares the target's region far more than a sibling's."""
    rng = np.random.default_rng(0)
    states = ["empty"] * 9
    states[4] = "target"
    for r in (3, 5, 7):
        states[r] = "distractor"
    right = sibling = 0
    used_features = 0
    for _ in range(100):
        sp = _scene(states, rng)
        region, _ = sp.result()
        right += region == 4
        sibling += region in (3, 5, 7)
        used_features += any(o == 2 for o, _ in sp.applied)
    assert right >= 70 and sibling <= 10 and used_features >= 90


def test_a_repeated_pair_is_never_chosen_and_tells_nothing():
    sp = SceneProcessor(CFG, np.r_[np.full(9, 0.5 / 9), 0.5])
    a = SPAction(4, "apply", "colour", 4)
    sp.update(a, True)
    before = sp.belief.copy()
    steps, cost = sp.steps, sp.cost_units
    sp.update(a, True)  # the same image gives the same answer: no new evidence
    np.testing.assert_array_equal(sp.belief, before)
    assert (sp.steps, sp.cost_units) == (steps, cost)
    assert sp.action_values()[4] == -np.inf
    seen = set()
    while not sp.done:
        nxt = sp.next_action()
        if nxt.terminal:
            break
        assert nxt.index not in seen and nxt.index != 4
        seen.add(nxt.index)
        sp.update(nxt, False)


def test_not_here_without_operators_moves_the_vs_belief_less_than_a_feature_negative():
    """A 'not here' declared before any operator ran leaves the VS belief as it was; one after a
    negative feature-matching result on the target's region lowers that region's cells."""
    g = office()
    vs = VSPomdp(g, PARAMETRIC)
    k = 60
    region = vs.actions.region_of_states(k, (3, 3))
    r = int(region[region >= 0][0])
    dist = np.full(g.n_states, 1.8)
    b = g.uniform_belief()
    cfg0 = SPConfig.from_sensing(SPSensing((3, 3), OPS), max_operator_steps=0)
    idle = SceneProcessor(cfg0, np.r_[np.full(9, 0.5 / 9), 0.5])
    assert idle.next_action().kind == "not-here"
    lik0 = idle.cell_likelihood(region, dist)
    after_idle, _ = vs.update(b, k, VSObservation(False, idle.result()[1], likelihood=lik0))
    sp = SceneProcessor(CFG, np.r_[np.full(9, 0.5 / 9), 0.5])
    sp.update(SPAction(2 * 9 + r, "apply", "features", r), False)
    lik1 = sp.cell_likelihood(region, dist)
    after_neg, _ = vs.update(b, k, VSObservation(False, 0.6, likelihood=lik1))
    cells = region == r
    moved_idle = np.abs(after_idle - b).sum()
    moved_neg = np.abs(after_neg - b).sum()
    assert moved_idle < 1e-12 < moved_neg
    assert after_neg[cells].sum() < b[cells].sum()


def test_two_step_values_match_a_brute_force_expectimax():
    prior = np.r_[np.random.default_rng(3).dirichlet(np.ones(9)) * 0.5, 0.5]
    ctx = SceneContext(np.linspace(1.0, 3.5, 9), np.tile([0.3, 0.3, 0.4], (9, 1)))
    sp = SceneProcessor(CFG, prior, ctx)
    sp.update(sp.describe(4), True)  # colour fired on region 4
    q = sp.action_values()
    for a in (2 * 9 + 4, 9 + 4, 0, 2 * 9 + 7):
        assert q[a] == pytest.approx(brute_q(sp, a), rel=1e-9, abs=1e-9)


def test_sibling_evidence_moves_each_region_to_its_posterior():
    """The per-cell log-odds increments make each region's 'holds a sibling' probability its
    Bayes posterior under the scene's ratio; regions without evidence keep theirs."""
    from pomdp.sp_pomdp import region_clutter_prior, sibling_evidence, sibling_probability

    region = np.array([0, 0, 0, 1, 1, 2, -1])
    lam = np.array([0.1, 0.2, 0.05, 0.3, 0.0, 0.4, 0.2])
    q = sibling_probability(lam)
    before = region_clutter_prior(region, q, np.zeros(7), 3)[:, 0]
    ratio = np.array([6.0, 0.2, 1.0])
    q2 = sibling_probability(lam, sibling_evidence(region, q, ratio))
    after = region_clutter_prior(region, q2, np.zeros(7), 3)[:, 0]
    post = ratio * before / (ratio * before + 1 - before)
    np.testing.assert_allclose(after, post, rtol=1e-6)
    assert q2[6] == pytest.approx(q[6]) and q2[5] == pytest.approx(q[5])


def test_distractor_ratio_reads_colour_without_features_as_a_sibling():
    """Colour fired and feature matching did not: the region more likely holds a sibling."""
    ctx = SceneContext(np.full(9, 1.8), np.tile([0.2, 0.3, 0.5], (9, 1)))
    sp = SceneProcessor(CFG, np.r_[np.full(9, 0.5 / 9), 0.5], ctx)
    sp.update(sp.describe(4), True)
    sp.update(sp.describe(2 * 9 + 4), False)
    ratio = sp.distractor_ratio()
    assert ratio[4] > 3.0 and np.allclose(np.delete(ratio, 4), 1.0)
