"""The reasons of a prior (DESIGN 5, Priors): each room's weight and the told facts it rests on.

A room's weight is its Beta mean ``p(E_k|B) = α'_k / (α'_k + β_k)`` (eqn ``betaP``), the one
number of the prior that depends on room ``k``'s evidence alone (the Dirichlet mean shares its
denominator with every room). A told fact is a *reason* for room ``k`` only if taking it away
changes ``α_k`` or ``β_k``: the KB is solved with that fact's external assumed false
(:meth:`reasoning.kb.KnowledgeBase.fluents_without`: clingo assumptions, nothing retracted or
journaled) and Postulates 1-3 are computed again on what the answer set then holds. So a fact
that is not cited changes no room's evidence when taken away, and one whose atom another told
fact also supports (a sighting repeated, an older location that a newer one overrides) is cited
by neither alone. docs/ARCHITECTURE.md ("Why a reason is necessary") says why this follows the
Postulates' arithmetic.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import clingo

from reasoning.conflicts import ToldFact
from reasoning.facts import check_atom
from reasoning.hierarchy import ClassHierarchy
from reasoning.kb import KnowledgeBase
from reasoning.kbatoms import StepAtom
from reasoning.priors import Prior, PriorConfig, compute_prior
from reasoning.signature import Kind

__all__ = ["Reason", "RoomReasons", "prior_from_fluents", "prior_reasons"]

DEFAULT_CONFIG = PriorConfig()
#: A change of α_k or β_k smaller than this is rounding (ψ is ≥ ξ / Π W, far above it).
TOLERANCE = 1e-9
#: The fluent kinds a prior reads (known locations and known absences), and "not here" facts,
#: read for the atoms a reason rests on.
PRIOR_KINDS: frozenset[Kind] = frozenset({("in", True), ("exists", False)})
READ_KINDS: frozenset[Kind] = PRIOR_KINDS | {("in", False)}


@dataclass(frozen=True)
class Reason:
    """One told fact a room's weight rests on: taking it away gives ``weight_without``."""

    kind: str  # known location, human answer, recognised object, revision, absence, closed door
    text: str
    atoms: tuple[str, ...]  # the answer set's atoms of the room at the prior's step it supports
    fact: str  # the told atom
    source: str
    step: int
    confidence: float
    alpha_without: float
    beta_without: float
    weight_without: float

    def to_json(self) -> dict[str, Any]:
        return {
            "kind": self.kind,
            "text": self.text,
            "atoms": list(self.atoms),
            "source": {
                "fact": self.fact,
                "source": self.source,
                "step": self.step,
                "confidence": self.confidence,
            },
            "alpha_without": self.alpha_without,
            "beta_without": self.beta_without,
            "weight_without": self.weight_without,
        }


@dataclass(frozen=True)
class RoomReasons:
    """One room of the prior: its weight ``p(E_k|B)``, ``α_k``, ``β_k``, the Dirichlet mean, and
    the told facts that are necessary for them."""

    room: str
    weight: float
    alpha: float
    beta: float
    dirichlet: float
    reasons: tuple[Reason, ...]

    def to_json(self) -> dict[str, Any]:
        return {
            "room": self.room,
            "weight": self.weight,
            "alpha": self.alpha,
            "beta": self.beta,
            "dirichlet": self.dirichlet,
            "reasons": [r.to_json() for r in self.reasons],
        }


def prior_from_fluents(
    fluents: Iterable[StepAtom],
    target: str,
    target_class: str,
    hierarchy: ClassHierarchy,
    rooms: Sequence[str],
    classes: Mapping[str, str],
    config: PriorConfig = DEFAULT_CONFIG,
) -> Prior:
    """Postulates 1-3 over the fluent literals of one step, as the mission computes them
    (:meth:`bt.knowledge.MissionKB.prior`): the target's own told room is a human's answer."""
    found = list(fluents)
    locations = {a[0]: a[1] for name, a, pos in found if name == "in" and pos}
    absent = [(a[0], a[1]) for name, a, pos in found if name == "exists" and not pos]
    human = (locations[target],) if target in locations else ()
    return compute_prior(
        target,
        target_class,
        hierarchy,
        rooms,
        locations,
        classes,
        absent=absent,
        human_rooms=human,
        config=config,
    )


def _kind(fact: ToldFact, target: str, earlier_rooms: Mapping[str, set[str]]) -> str:
    fl = check_atom(fact.atom)
    if fl.name == "accessible":
        return "closed door" if fl.negated else "open door"
    if fl.name == "exists":
        return "absence" if fl.negated else "presence"
    obj, room = fl.args
    if fl.negated:
        return "not here"
    if fact.source == "human":
        return "human answer"
    if earlier_rooms.get(obj, set()) - {room}:
        return "revision"
    if fact.source == "sensor":
        return "recognised object"
    return "known location" if obj != target else "target's known location"


def _atom_text(step: int) -> Any:
    def text(a: StepAtom) -> str:
        name, args, pos = a
        return f"{'' if pos else '-'}holds({name}({','.join(args)}),{step})"

    return text


def _sentence(
    kind: str,
    fact: ToldFact,
    room: str,
    d_alpha: float,
    d_beta: float,
    weight: float,
    without: float,
) -> str:
    said = f"{fact.source}, step {fact.step}, confidence {fact.confidence:.2f}"
    head = {
        "human answer": f"A human said {fact.atom.arguments[0].arguments[0]} is in {room}",
        "recognised object": f"The robot recognised {_obj(fact)} in {_room(fact)}",
        "revision": f"{_obj(fact)} was seen in {_room(fact)}, no longer where it was known",
        "known location": f"{_obj(fact)} is known to be in {_room(fact)}",
        "target's known location": f"The target is known to be in {_room(fact)}",
        "absence": f"No {_obj(fact)} is in {_room(fact)}",
        "not here": f"{_obj(fact)} is not in {_room(fact)}",
    }.get(kind, f"{fact.atom} is told")
    change = []
    if abs(d_alpha) > TOLERANCE:
        change.append(f"{'adds' if d_alpha > 0 else 'takes'} {abs(d_alpha):.3f} "
                      f"{'to' if d_alpha > 0 else 'from'} α_{room}")  # fmt: skip
    if abs(d_beta) > TOLERANCE:
        change.append(f"{'adds' if d_beta > 0 else 'takes'} {abs(d_beta):.3f} "
                      f"{'to' if d_beta > 0 else 'from'} β_{room}")  # fmt: skip
    return (
        f"{head} ({said}): it {' and '.join(change)}; without it p(E_{room}|B) would be "
        f"{without:.3f}, not {weight:.3f}."
    )


def _obj(fact: ToldFact) -> str:
    return str(fact.atom.arguments[0].arguments[0])


def _room(fact: ToldFact) -> str:
    return str(fact.atom.arguments[0].arguments[-1])


def prior_reasons(
    kb: KnowledgeBase,
    target: str,
    target_class: str,
    hierarchy: ClassHierarchy,
    rooms: Sequence[str],
    classes: Mapping[str, str],
    step: int | None = None,
    config: PriorConfig = DEFAULT_CONFIG,
) -> tuple[Prior, list[RoomReasons]]:
    """The prior of ``target`` at ``step`` (default the KB's current step) and each room's
    weight with its necessary reasons: one solve per told fact of the steps up to ``step``."""
    at = kb.current_step if step is None else step
    rooms = tuple(rooms)

    def prior_without(removed: Sequence[clingo.Symbol]) -> tuple[Prior, set[StepAtom]] | None:
        found = kb.fluents_without(removed, at, READ_KINDS)
        if found is None:
            return None
        prior = prior_from_fluents(found, target, target_class, hierarchy, rooms, classes, config)
        return prior, found

    base = prior_without(())
    if base is None:
        raise ValueError("the KB has no answer set")
    prior, base_atoms = base
    by_atom: dict[clingo.Symbol, list[ToldFact]] = {}
    for f in kb.facts:
        if f.step <= at:
            by_atom.setdefault(f.atom, []).append(f)
    earlier: dict[str, set[str]] = {}
    reasons: dict[str, list[Reason]] = {r: [] for r in rooms}
    text = _atom_text(at)
    for sym, reports in sorted(by_atom.items(), key=lambda kv: kv[1][0].seq):
        fact = max(reports, key=lambda f: (f.confidence, -f.seq))
        kind = _kind(fact, target, earlier)
        fl = check_atom(sym)
        if fl.name == "in" and not fl.negated:
            earlier.setdefault(fl.args[0], set()).add(fl.args[1])
        other = prior_without([sym])
        if other is None:
            continue
        without, atoms = other
        changed = sorted(base_atoms - atoms)  # what the answer set holds because of it
        for k, room in enumerate(rooms):
            d_alpha = float(prior.alpha[k] - without.alpha[k])
            d_beta = float(prior.beta[k] - without.beta[k])
            if abs(d_alpha) <= TOLERANCE and abs(d_beta) <= TOLERANCE:
                continue  # sums of the same ψ in another order differ by rounding only
            weight, w_without = float(prior.p_exists_room[k]), float(without.p_exists_room[k])
            here = tuple(text(a) for a in changed if a[1][-1] == room)
            reasons[room].append(
                Reason(
                    kind,
                    _sentence(kind, fact, room, d_alpha, d_beta, weight, w_without),
                    here,
                    str(sym),
                    fact.source,
                    fact.step,
                    fact.confidence,
                    float(without.alpha[k]),
                    float(without.beta[k]),
                    w_without,
                )
            )
    rows = [
        RoomReasons(
            room,
            float(prior.p_exists_room[k]),
            float(prior.alpha[k]),
            float(prior.beta[k]),
            float(prior.dirichlet[k]),
            tuple(reasons[room]),
        )
        for k, room in enumerate(rooms)
    ]
    return prior, rows
