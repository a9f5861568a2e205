"""Postulates 1-3 (DESIGN 5): the worked example and properties of the prior."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from reasoning.priors import PriorConfig, class_divisor, compute_prior, psi
from tests.strategies import OFFICE_HIERARCHY, OFFICE_ROOMS, known_objects


def _prior(objs, target="printer_t", target_class="printer", **kw):
    locations = {o: room for o, (_, room) in objs.items()}
    classes = {o: cls for o, (cls, _) in objs.items()}
    return compute_prior(
        target, target_class, OFFICE_HIERARCHY, OFFICE_ROOMS, locations, classes, **kw
    )


def test_worked_example_to_1e9():
    """Five printers, four scanners and two laptops in the lab give DESIGN 5's ψ values."""
    assert class_divisor(OFFICE_HIERARCHY, "printer", "printer") == 1.0
    assert class_divisor(OFFICE_HIERARCHY, "scanner", "printer") == 4.0
    assert class_divisor(OFFICE_HIERARCHY, "laptop", "printer") == 12.0
    assert psi(5, 1.0) == pytest.approx(math.log(5) + 1, abs=1e-9)
    assert abs(psi(5, 1.0) - 2.609437912) < 1e-9
    assert abs(psi(4, 4.0) - 0.596573590) < 1e-9
    assert abs(psi(2, 12.0) - 0.141095598) < 1e-9
    objs = {f"printer{i}": ("printer", "lab") for i in range(1, 6)}
    objs |= {f"scanner{i}": ("scanner", "lab") for i in range(1, 5)}
    objs |= {f"laptop{i}": ("laptop", "lab") for i in range(1, 3)}
    prior = _prior(objs)
    expected_lab = (math.log(5) + 1) + (math.log(4) + 1) / 4 + (math.log(2) + 1) / 12
    assert abs(prior.alpha[0] - expected_lab) < 1e-9
    assert np.all(prior.alpha[1:] == 0)
    smoothed = np.array([expected_lab + 0.5, 0.5, 0.5, 0.5])
    np.testing.assert_allclose(prior.dirichlet, smoothed / smoothed.sum(), atol=1e-12)
    np.testing.assert_allclose(prior.p_exists_room, smoothed / (smoothed + 1.0), atol=1e-12)
    assert abs(prior.p_absent - np.prod(1 - smoothed / (smoothed + 1))) < 1e-12


def test_target_itself_is_excluded():
    """The target's own known location never counts as evidence for itself."""
    with_target = _prior({"printer_t": ("printer", "kitchen")})
    assert np.all(with_target.alpha == 0)


def test_human_answer_adds_kappa():
    """A human's "it is in the kitchen" adds κ to the kitchen's raw evidence."""
    p = _prior({}, human_rooms=["kitchen"], config=PriorConfig(human_weight=3.0))
    assert p.alpha.tolist() == [0.0, 0.0, 3.0, 0.0]
    assert p.dirichlet.argmax() == 2


def test_known_absence_lowers_room_existence():
    """A -holds(exists(printer, lab)) fact raises β for the lab and lowers p(E_lab | B)."""
    objs = {"printer1": ("printer", "lab")}
    base = _prior(objs)
    neg = _prior(objs, absent=[("printer", "lab")])
    assert neg.beta[0] == pytest.approx(base.beta[0] + 1.0)
    assert neg.p_exists_room[0] < base.p_exists_room[0]
    assert neg.p_absent > base.p_absent


def test_disjoint_hierarchy_gives_no_support():
    """A class with no common ancestor with the target lends it no support."""
    from reasoning.hierarchy import ClassHierarchy
    from reasoning.priors import support

    h = ClassHierarchy.from_mapping({"a": ["x", "y"], "b": ["z"]})
    alpha = support("x", h, ["r1"], {("z", "r1"): 3, ("y", "r1"): 1})
    assert alpha[0] == pytest.approx(1.0 / 2)


@given(objs=known_objects())
def test_dirichlet_sums_to_one_and_probabilities_bounded(objs):
    """The Dirichlet mean sums to 1 and every probability lies in [0, 1]."""
    p = _prior(objs, absent=[(c, r) for c, r in list(objs.values())[:3]])
    assert p.dirichlet.sum() == pytest.approx(1.0)
    for arr in (p.dirichlet, p.p_exists_room):
        assert np.all((arr >= 0) & (arr <= 1))
    assert 0.0 <= p.p_absent <= 1.0
    assert np.all(p.alpha >= 0)


@given(objs=known_objects(), room=st.sampled_from(OFFICE_ROOMS))
def test_more_target_class_objects_never_lower_room(objs, room):
    """One more known object of the target's class in a room never lowers that room."""
    before = _prior(objs)
    after = _prior(objs | {"printer_extra": ("printer", room)})
    k = OFFICE_ROOMS.index(room)
    assert after.dirichlet[k] >= before.dirichlet[k] - 1e-12
    assert after.p_exists_room[k] >= before.p_exists_room[k] - 1e-12
