"""The reasons of a prior on the paper's printer1 example (DESIGN 5's worked example)."""

from __future__ import annotations

import math

import pytest

from reasoning.facts import holds_in
from reasoning.kb import KnowledgeBase
from reasoning.reasons import RoomReasons, prior_reasons
from tests.strategies import OFFICE_HIERARCHY, OFFICE_ROOMS

LAB = {f"printer{i}": "printer" for i in range(1, 6)}
LAB |= {f"scanner{i}": "scanner" for i in range(1, 5)}
LAB |= {f"laptop{i}": "laptop" for i in range(1, 3)}
OBJECTS = {**LAB, "printer_t": "printer"}


def rows(kb: KnowledgeBase, step: int | None = None) -> dict[str, RoomReasons]:
    _, out = prior_reasons(
        kb, "printer_t", "printer", OFFICE_HIERARCHY, OFFICE_ROOMS, OBJECTS, step
    )
    return {r.room: r for r in out}


def known_lab() -> KnowledgeBase:
    kb = KnowledgeBase(OFFICE_ROOMS, OBJECTS, OFFICE_HIERARCHY, tellable=["printer_t"])
    kb.tell(*[holds_in(o, "lab", 1) for o in LAB], source="initial")
    return kb


def test_without_knowledge_every_room_has_the_smoothed_weight_and_no_reason() -> None:
    """Nothing told: p(E_k|B) = λ / (λ + λ_β) = 1/3 in every room, and no reason."""
    kb = KnowledgeBase(OFFICE_ROOMS, OBJECTS, OFFICE_HIERARCHY, steps=1)
    for row in rows(kb).values():
        assert row.weight == pytest.approx(1 / 3) and row.alpha == 0.0
        assert row.reasons == ()


def test_with_knowledge_each_lab_object_is_a_reason() -> None:
    """Five printers, four scanners, two laptops in the lab: each is cited for the lab, with the
    change of ψ its removal makes (ln 5 - ln 4; (ln 4 - ln 3) / 4; ln 2 / 12); no other room
    has a reason."""
    by_room = rows(known_lab())
    lab = by_room["lab"]
    assert lab.alpha == pytest.approx(2.609437912 + 0.596573590 + 0.141095598)
    assert {r.fact for r in lab.reasons} == {f"holds(in({o},lab),1)" for o in LAB}
    delta = {r.fact.split("(")[2].split(",")[0]: lab.alpha - r.alpha_without for r in lab.reasons}
    assert delta["printer1"] == pytest.approx(math.log(5) - math.log(4))
    assert delta["scanner1"] == pytest.approx((math.log(4) - math.log(3)) / 4)
    assert delta["laptop1"] == pytest.approx(math.log(2) / 12)
    printer1 = next(r for r in lab.reasons if r.fact == "holds(in(printer1,lab),1)")
    assert printer1.kind == "known location" and printer1.source == "initial"
    assert printer1.atoms == ("holds(in(printer1,lab),1)",)
    assert "printer1 is known to be in lab (initial, step 1, confidence 1.00)" in printer1.text
    assert all(by_room[r].reasons == () for r in OFFICE_ROOMS if r != "lab")


def test_the_new_statement_about_printer1_is_the_reason_and_the_old_one_is_not() -> None:
    """The paper's holds(in(printer1,office),2): at step 2 it is cited for both the lab (one
    printer fewer) and the office (ψ = 1); the step-1 fact, overridden, is cited nowhere."""
    kb = known_lab()
    kb.tell(holds_in("printer1", "office", 2), source="sensor", confidence=0.9)
    by_room = rows(kb, 2)
    new = "holds(in(printer1,office),2)"
    (office,) = by_room["office"].reasons
    assert office.fact == new and office.kind == "revision"
    assert by_room["office"].alpha - office.alpha_without == pytest.approx(1.0)
    lab_new = next(r for r in by_room["lab"].reasons if r.fact == new)
    assert lab_new.alpha_without - by_room["lab"].alpha == pytest.approx(math.log(5) - math.log(4))
    assert "-holds(in(printer1,lab),2)" in lab_new.atoms
    assert "takes" in lab_new.text
    cited = {r.fact for row in by_room.values() for r in row.reasons}
    assert "holds(in(printer1,lab),1)" not in cited
