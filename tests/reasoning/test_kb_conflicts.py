"""Conflicts: contradicting told facts are resolved by confidence, then recency, and recorded."""

from __future__ import annotations

from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from reasoning.facts import holds_accessible, holds_exists, holds_in
from reasoning.hierarchy import ClassHierarchy
from reasoning.kb import KnowledgeBase, Report

ROOMS = ("lab", "office", "kitchen")
HIERARCHY = ClassHierarchy.from_mapping({"electronics": ["printer", "scanner"]})
OBJECTS = {"o": "printer", "p": "printer", "s": "scanner"}


def make_kb() -> KnowledgeBase:
    return KnowledgeBase(ROOMS, OBJECTS, HIERARCHY)


def test_human_kitchen_against_sensor_lab_same_step() -> None:
    """A human says kitchen, a sensor says lab at one step: the more confident sensor wins."""
    kb = make_kb()
    assert kb.tell(holds_in("o", "kitchen", 3), source="human", confidence=0.7) == []
    conflicts = kb.tell(holds_in("o", "lab", 3), source="sensor", confidence=0.9)
    assert len(conflicts) == 1
    (c,) = conflicts
    assert c.step == 3
    assert c.retracted.text == "holds(in(o,kitchen),3)"
    assert c.retracted.source == "human"
    assert [k.text for k in c.kept] == ["holds(in(o,lab),3)"]
    assert "lower confidence" in c.reason
    assert kb.known_locations(3) == {"o": "lab"}
    assert kb.conflicts == (c,)
    assert c.to_json()["retracted"]["atom"] == "holds(in(o,kitchen),3)"


def test_less_confident_newcomer_loses() -> None:
    """A new fact less confident than the one it contradicts is the one retracted."""
    kb = make_kb()
    kb.tell(holds_in("o", "lab", 3), source="sensor", confidence=0.9)
    (c,) = kb.tell(holds_in("o", "kitchen", 3), source="human", confidence=0.5)
    assert c.retracted.text == "holds(in(o,kitchen),3)"
    assert kb.known_locations(3) == {"o": "lab"}
    assert [f.text for f in kb.facts] == ["holds(in(o,lab),3)"]


def test_equal_confidence_keeps_the_newer() -> None:
    """With equal confidence the newer fact is kept."""
    kb = make_kb()
    kb.tell(holds_in("o", "kitchen", 2))
    (c,) = kb.tell(holds_in("o", "lab", 2))
    assert c.retracted.text == "holds(in(o,kitchen),2)"
    assert "equal confidence, older" in c.reason
    assert kb.known_locations(2) == {"o": "lab"}


@pytest.mark.parametrize(
    ("first", "second"),
    [
        (holds_accessible("lab", 4), holds_accessible("lab", 4, negated=True)),
        (holds_in("o", "lab", 2), holds_in("o", "lab", 2, negated=True)),
        (holds_in("o", "lab", 2), holds_exists("printer", "lab", 2, negated=True)),
        (holds_in("s", "lab", 2), holds_exists("electronics", "lab", 2, negated=True)),
        (holds_exists("printer", "lab", 2), holds_exists("printer", "lab", 2, negated=True)),
    ],
    ids=["accessible", "in", "in-vs-no-class", "in-vs-no-ancestor", "exists"],
)
def test_holds_against_minus_holds_is_a_conflict(first: object, second: object) -> None:
    """holds and -holds of one fluent (directly or through the rules) at one step conflict."""
    kb = make_kb()
    kb.tell(first, confidence=0.4)  # type: ignore[arg-type]
    (c,) = kb.tell(second, confidence=0.8)  # type: ignore[arg-type]
    assert c.retracted.atom == first
    assert [k.atom for k in c.kept] == [second]
    assert kb.answer_set()  # the mission goes on: there is an answer set


def test_facts_at_different_steps_do_not_conflict() -> None:
    """A fact at a later step overrides inertia instead of conflicting."""
    kb = make_kb()
    kb.tell(holds_in("o", "kitchen", 2), confidence=1.0)
    assert kb.tell(holds_in("o", "lab", 3), confidence=0.1) == []


def test_unrelated_facts_are_not_retracted() -> None:
    """Only a minimal contradicting set is considered: other facts at the step stay."""
    kb = make_kb()
    kb.tell(holds_in("p", "office", 3), holds_accessible("lab", 3))
    kb.tell(holds_in("o", "kitchen", 3), confidence=0.3)
    (c,) = kb.tell(holds_in("o", "lab", 3), confidence=0.6)
    assert c.retracted.text == "holds(in(o,kitchen),3)"
    assert len(c.kept) == 1
    assert {f.text for f in kb.facts} == {
        "holds(in(p,office),3)",
        "holds(accessible(lab),3)",
        "holds(in(o,lab),3)",
    }


def test_conflict_within_one_batch() -> None:
    """Two contradicting facts told together are resolved in that one call."""
    kb = make_kb()
    conflicts = kb.tell(holds_in("o", "kitchen", 1), holds_in("o", "office", 1))
    assert len(conflicts) == 1
    assert conflicts[0].retracted.text == "holds(in(o,kitchen),1)"


def test_rule_file_constraint_makes_a_one_fact_conflict(tmp_path: Path) -> None:
    """A fact the user's rules forbid on its own is retracted with an empty kept set."""
    rules = tmp_path / "nolab.lp"
    rules.write_text(":- holds(in(O, lab), I).\n")
    kb = KnowledgeBase(ROOMS, OBJECTS, HIERARCHY, rule_files=[rules])
    (c,) = kb.tell(holds_in("o", "lab", 1))
    assert c.kept == ()
    assert "has no answer set with the rules" in c.reason
    assert kb.facts == ()


@settings(max_examples=25, deadline=None)
@given(
    st.lists(
        st.tuples(st.sampled_from(ROOMS), st.sampled_from([0.2, 0.5, 0.9])),
        min_size=1,
        max_size=5,
    )
)
def test_one_room_survives_any_sequence_of_reports(reports: list[tuple[str, float]]) -> None:
    """After any reports of o's room at one step, one survives: the most confident, then newest."""
    kb = make_kb()
    for room, confidence in reports:
        kb.tell(holds_in("o", room, 1), confidence=confidence)
    best = max(range(len(reports)), key=lambda i: (reports[i][1], i))
    assert kb.known_locations(1) == {"o": reports[best][0]}
    assert {f.text for f in kb.facts} == {f"holds(in(o,{reports[best][0]}),1)"}


def test_one_tell_mixes_reports_with_their_own_provenance() -> None:
    """``tell`` takes atoms (told with its source and confidence) and Reports (with their own)
    in one transaction; in the conflict between them the human's weaker report loses."""
    kb = make_kb()
    (conflict,) = kb.tell(
        Report(holds_in("o", "kitchen", 2), "human", 0.6),
        "holds(in(o,office),2)",
        source="sensor",
        confidence=0.9,
    )
    assert (conflict.retracted.source, conflict.retracted.confidence) == ("human", 0.6)
    assert [(f.text, f.source, f.confidence) for f in kb.facts] == [
        ("holds(in(o,office),2)", "sensor", 0.9)
    ]
    assert kb.revisions == 1
