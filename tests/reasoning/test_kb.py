"""Answer-set tests of the KB: the paper's examples, inertia, negative facts, multi-shot."""

from __future__ import annotations

from pathlib import Path

import pytest

from asppomdp.errors import KBError
from reasoning.facts import holds_accessible, holds_exists, holds_in
from reasoning.hierarchy import ClassHierarchy
from reasoning.kb import KnowledgeBase

DATA = Path(__file__).parent / "data"
ROOMS = ("lab", "office", "kitchen")
HIERARCHY = ClassHierarchy.from_mapping(
    {"electronics": ["imaging", "computing"], "imaging": ["printer", "scanner"]}
)
OBJECTS = {"printer1": "printer", "printer2": "printer", "scanner1": "scanner"}


def make_kb(**kwargs: object) -> KnowledgeBase:
    return KnowledgeBase(ROOMS, OBJECTS, HIERARCHY, **kwargs)  # type: ignore[arg-type]


def at(kb: KnowledgeBase, step: int) -> list[str]:
    """The holds/-holds atoms of one step, sorted."""
    return sorted(a for a in kb.answer_set(step) if "holds(" in a and a.endswith(f",{step})"))


def paper_kb(with_new_fact: bool) -> KnowledgeBase:
    """The paper's program: step(1..2), is(printer1, printer), holds(in(printer1, lab), 1)."""
    kb = KnowledgeBase(["lab", "office"], {"printer1": "printer"}, HIERARCHY, steps=2)
    kb.tell(holds_in("printer1", "lab", 1), source="initial")
    if with_new_fact:
        kb.tell(holds_in("printer1", "office", 2))
    return kb


def test_paper_example_with_new_fact() -> None:
    """With holds(in(printer1,office),2): not in the lab, and a printer exists in the office."""
    atoms = paper_kb(with_new_fact=True).answer_set(2)
    assert "-holds(in(printer1,lab),2)" in atoms
    assert "holds(exists(printer,office),2)" in atoms
    assert "holds(in(printer1,lab),2)" not in atoms
    assert "holds(exists(printer,lab),2)" not in atoms


def test_paper_example_without_new_fact() -> None:
    """Without the new fact, inertia (rule 4) keeps printer1 and a printer in the lab at step 2."""
    kb = paper_kb(with_new_fact=False)
    assert at(kb, 2) == sorted(
        [
            "holds(in(printer1,lab),2)",
            "-holds(in(printer1,office),2)",
            "holds(exists(printer,lab),2)",
            "holds(exists(imaging,lab),2)",
            "holds(exists(electronics,lab),2)",
        ]
    )


def test_paper_example_full_answer_set_with_new_fact() -> None:
    """The whole answer set at step 2 with the new fact, statics included, compared as a set."""
    kb = paper_kb(with_new_fact=True)
    assert sorted(kb.answer_set(2)) == sorted(
        [
            "room(lab)",
            "room(office)",
            "object(printer1)",
            "is(printer1,printer)",
            "class(electronics)",
            "class(imaging)",
            "class(computing)",
            "class(printer)",
            "class(scanner)",
            "subclass(imaging,electronics)",
            "subclass(computing,electronics)",
            "subclass(printer,imaging)",
            "subclass(scanner,imaging)",
            "step(1)",
            "step(2)",
            "holds(in(printer1,lab),1)",
            "-holds(in(printer1,office),1)",
            "holds(exists(printer,lab),1)",
            "holds(exists(imaging,lab),1)",
            "holds(exists(electronics,lab),1)",
            "holds(in(printer1,office),2)",
            "-holds(in(printer1,lab),2)",
            "holds(exists(printer,office),2)",
            "holds(exists(imaging,office),2)",
            "holds(exists(electronics,office),2)",
        ]
    )


def test_climbstairs_default_from_rule_file() -> None:
    """The paper's weak-exception default: -clmbstair(peoplebot), and nothing about nao."""
    kb = make_kb(rule_files=[DATA / "climbstairs.lp"])
    atoms = kb.answer_set()
    assert "-clmbstair(peoplebot)" in atoms
    assert "clmbstair(nao)" not in atoms
    assert "-clmbstair(nao)" not in atoms
    assert "ab(d_clmbstair(nao))" in atoms


def test_rule_file_with_syntax_error_names_the_file() -> None:
    """A rule file clingo cannot parse is refused with a KBError naming it."""
    with pytest.raises(KBError, match=r"broken\.lp"):
        make_kb(rule_files=[DATA / "broken.lp"])


def test_rule_file_with_script_is_refused(tmp_path: Path) -> None:
    """A rule file embedding a #script is refused: rule files are encodings only."""
    bad = tmp_path / "script.lp"
    bad.write_text("#script (python)\nimport os\n#end.\n")
    with pytest.raises(KBError, match="#script"):
        make_kb(rule_files=[bad])


def test_missing_rule_file_is_refused(tmp_path: Path) -> None:
    """A rule file that does not exist is a KBError naming it."""
    with pytest.raises(KBError, match=r"nope\.lp"):
        make_kb(rule_files=[tmp_path / "nope.lp"])


def test_rule_file_step_part_is_grounded_each_step(tmp_path: Path) -> None:
    """A user `#program step(t).` part is grounded with every new step, holds/2 atoms in view."""
    rules = tmp_path / "seen.lp"
    rules.write_text("#program step(t).\nseen(O, t) :- holds(in(O, R), t), room(R).\n")
    kb = make_kb(rule_files=[rules])
    kb.tell(holds_in("printer1", "lab", 2))
    kb.advance(4)
    assert {a for a in kb.answer_set() if a.startswith("seen(")} == {
        "seen(printer1,2)",
        "seen(printer1,3)",
        "seen(printer1,4)",
    }


def test_exists_goes_up_the_hierarchy() -> None:
    """Rules (1) and (2): an object in a room means its class and every ancestor exist there."""
    kb = make_kb()
    kb.tell(holds_in("scanner1", "kitchen", 1))
    assert kb.known_present(1) == {
        ("scanner", "kitchen"),
        ("imaging", "kitchen"),
        ("electronics", "kitchen"),
    }


def test_location_is_unique() -> None:
    """Rule (3): an object in one room is known not to be in each other room."""
    kb = make_kb()
    kb.tell(holds_in("printer1", "lab", 1))
    assert kb.holds("-holds(in(printer1,office),1)") is True
    assert kb.holds("-holds(in(printer1,kitchen),1)") is True
    assert kb.holds("holds(in(printer2,lab),1)") is None


def test_newer_observation_overrides_inertia() -> None:
    """Seen in the office at step 5, printer1 is in the office from then on, in the lab before."""
    kb = make_kb()
    kb.tell(holds_in("printer1", "lab", 1))
    kb.tell(holds_in("printer1", "office", 5))
    kb.advance(7)
    assert [kb.known_locations(i)["printer1"] for i in range(1, 8)] == ["lab"] * 4 + ["office"] * 3
    assert kb.conflicts == ()


def test_retraction_restores_inertia() -> None:
    """Retracting the newer fact lets inertia carry the older location forward again."""
    kb = make_kb()
    kb.tell(holds_in("printer1", "lab", 1))
    kb.tell(holds_in("printer1", "office", 3))
    assert kb.known_locations(4) == {"printer1": "office"}
    assert kb.retract(holds_in("printer1", "office", 3), reason="misread") is True
    assert kb.known_locations(4) == {"printer1": "lab"}
    assert kb.retract(holds_in("printer1", "office", 3)) is False


def test_negative_exists_persists_and_overrides_in_inertia() -> None:
    """Looking in the lab and seeing no printer removes printer1 from the lab and persists."""
    kb = make_kb()
    kb.tell(holds_in("printer1", "lab", 1))
    kb.tell(holds_exists("printer", "lab", 3, negated=True))
    kb.advance(5)
    assert kb.known_locations(2) == {"printer1": "lab"}
    assert kb.known_locations(3) == {}
    assert kb.known_locations(5) == {}
    assert ("printer", "lab") in kb.known_absent(5)
    assert kb.holds("-holds(in(printer1,lab),5)") is True
    assert kb.conflicts == ()


def test_negative_exists_goes_down_the_hierarchy() -> None:
    """No imaging device in the kitchen means no printer and no scanner there either."""
    kb = make_kb()
    kb.tell(holds_exists("imaging", "kitchen", 2, negated=True))
    assert kb.known_absent(2) == {
        ("imaging", "kitchen"),
        ("printer", "kitchen"),
        ("scanner", "kitchen"),
    }


def test_object_seen_after_negative_exists_wins() -> None:
    """A printer seen in the lab after "no printer in the lab" overrides the negative's inertia."""
    kb = make_kb()
    kb.tell(holds_exists("printer", "lab", 2, negated=True))
    kb.tell(holds_in("printer2", "lab", 4))
    assert ("printer", "lab") in kb.known_absent(3)
    assert ("printer", "lab") not in kb.known_absent(4)
    assert kb.known_locations(4) == {"printer2": "lab"}


def test_told_positive_exists_persists() -> None:
    """A told holds(exists(C,R),I) (a human's word) persists by inertia until contradicted."""
    kb = make_kb()
    kb.tell(holds_exists("scanner", "office", 1), source="human")
    kb.tell(holds_exists("scanner", "office", 4, negated=True))
    kb.advance(5)
    assert ("scanner", "office") in kb.known_present(3)
    assert ("scanner", "office") not in kb.known_present(4)
    assert ("scanner", "office") in kb.known_absent(5)


@pytest.mark.parametrize("first_negated", [False, True])
def test_accessible_inertia_both_ways(first_negated: bool) -> None:
    """accessible and -accessible both persist until the opposite is told."""
    kb = make_kb()
    kb.tell(holds_accessible("kitchen", 1, negated=first_negated))
    kb.tell(holds_accessible("kitchen", 4, negated=not first_negated))
    kb.advance(6)
    first = [("kitchen" in kb.inaccessible_rooms(i)) for i in range(1, 4)]
    later = [("kitchen" in kb.inaccessible_rooms(i)) for i in range(4, 7)]
    assert first == [first_negated] * 3
    assert later == [not first_negated] * 3
    assert kb.accessible_rooms(6) == (set() if not first_negated else {"kitchen"})


def test_answer_set_at_an_earlier_step_leaves_later_steps_out() -> None:
    """answer_set(step) holds no holds/step atoms past that step."""
    kb = make_kb()
    kb.tell(holds_in("printer1", "lab", 1))
    kb.advance(3)
    atoms = kb.answer_set(1)
    assert "step(1)" in atoms and "step(2)" not in atoms
    assert not any(a.endswith(",2)") or a.endswith(",3)") for a in atoms)


@pytest.mark.parametrize(
    "name",
    ["Printer 1", "lab)", "printer1), x :- not x", "Lab", "", "1abc", "not"],
)
def test_invalid_names_are_refused(name: str) -> None:
    """A name that is not an ASP constant is refused before anything reaches clingo."""
    with pytest.raises(KBError):
        holds_in(name, "lab", 1)
    with pytest.raises(KBError):
        KnowledgeBase([name], {}, HIERARCHY)


def test_unknown_names_are_refused() -> None:
    """A fact about an object or room the KB does not have is a KBError naming it."""
    kb = make_kb()
    with pytest.raises(KBError, match="unknown object 'printer9'"):
        kb.tell(holds_in("printer9", "lab", 1))
    with pytest.raises(KBError, match="unknown room 'garage'"):
        kb.tell(holds_accessible("garage", 1))


def test_bad_confidence_and_source_are_refused() -> None:
    """Confidence outside [0, 1] and an empty source are refused."""
    kb = make_kb()
    with pytest.raises(KBError, match="confidence"):
        kb.tell(holds_in("printer1", "lab", 1), confidence=1.5)
    with pytest.raises(KBError, match="source"):
        kb.tell(holds_in("printer1", "lab", 1), source="")


def test_telling_a_fact_twice_adds_a_report_only() -> None:
    """Re-telling a fact in force records a second report but is no revision of the answer set."""
    kb = make_kb()
    kb.tell(holds_in("printer1", "lab", 1), source="sensor")
    before = (kb.answer_set(), kb.revisions)
    assert kb.tell(holds_in("printer1", "lab", 1), source="human", confidence=0.8) == []
    assert (kb.answer_set(), kb.revisions) == before
    assert [(f.text, f.source) for f in kb.facts] == [
        ("holds(in(printer1,lab),1)", "sensor"),
        ("holds(in(printer1,lab),1)", "human"),
    ]


def test_from_facts_builds_initial_knowledge() -> None:
    """from_facts tells known locations at step 1 and extra facts, with revisions at 0."""
    kb = KnowledgeBase.from_facts(
        ROOMS,
        OBJECTS,
        HIERARCHY,
        known_locations={"printer1": "lab", "scanner1": "office"},
        extra_facts=["-holds(accessible(kitchen),1)"],
    )
    assert kb.known_locations(1) == {"printer1": "lab", "scanner1": "office"}
    assert kb.inaccessible_rooms(1) == {"kitchen"}
    assert kb.revisions == 0
    assert {f.source for f in kb.facts} == {"initial", "scenario"}
