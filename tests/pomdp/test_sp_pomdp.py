"""Tests of the SP-POMDP: model tensors, the scene processor, and belief passing with VS."""

from __future__ import annotations

import numpy as np
import pytest

from pomdp.sp_pomdp import (
    SceneProcessor,
    SPConfig,
    sp_tensors,
    sp_to_vs_observation,
    vs_to_sp_belief,
)
from pomdp.vs_pomdp import VSPomdp
from tests.pomdp.worlds import PARAMETRIC, office

SENSING = PARAMETRIC
CFG = SPConfig.from_sensing(SENSING.sp)


def _run_scene(prior, true_state, rng):
    sp = SceneProcessor(CFG, prior)
    while True:
        a = sp.next_action()
        if a.terminal:
            return sp
        op = CFG.operators[a.index // CFG.n_regions]
        sp.update(a, bool(rng.random() < (op.tpr if a.region == true_state else op.fpr)))


def test_tensors_are_stochastic_and_sized():
    """T and Z rows sum to one; 9 regions x 3 operators + 10 terminal actions; 11 states."""
    T, Z, R = sp_tensors(CFG)
    assert T.shape == (37, 11, 11) and Z.shape == (37, 11, 2) and R.shape == (37, 11)
    np.testing.assert_allclose(T.sum(axis=2), 1.0)
    np.testing.assert_allclose(Z.sum(axis=2), 1.0)
    assert R[CFG.n_apply + 4, 4] == CFG.reward_found and R[-1, 9] == CFG.reward_not_here


def test_scene_processor_beats_the_prior():
    """On simulated scenes with the target in view, decisions are right far more than the prior."""
    rng = np.random.default_rng(0)
    prior = np.r_[np.full(9, 0.5 / 9), 0.5]
    right, steps = 0, []
    for _ in range(200):
        s = int(rng.choice(10, p=prior))
        sp = _run_scene(prior, s, rng)
        region, conf = sp.result()
        right += (region == s) or (region is None and s == 9)
        steps.append(sp.steps)
        assert 0.0 <= conf <= 1.0
    assert right / 200 > 0.7
    assert max(steps) <= CFG.max_operator_steps


def test_vs_belief_projects_to_regions_and_back():
    """Projected region beliefs sum to one; a declaration becomes D sharpened to its region."""
    g = office()
    vs = VSPomdp(g, SENSING)
    k = 60
    reg = vs.actions.region_of_states(k, SENSING.sp.regions)
    b = g.uniform_belief()
    sp_b = vs_to_sp_belief(b, reg, 9)
    assert sp_b.shape == (10,) and np.isclose(sp_b.sum(), 1.0)
    assert np.isclose(sp_b[9], 1.0 - b[reg >= 0].sum())
    r = int(reg[reg >= 0][0])
    obs = sp_to_vs_observation(r, 0.9, reg, sharpen=True)
    assert obs.detected and obs.confidence == 0.9
    assert obs.region_states is not None and np.array_equal(obs.region_states, reg == r)
    assert not sp_to_vs_observation(None, 0.8, reg).detected
    assert sp_to_vs_observation(r, 0.9, reg).region_states is None


def test_step_cap_forces_a_terminal_decision():
    """With a cap of zero operator steps the processor decides at once."""
    cfg = SPConfig.from_sensing(SENSING.sp, max_operator_steps=0)
    sp = SceneProcessor(cfg, np.r_[np.full(9, 0.5 / 9), 0.5])
    assert sp.next_action().terminal and sp.done
    with pytest.raises(ValueError):
        SceneProcessor(CFG, np.ones(3))
