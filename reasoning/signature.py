"""The ASP signature of ``reasoning/asp/kb.lp``: every predicate and ``#program`` part that Python
names when it speaks to clingo, in one table.

:mod:`reasoning.facts` builds and checks told atoms from :data:`FLUENTS`,
:mod:`reasoning.kbprogram` and :mod:`reasoning.kbrolling` ground the parts named here,
:mod:`reasoning.kbatoms` and :mod:`reasoning.kbcontrol` read the atoms named here, and
:mod:`reasoning.kb` maps a told fact to its external through :data:`TOLD`. Nothing else spells a
predicate of the encoding. ``tests/reasoning/test_signature.py`` reads kb.lp and checks that its
``#program`` parts, ``#external`` declarations and predicates are exactly the table's.
"""

from __future__ import annotations

from dataclasses import dataclass

#: ``holds(F, I)`` and ``-holds(F, I)``: a fluent literal at a step.
HOLDS = "holds"
#: ``step(t)``: the atom of a ground step, and the ``#program step(t)`` part of its rules.
STEP = "step"

#: Fluent name -> the sorts of its arguments (each argument a constant of that sort).
FLUENTS: dict[str, tuple[str, ...]] = {
    "in": ("object", "room"),
    "exists": ("class", "room"),
    "accessible": ("room",),
}
FLUENT_ARITY: dict[str, int] = {name: len(sorts) for name, sorts in FLUENTS.items()}

#: A kind of fluent literal: (fluent name, positive?).
Kind = tuple[str, bool]
KINDS: frozenset[Kind] = frozenset((name, pos) for name in FLUENTS for pos in (True, False))

#: Static part -> its arity; each part grounds the one fact of the same name (``is/2`` too,
#: for ``object(o, c)``). Ground once, before any step.
STATIC_PARTS: dict[str, int] = {"room": 1, "class": 1, "object": 2, "subclass": 2}
#: The static atoms those parts define (the sorts, ``is/2`` and ``subclass/2``).
STATIC_PREDICATES = frozenset({"room", "class", "object", "is", "subclass"})


@dataclass(frozen=True)
class Told:
    """How a told fact enters the program: the external ``told_*`` atom (the fluent's arguments
    and the step) and the part that declares it when it is known before its step is ground."""

    external: str
    part: str


#: (fluent, negated) -> its told external and that external's part.
TOLD: dict[tuple[str, bool], Told] = {
    (name, negated): Told(
        f"told_{'not_' if negated else ''}{name}", f"fact_{'not_' if negated else ''}{name}"
    )
    for name in FLUENTS
    for negated in (False, True)
}
#: External name -> the part declaring it.
TOLD_PART: dict[str, str] = {t.external: t.part for t in TOLD.values()}

#: Sort -> the part that makes a name of it tellable at ground steps (externals at every step).
TELLABLE_PARTS: dict[str, str] = {"object": "tellable_object", "class": "tellable_class"}
#: Fluent -> the sort of the argument that makes a fact about it tellable (``in`` facts need a
#: tellable object, ``exists`` facts a tellable class; ``accessible`` has externals for every
#: room at every step).
TELLABLE_BY: dict[str, str] = {"in": "object", "exists": "class"}

#: Inertia's own atoms: ``observed(exists(C,R), I)`` (a told positive persists),
#: ``observed_not(in(O,R), I)`` (a told "not here" persists).
OBSERVED = "observed"
OBSERVED_NOT = "observed_not"

#: Predicate of an atom a window carries from the step before it -> the part that grounds it
#: (``-holds`` is ``holds`` with a classical negation).
CARRY_PARTS: dict[str, str] = {
    "holds": "carry_holds",
    "-holds": "carry_not_holds",
    OBSERVED: "carry_observed",
    OBSERVED_NOT: "carry_observed_not",
}
#: The parts declaring every atom a window could carry as an external, at one step (the rolling
#: program's: :class:`reasoning.kbrolling.RollingProgram`): locations and doors, and what told
#: absences, presences and "not here" facts leave.
ROLLING_CARRY = "rolling_carry"
ROLLING_CARRY_TOLD = "rolling_carry_told"
#: The told facts a history of located objects and doors holds (a plain rolling program's).
PLAIN_TOLD: frozenset[tuple[str, bool]] = frozenset(
    {("in", False), ("accessible", False), ("accessible", True)}
)
#: What the inertia rules look back at: (carried predicate, the fluent kind it applies to).
CARRIED_KINDS: tuple[tuple[str, Kind], ...] = (
    ("holds", ("in", True)),
    ("holds", ("accessible", True)),
    ("-holds", ("accessible", False)),
    ("-holds", ("exists", False)),
    (OBSERVED, ("exists", True)),
    (OBSERVED_NOT, ("in", True)),
)

#: Predicates of kb.lp that are machinery, not beliefs: left out of the KB's answer sets.
INTERNAL_PREDICATES = frozenset(
    {t.external for t in TOLD.values()} | {OBSERVED, OBSERVED_NOT} | set(TELLABLE_PARTS.values())
)


def part_arities() -> dict[str, int]:
    """Every ``#program`` part of kb.lp Python grounds -> its number of parameters."""
    parts = {"base": 0, STEP: 1, **STATIC_PARTS}
    parts.update({t.part: FLUENT_ARITY[name] + 1 for (name, _), t in TOLD.items()})
    parts.update({part: 1 for part in TELLABLE_PARTS.values()})
    parts.update({part: 2 for part in CARRY_PARTS.values()})
    parts[ROLLING_CARRY] = parts[ROLLING_CARRY_TOLD] = 1
    return parts
