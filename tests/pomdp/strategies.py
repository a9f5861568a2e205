"""Hypothesis strategies for the pomdp tests: beliefs and sensing parameters."""

from __future__ import annotations

import numpy as np
from hypothesis import strategies as st

from pomdp.sensing import CameraModel, SensingModel, SPSensing, VSSensing
from tests.pomdp.worlds import PARAMETRIC

# probabilities with the edge values 0 and 1 drawn often
edge_probs = st.one_of(st.sampled_from([0.0, 1.0]), st.floats(0.0, 1.0))


@st.composite
def beliefs(draw, n: int):
    """A normalized belief over ``n`` states, zeros allowed, never all zero."""
    w = np.array(
        draw(st.lists(st.one_of(st.just(0.0), st.floats(0.0, 1.0)), min_size=n, max_size=n))
    )
    if not w.sum() > 0:
        w[draw(st.integers(0, n - 1))] = 1.0
    return w / w.sum()


@st.composite
def sensing_models(draw):
    """The default sensing model with its VS detection parameters drawn (edges 0 and 1 included)."""
    base = PARAMETRIC
    vs = VSSensing(
        p_max=draw(edge_probs),
        mu_m=draw(st.floats(0.0, 4.0)),
        sigma_m=draw(st.floats(0.2, 5.0)),
        sigma_bearing_deg=draw(st.floats(5.0, 90.0)),
        false_positive=draw(st.one_of(st.sampled_from([0.0, 1.0]), st.floats(0.0, 0.5))),
    )
    cam = CameraModel(draw(st.sampled_from([60.0, 90.0, 360.0])), 4.0, 320, 240)
    sp = SPSensing(base.sp.regions, base.sp.operators)
    return SensingModel(cam, vs, sp, "hypothesis")
