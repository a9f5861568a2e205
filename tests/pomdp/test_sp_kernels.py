"""The SP controller's compiled loops against closed forms and explicit updates
(``tests.pomdp.sp_brute``; the two-step check is in test_sp_distractors.py)."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from pomdp.sensing import load_sensing_model
from pomdp.sp_kernels import bisect_increments
from pomdp.sp_pomdp import SceneContext, SceneProcessor, SPConfig
from tests.pomdp.sp_brute import brute_q


def test_bisection_of_one_cell_regions_is_the_logit_difference():
    """A region of one cell reaches its target probability at logit(target) - logit(q)."""
    q = np.array([0.1, 0.4, 0.02])
    target = np.array([0.3, 0.1, 0.5])
    logit = np.log(q) - np.log1p(-q)
    got = bisect_increments(np.arange(3), logit, target, 3, 60)
    want = np.log(target) - np.log1p(-target) - logit
    np.testing.assert_allclose(got, want, atol=1e-9)


def test_bisection_of_a_shared_region_hits_its_target():
    """Cells of one region share the increment, and 1 - prod(1 - q) lands on the target."""
    q = np.array([0.05, 0.2, 0.1])
    logit = np.log(q) - np.log1p(-q)
    t = bisect_increments(np.zeros(3, dtype=np.int64), logit, np.array([0.7]), 1, 60)
    moved = 1.0 / (1.0 + np.exp(-(logit + t[0])))
    assert 1.0 - np.prod(1.0 - moved) == pytest.approx(0.7, abs=1e-12)


def test_one_step_values_match_explicit_updates():
    """With one operator step left the lookahead stops after the first pair: its values are the
    one-step expectimax of explicit updates, for every unapplied pair."""
    sensing = load_sensing_model("default")
    cfg = replace(SPConfig.from_sensing(sensing.sp), max_operator_steps=2)
    prior = np.r_[np.random.default_rng(5).dirichlet(np.ones(9)) * 0.6, 0.4]
    ctx = SceneContext(np.linspace(0.8, 3.6, 9), np.tile([0.25, 0.35, 0.4], (9, 1)))
    sp = SceneProcessor(cfg, prior, ctx)
    sp.update(sp.describe(4), True)  # one step taken: the next is the last
    q = sp.action_values()
    assert q[4] == -np.inf
    for a in range(cfg.n_apply):
        if a != 4:
            assert q[a] == pytest.approx(brute_q(sp, a, depth=1), rel=1e-9, abs=1e-9)


def test_two_step_values_weigh_the_likeliest_region_outside_the_plan():
    """The belief in three regions: a plan on two of them may end declaring the third, so its
    value rests on the largest belief outside the regions the plan looks at (the likeliest,
    the second or the third). Every pair's two-step value matches explicit updates."""
    sensing = load_sensing_model("default")
    cfg = SPConfig.from_sensing(sensing.sp)
    prior = np.r_[np.full(9, 0.01), 0.09]
    prior[7], prior[2], prior[5] = 0.4, 0.3, 0.15
    ctx = SceneContext(np.linspace(0.8, 3.6, 9), np.tile([0.25, 0.35, 0.4], (9, 1)))
    sp = SceneProcessor(cfg, prior, ctx)
    q = sp.action_values()
    for a in range(cfg.n_apply):
        assert q[a] == pytest.approx(brute_q(sp, a), rel=1e-9, abs=1e-9)
