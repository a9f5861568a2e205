"""Multi-shot solving: a new step grounds only itself; retracting and re-telling ground nothing.

The per-step program's (``rolling=False``); tests/reasoning/test_kb_rolling.py has the rolling
program's, which grounds no step at all."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import clingo
import pytest

from reasoning.facts import holds_accessible, holds_in
from reasoning.hierarchy import ClassHierarchy
from reasoning.kb import KnowledgeBase

HIERARCHY = ClassHierarchy.from_mapping({"electronics": ["printer", "scanner"]})
OBJECTS = {"o": "printer", "p": "printer", "s": "scanner"}


class GroundSpy:
    """Records the parts of every ground call of a KB's clingo control."""

    def __init__(self, kb: KnowledgeBase, monkeypatch: pytest.MonkeyPatch) -> None:
        self.calls: list[list[tuple[str, str]]] = []
        self.controls: list[clingo.Control] = []
        control = kb._program.control
        real = control.ground

        def spy(parts: Sequence[tuple[str, Sequence[clingo.Symbol]]]) -> Any:
            self.calls.append([(n, ",".join(map(str, a))) for n, a in parts])
            self.controls.append(control.ctl)
            return real(list(parts))

        monkeypatch.setattr(control, "ground", spy)

    def parts(self) -> list[tuple[str, str]]:
        return [p for call in self.calls for p in call]


def test_new_step_grounds_only_that_step(monkeypatch: pytest.MonkeyPatch) -> None:
    """Telling a fact at step 6 after step 5 grounds step(6) with that fact's external only."""
    kb = KnowledgeBase(["lab", "office"], OBJECTS, HIERARCHY, rolling=False)
    kb.tell(holds_in("o", "lab", 5))
    spy = GroundSpy(kb, monkeypatch)
    kb.tell(holds_in("o", "office", 6))
    assert spy.parts() == [("fact_in", "o,office,6"), ("step", "6")]
    assert kb.known_locations(6) == {"o": "office"}


def test_retraction_and_telling_at_ground_steps_ground_nothing(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    """Retracting a fact, or telling one at a ground step for a tellable name, grounds nothing."""
    kb = KnowledgeBase(
        ["lab", "office"], OBJECTS, HIERARCHY, rolling=False, steps=4, tellable=["o"]
    )
    kb.tell(holds_in("o", "lab", 1))
    control = kb._program.control.ctl
    spy = GroundSpy(kb, monkeypatch)
    kb.tell(holds_in("o", "office", 3))
    kb.tell(holds_accessible("lab", 2, negated=True))
    kb.retract(holds_in("o", "office", 3))
    assert spy.calls == []
    assert kb._program.control.ctl is control
    assert kb.known_locations(4) == {"o": "lab"}
    assert kb.inaccessible_rooms(4) == {"lab"}


def test_facts_at_new_steps_need_no_tellable_name(monkeypatch: pytest.MonkeyPatch) -> None:
    """A first fact about an object at a new step is grounded with its step, no rebuild."""
    kb = KnowledgeBase(["lab", "office"], OBJECTS, HIERARCHY, rolling=False, steps=2)
    control = kb._program.control.ctl
    spy = GroundSpy(kb, monkeypatch)
    kb.tell(holds_in("p", "lab", 3))
    assert spy.parts() == [("fact_in", "p,lab,3"), ("step", "3")]
    assert kb._program.control.ctl is control
    assert kb.known_locations(3) == {"p": "lab"}


def test_new_name_at_a_ground_step_rebuilds_with_the_same_facts() -> None:
    """A fact about an untellable object at an already ground step rebuilds, keeping every fact,
    and makes the object tellable."""
    kb = KnowledgeBase(["lab", "office"], OBJECTS, HIERARCHY, rolling=False, steps=1)
    kb.tell(holds_in("o", "lab", 4))
    kb.tell(holds_accessible("office", 2, negated=True))
    before = kb._program.control.ctl
    kb.tell(holds_in("p", "office", 2))
    assert kb._program.control.ctl is not before
    assert "p" in kb._program.tellable_objects
    assert kb.known_locations(4) == {"o": "lab", "p": "office"}
    assert kb.inaccessible_rooms(4) == {"office"}
    assert len(kb.facts) == 3


def test_answer_sets_match_a_from_scratch_kb() -> None:
    """Facts told step by step give the answer set of one KB told them all at once."""
    facts = [
        holds_in("o", "lab", 1),
        holds_in("p", "office", 2),
        holds_accessible("lab", 3, negated=True),
        holds_in("o", "office", 4),
        holds_in("s", "lab", 5),
    ]
    stepwise = KnowledgeBase(["lab", "office"], OBJECTS, HIERARCHY, rolling=False)
    for f in facts:
        stepwise.tell(f)
    stepwise.retract(holds_in("p", "office", 2))
    at_once = KnowledgeBase(["lab", "office"], OBJECTS, HIERARCHY, rolling=False, steps=5)
    at_once.tell(*[f for f in facts if f != holds_in("p", "office", 2)])
    assert sorted(stepwise.answer_set()) == sorted(at_once.answer_set())
