"""How the KB reads answer sets: the tell's conflict check answers the horizon when the program
has one answer set, rule files with choices get cautious consequences, controls are freed."""

from __future__ import annotations

import gc
import weakref
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest

from reasoning.facts import holds_exists, holds_in
from reasoning.hierarchy import ClassHierarchy
from reasoning.kb import KnowledgeBase

ROOMS = ("lab", "office", "kitchen")
HIERARCHY = ClassHierarchy.from_mapping({"electronics": ["printer", "scanner"]})
OBJECTS = {"printer1": "printer", "printer2": "printer", "scanner1": "scanner"}


class SolveSpy:
    """Counts the solve calls of a KB's current clingo control."""

    def __init__(self, kb: KnowledgeBase, monkeypatch: pytest.MonkeyPatch) -> None:
        self.calls = 0
        ctl = kb._program.control.ctl
        real = ctl.solve

        def spy(*args: Any, **kwargs: Any) -> Any:
            self.calls += 1
            return real(*args, **kwargs)

        monkeypatch.setattr(ctl, "solve", spy)


def test_tell_then_read_at_the_horizon_solves_once(monkeypatch: pytest.MonkeyPatch) -> None:
    """Without rule files the tell's conflict check is the only solve a prior needs: its model
    is the answer set, and the horizon's locations, absences and closed rooms are read from
    it. Another kind of fluent, or another step, costs one more solve. (The per-step program's
    control; test_kb_rolling.py counts the rolling program's.)"""
    kb = KnowledgeBase(ROOMS, OBJECTS, HIERARCHY, steps=3, tellable=["printer1"], rolling=False)
    kb.tell(holds_in("printer1", "lab", 1))
    spy = SolveSpy(kb, monkeypatch)
    kb.tell(holds_in("printer1", "office", 4))  # a new step
    assert kb.known_locations(4) == {"printer1": "office"}
    assert kb.known_absent(4) == set()
    assert kb.inaccessible_rooms(4) == set()
    assert spy.calls == 1
    assert kb.known_present(4) == {("printer", "office"), ("electronics", "office")}
    assert spy.calls == 2
    assert kb.accessible_rooms(4) == set() and kb.known_present(4)  # read along: no solve
    assert spy.calls == 2
    assert kb.known_locations(3) == {"printer1": "lab"}  # another step: one more solve
    assert spy.calls == 3


def test_horizon_read_after_a_conflict_is_the_resolved_answer_set() -> None:
    """The check that ends conflict resolution is what the next read at the horizon sees."""
    kb = KnowledgeBase(ROOMS, OBJECTS, HIERARCHY, steps=2, tellable=["printer1"])
    (conflict,) = kb.tell(holds_in("printer1", "lab", 2), holds_in("printer1", "office", 2))
    assert conflict.retracted.text == "holds(in(printer1,lab),2)"
    assert kb.known_locations(2) == {"printer1": "office"}
    assert kb.known_locations() == kb.known_locations(2)


def test_reads_match_a_fresh_solve() -> None:
    """What the tell's check recorded equals what a solve for the step alone reads."""
    kb = KnowledgeBase(ROOMS, OBJECTS, HIERARCHY, steps=4, tellable=["printer2"])
    kb.tell(holds_in("printer1", "lab", 1))
    kb.tell(holds_exists("printer", "kitchen", 3, negated=True))
    kb.tell(holds_in("printer2", "office", 4))
    recorded = dict(kb._step_truth)
    assert set(recorded) == {4}
    assert set(recorded[4]) == {("in", True), ("exists", False), ("accessible", False)}
    assert recorded[4][("in", True)] == {("printer1", "lab"), ("printer2", "office")}
    assert ("printer", "kitchen") in recorded[4][("exists", False)]
    kb._changed()
    assert kb._fluents_at(4, "in", True) == sorted(recorded[4][("in", True)])
    fresh = kb._step_truth[4]
    assert {k: fresh[k] for k in recorded[4]} == recorded[4]


@pytest.fixture
def choice_rules(tmp_path: Path) -> Iterator[Path]:
    """A rule file with a choice: printer2 is in the office or in the kitchen, every step."""
    path = tmp_path / "choice.lp"
    path.write_text(
        "#program step(t).\n"
        "1 { holds(in(printer2, office), t); holds(in(printer2, kitchen), t) } 1.\n"
    )
    yield path


def test_rule_file_with_a_choice_gets_cautious_consequences(
    choice_rules: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """With a choice rule one model is not the answer: the KB reads what every answer set
    holds (printer2 is in no room for sure, but not in the lab), not the check's model."""
    kb = KnowledgeBase(
        ROOMS,
        OBJECTS,
        HIERARCHY,
        rule_files=[choice_rules],
        steps=2,
        tellable=["printer1", "printer2"],
    )
    spy = SolveSpy(kb, monkeypatch)
    kb.tell(holds_in("printer1", "lab", 2))
    assert kb._step_truth == {}  # the check's model was not taken for the answer set
    assert kb.known_locations(2) == {"printer1": "lab"}
    assert spy.calls == 2  # the check, then the cautious consequences
    atoms = kb.answer_set(2)
    assert "-holds(in(printer2,lab),2)" in atoms
    assert "holds(in(printer2,office),2)" not in atoms
    assert "holds(in(printer2,kitchen),2)" not in atoms
    assert "holds(exists(printer,lab),2)" in atoms


def test_a_dropped_kb_frees_its_control_without_the_cyclic_gc() -> None:
    """No reference cycle through the clingo logger: dropping the KB frees its control at once
    (not in whatever code runs when the cyclic garbage collector next triggers)."""
    kb = KnowledgeBase(ROOMS, OBJECTS, HIERARCHY, steps=2)
    kb.tell(holds_in("printer1", "lab", 1))
    ref = weakref.ref(kb._program.control.ctl)
    enabled = gc.isenabled()
    gc.disable()
    try:
        del kb
        assert ref() is None
    finally:
        if enabled:
            gc.enable()
