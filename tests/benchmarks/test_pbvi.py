"""benchmarks/pbvi.py: the point-based solver on the Tiger problem, its building blocks, and
the SP-POMDP's offline policy."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from benchmarks.pbvi import belief_update, solve_pbvi, solve_sp, tiger_model
from pomdp.sp_pomdp import SPConfig
from tests.pomdp.worlds import PARAMETRIC

SP = SPConfig.from_sensing(PARAMETRIC.sp)

# Optimal infinite-horizon value of the standard Tiger problem (listen -1, wrong door -100,
# right door +10, listening accuracy 0.85, discount 0.95) at the uniform belief: 19.37, as
# reported in the point-based literature (e.g. Pineau et al. 2003; Spaan and Vlassis 2005) and
# reproduced by value iteration on a 20 001-point belief grid (19.3714).
TIGER_VALUE = 19.37


@pytest.fixture(scope="module")
def tiger_policy():
    T, Z, R = tiger_model()
    return solve_pbvi(T, Z, R, 0.95, np.random.default_rng(0))


def test_tiger_value_within_one_percent(tiger_policy):
    """PBVI's value at the uniform belief is within 1% of the published optimum."""
    assert tiger_policy.value([0.5, 0.5]) == pytest.approx(TIGER_VALUE, rel=0.01)


def test_tiger_policy_listens_then_opens(tiger_policy):
    """Listen when unsure; open the door away from the tiger when confident."""
    assert tiger_policy.action([0.5, 0.5]) == 0
    assert tiger_policy.action([0.98, 0.02]) == 2  # tiger left: open right
    assert tiger_policy.action([0.02, 0.98]) == 1


def test_tiger_reference_value_iteration():
    """Our own grid value-iteration reference reproduces the cited 19.37."""
    p = np.linspace(0.0, 1.0, 2001)
    v = np.zeros_like(p)
    for _ in range(600):
        pl = 0.85 * p + 0.15 * (1 - p)
        bl = np.divide(0.85 * p, pl, out=np.zeros_like(p), where=pl > 0)
        br = np.divide(0.15 * p, 1 - pl, out=np.zeros_like(p), where=pl < 1)
        listen = -1 + 0.95 * (pl * np.interp(bl, p, v) + (1 - pl) * np.interp(br, p, v))
        v_half = np.interp(0.5, p, v)
        opened = np.maximum(-100 * p + 10 * (1 - p), -100 * (1 - p) + 10 * p) + 0.95 * v_half
        v = np.maximum(listen, opened)
    assert np.interp(0.5, p, v) == pytest.approx(TIGER_VALUE, abs=0.02)


def test_belief_update_and_bad_inputs():
    """Hearing the tiger left once moves the belief to 0.85; inconsistent tensors are refused."""
    T, Z, R = tiger_model()
    np.testing.assert_allclose(belief_update(T, Z, np.array([0.5, 0.5]), 0, 0), [0.85, 0.15])
    with pytest.raises(ValueError):
        solve_pbvi(T, Z[:, :1], R, 0.95, np.random.default_rng(0))
    with pytest.raises(ValueError):
        solve_pbvi(T, Z, R, 1.0, np.random.default_rng(0))


def test_sp_policy_is_cached_per_model():
    """Solving the same SP configuration twice returns the cached policy object, the step cap
    being no part of the model."""
    assert solve_sp(SP) is solve_sp(replace(SP, max_operator_steps=3))


def test_sp_policy_decides_when_the_belief_is_sure():
    """At a belief sure of region 4 the SP policy declares it; sure of 'not here', it says so;
    its value there is the terminal reward (nothing to gain by looking)."""
    policy = solve_sp(SP)
    n_r = SP.n_regions
    sure = np.eye(n_r + 2)
    assert policy.action(sure[4]) == SP.n_apply + 4
    assert policy.action(sure[n_r]) == SP.n_apply + n_r
    assert policy.value(sure[4]) == pytest.approx(SP.reward_found)
