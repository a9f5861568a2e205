"""Tests of human feedback: the entropy trigger, the choice of question, the simulated human."""

from __future__ import annotations

from collections import Counter

import numpy as np
import pytest

from pomdp.human import (
    HumanRates,
    Question,
    SimulatedHuman,
    choose_question,
    normalized_entropy,
    should_ask,
)
from tests.pomdp.worlds import office

ROOMS = ("lab", "office", "kitchen", "conference")


def test_normalized_entropy_bounds_and_trigger():
    """Uniform gives 1, a point mass 0; ask only with a human near and entropy high."""
    assert normalized_entropy(np.full(50, 0.02)) == pytest.approx(1.0)
    point = np.zeros(50)
    point[3] = 1.0
    assert normalized_entropy(point) == 0.0
    assert normalized_entropy([1.0]) == 0.0
    assert should_ask(np.full(50, 0.02), True, 0.5)
    assert not should_ask(np.full(50, 0.02), False, 0.5)
    assert not should_ask(point, True, 0.5)


def test_choose_question():
    """Ask about a doubtful room when the prior favours it, else ask where the target is."""
    g = office(inaccessible=("kitchen",))
    b = g.uniform_belief()
    q = choose_question(b, g, doubtful_rooms=["kitchen"], room_prior=[0.1, 0.1, 0.7, 0.1])
    assert q == Question("accessible", "kitchen")
    assert choose_question(b, g, ["kitchen"], [0.5, 0.2, 0.1, 0.2]) == Question("where")
    assert choose_question(b, g) == Question("where")


def test_simulated_human_rates_and_wrong_answers():
    """Answer kinds follow the rates; wrong rooms are other rooms, drawn uniformly."""
    human = SimulatedHuman(HumanRates(0.6, 0.25, 0.15), np.random.default_rng(0), ROOMS)
    n = 4000
    kinds = Counter()
    wrong_rooms = Counter()
    for _ in range(n):
        a = human.answer(Question("where"), "lab")
        kind = "unknown" if a.unknown else ("correct" if a.room == "lab" else "wrong")
        kinds[kind] += 1
        if kind == "wrong":
            wrong_rooms[a.room] += 1
            assert a.correct is False
    assert kinds["correct"] / n == pytest.approx(0.6, abs=0.03)
    assert kinds["unknown"] / n == pytest.approx(0.25, abs=0.03)
    assert set(wrong_rooms) == {"office", "kitchen", "conference"}
    assert min(wrong_rooms.values()) > 0.2 * kinds["wrong"]


def test_accessibility_answers_and_absent_target():
    """Wrong accessibility answers invert the truth; for an absent target the truth is unknown."""
    always_wrong = SimulatedHuman(HumanRates(0.0, 0.0, 1.0), np.random.default_rng(1), ROOMS)
    a = always_wrong.answer(Question("accessible", "lab"), True)
    assert a.accessible is False and not a.unknown
    always_right = SimulatedHuman(HumanRates(1.0, 0.0, 0.0), np.random.default_rng(1), ROOMS)
    assert always_right.answer(Question("where"), None).unknown
    assert always_right.answer(Question("accessible", "lab"), False).accessible is False
    with pytest.raises(ValueError):
        HumanRates(0.5, 0.5, 0.5)
