"""Tests of existence tracking (paper eqs. notDetected, ed, de; exact variant) and termination."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from pomdp.existence import ExistenceTracker, termination
from pomdp.sensing import CameraModel, SensingModel, VSSensing
from pomdp.vs_pomdp import VSPomdp
from tests.pomdp.worlds import PARAMETRIC, one_room

B = np.array([0.4, 0.3, 0.2, 0.1])
VIEW = np.array([True, True, False, False])
P_D = np.array([0.8, 0.5, 0.1, 0.1])  # ε = 0.1 off the view


@pytest.mark.parametrize(
    ("mode", "detected", "expect"),
    [
        # ¬D: B' ∝ [0.08, 0.15, 0.18, 0.09] = [0.16, 0.30, 0.36, 0.18];
        # p(¬E|¬D) = 0.2 + 0.8 (0.7 − 0.46) = 0.392
        ("paper", False, 0.392),
        # D: p(D|E) = 0.32 + 0.15 + 0.1·0.3 = 0.50, p(D|¬E) = 0.1·0.3 = 0.03;
        # p(¬E|D) = 0.03·0.2 / (0.5·0.8 + 0.03·0.2) = 0.006 / 0.406
        ("paper", True, 0.006 / 0.406),
        # exact ¬D: 0.9·0.2 / (0.5·0.8 + 0.9·0.2) = 0.18 / 0.58
        ("exact", False, 0.18 / 0.58),
        # exact D: 0.1·0.2 / (0.5·0.8 + 0.1·0.2) = 0.02 / 0.42
        ("exact", True, 0.02 / 0.42),
    ],
)
def test_equations_against_hand_worked_numbers(mode, detected, expect):
    """The paper's and the exact updates reproduce numbers worked by hand."""
    t = ExistenceTracker(0.2, epsilon=0.1, mode=mode)
    assert t.update(B, P_D, VIEW, detected) == pytest.approx(expect)
    assert t.p_absent == pytest.approx(expect)


@pytest.mark.parametrize("detected", [True, False])
def test_variants_agree_without_field_of_view(detected):
    """With Λ(a) empty neither variant changes p(¬E)."""
    none = np.zeros(4, dtype=bool)
    for mode in ("paper", "exact"):
        t = ExistenceTracker(0.3, epsilon=0.1, mode=mode)
        assert t.update(B, np.full(4, 0.1), none, detected) == pytest.approx(0.3)


def test_variants_agree_with_a_perfect_sensor():
    """ε = 0, p = 1 on Λ: a detection rules absence out; a miss over every state proves it."""
    p = np.where(VIEW, 1.0, 0.0)
    for detected, view, p_det, expect in (
        (True, VIEW, p, 0.0),
        (False, np.ones(4, bool), np.ones(4), 1.0),
    ):
        got = [
            ExistenceTracker(0.4, 0.0, m).update(B, p_det, view, detected)
            for m in ("paper", "exact")
        ]
        assert got == pytest.approx([expect, expect])


SMALL = one_room(3)


@settings(max_examples=30, deadline=None)
@given(
    p0=st.floats(0.05, 0.95),
    p_max=st.floats(0.5, 1.0),
    eps=st.floats(0.0, 0.1),
    mode=st.sampled_from(["paper", "exact"]),
)
def test_repeated_negatives_drive_absence_to_one(p0, p_max, eps, mode):
    """With the target absent, sweeps of negative observations raise p(¬E) monotonically to ~1."""
    base = PARAMETRIC
    model = SensingModel(
        CameraModel(90.0, 4.0, 320, 240), VSSensing(p_max, 1.5, 1.5, 25.0, eps), base.sp
    )
    vs = VSPomdp(SMALL, model)
    t = ExistenceTracker(p0, eps, mode)
    b = SMALL.uniform_belief()
    hist = [p0]
    sweep = vs.actions.nearest_actions(vs.action_times((0, 0)))
    for _ in range(30):
        for k in sweep:
            hist.append(t.observe(vs, b, int(k), False))
            b, _ = vs.update(b, int(k), False)
            assert np.all(np.isfinite(b)) and np.isclose(b.sum(), 1.0)
    assert np.all(np.diff(hist) >= -1e-12)
    assert hist[-1] > 0.95


def test_termination_thresholds():
    """Found above 0.8 in one cell, absent above 0.9 (checked first), both configurable."""
    grid = one_room(3)
    b = np.full(grid.n_states, 0.1 / (grid.n_states - 1))
    b[4] = 0.9
    res = termination(b, 0.1, grid=grid)
    assert res is not None and res.outcome == "found" and res.state == 4
    assert res.cell == grid.cell_of_state(4)
    assert termination(b, 0.95).outcome == "absent"
    assert termination(b, 0.1, found_threshold=0.95) is None
    assert termination(grid.uniform_belief(), 0.5, absent_threshold=0.4).outcome == "absent"
    with pytest.raises(ValueError):
        ExistenceTracker(0.5, 0.1, mode="bogus")  # type: ignore[arg-type]


def test_likelihood_update_is_bayes_over_cells_and_absent():
    """Exact mode with a scene likelihood (1 off the scene): p(¬E) is Bayes with the absent
    state explained like a cell off the scene; the paper's mode grows p(¬E) by the mass a
    negative scene moved out of view, and shrinks it after a positive one."""
    rng = np.random.default_rng(4)
    b = rng.dirichlet(np.ones(30))
    lik = np.ones(30)
    lik[:8] = 0.1  # examined regions came out negative
    lik[8:10] = 20.0  # one region looks like the target
    t = ExistenceTracker(0.2, 0.01, "exact")
    pa = t.update_likelihood(b, lik, detected=True)
    joint_absent = 0.2 * 1.0
    joint_present = 0.8 * float(lik @ b)
    assert pa == pytest.approx(joint_absent / (joint_absent + joint_present))
    neg = np.where(np.arange(30) < 10, 0.05, 1.0)
    paper = ExistenceTracker(0.2, 0.01, "paper")
    after = paper.update_likelihood(b, neg, detected=False)
    post = neg * b / float(neg @ b)
    assert after == pytest.approx(0.2 + 0.8 * (b[:10].sum() - post[:10].sum()))
    assert ExistenceTracker(0.2, 0.01, "paper").update_likelihood(b, lik, True) < 0.2
