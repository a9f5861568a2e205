"""Why an atom is in the KB's answer set or not: the paper's climb-stairs default and its KB."""

from __future__ import annotations

from pathlib import Path

import clingo
import pytest

from asppomdp.errors import KBError
from reasoning.explain import AtomExplanation, explain_atom, parse_explained_atom
from reasoning.facts import holds_in
from reasoning.hierarchy import ClassHierarchy
from reasoning.kb import KnowledgeBase

RULES = Path(__file__).parent / "data" / "climbstairs.lp"
HIERARCHY = ClassHierarchy.from_mapping({"electronics": ["printer", "scanner"]})


def climbstairs_kb() -> KnowledgeBase:
    kb = KnowledgeBase(["lab", "office"], {"printer1": "printer"}, HIERARCHY, rule_files=[RULES])
    kb.tell(holds_in("printer1", "lab", 1), source="initial")
    kb.tell(holds_in("printer1", "office", 3), source="sensor", confidence=0.8)
    return kb


def explain(kb: KnowledgeBase, text: str) -> AtomExplanation:
    return explain_atom(kb.model(), kb.rule_files, parse_explained_atom(text), kb.facts)


def test_peoplebot_cannot_climb_by_the_default() -> None:
    """-clmbstair(peoplebot) holds by the default, robot(peoplebot) from wheeled(peoplebot)."""
    e = explain(climbstairs_kb(), "-clmbstair(peoplebot)")
    assert e.holds
    (use,) = e.rules
    assert use.kind == "default" and use.where == "climbstairs.lp:6"
    assert ("robot(peoplebot)", True) in use.body
    assert ("not ab(d_clmbstair(peoplebot))", True) in use.body
    (robot,) = use.because
    assert robot.atom == "robot(peoplebot)"
    assert robot.rules[0].because[0].rules[0].kind == "fact"  # wheeled(peoplebot).
    assert "wheeled(peoplebot)" in "\n".join(e.lines())


def test_nothing_derived_for_nao() -> None:
    """Nothing about nao's stairs: no rule has clmbstair/1 as head, and the default's body fails
    at its exception ab(d_clmbstair(nao))."""
    kb = climbstairs_kb()
    positive = explain(kb, "clmbstair(nao)")
    assert not positive.holds and positive.rules == []
    assert "no rule applies" in positive.text
    negative = explain(kb, "-clmbstair(nao)")
    assert not negative.holds
    (use,) = negative.rules
    assert use.kind == "default"
    assert use.failed == "not ab(d_clmbstair(nao))"
    assert use.failed_because == "ab(d_clmbstair(nao)) holds"


def test_a_told_fact_and_its_inertia() -> None:
    """holds(in(printer1,lab),2) holds by inertia from the initial fact told at step 1; at step 3
    a sensor placed printer1 in the office, so rule (3) derives -holds(in(printer1,lab),3)."""
    kb = climbstairs_kb()
    e = explain(kb, "holds(in(printer1,lab),2)")
    assert e.holds and e.rules[0].where == "kb.lp:142"
    (told,) = [b for b in e.rules[0].because if b.atom == "holds(in(printer1,lab),1)"]
    assert told.rules[0].because[0].told[0].source == "initial"
    moved = explain(kb, "-holds(in(printer1,lab),3)")
    assert moved.holds
    assert ("holds(in(printer1,office),3)", True) in moved.rules[0].body
    sensor = moved.rules[0].because[-1].rules[0].because[0]
    assert "sensor, step 3, confidence 0.80" in sensor.text
    gone = explain(kb, "holds(in(printer1,lab),3)")
    assert not gone.holds
    inertia = next(u for u in gone.rules if u.where == "kb.lp:142")
    assert inertia.failed_because == "-holds(in(printer1,lab),3) holds"


def test_explained_atom_is_a_term_not_program_text() -> None:
    """Program text, variables and non-atoms are refused by clingo's term parser."""
    for text in ["a. b :- c", "X", "1", "p(", '"s"']:
        with pytest.raises(KBError):
            parse_explained_atom(text)
    assert parse_explained_atom("-clmbstair(nao)") == clingo.Function(
        "clmbstair", [clingo.Function("nao")], False
    )
