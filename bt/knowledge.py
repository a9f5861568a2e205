"""The mission's view of the KB: what the prior needs, and telling what the robot learns.

A thin adapter over :class:`reasoning.kb.KnowledgeBase`. What one action (or one question)
teaches the robot is collected and told in one transaction at a new KB step, so a newer
observation overrides inertia (rule 4) and the KB is solved once per batch, not once per fact.
Actions that teach nothing add no step: the KB's steps count revisions, which keeps the ground
program (and every solve) as small as the mission's history allows. With a journal
(``--kb FILE``) the KB starts from every fact a previous mission committed and the mission's
steps continue after them.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from dataclasses import dataclass
from pathlib import Path

import clingo
import numpy as np

from asppomdp.grid import Cell
from reasoning.conflicts import ToldFact
from reasoning.facts import holds_accessible, holds_in
from reasoning.hierarchy import ClassHierarchy
from reasoning.kb import Conflict, KnowledgeBase, Report
from reasoning.priors import Prior, compute_prior
from robot.backend import SeenObject
from robot.scenario.load import Scenario
from robot.world import World


@dataclass(frozen=True)
class KBFacts:
    """What one solve of the KB says at ``step`` that the prior and the search need."""

    step: int
    locations: dict[str, str]  # object -> room, target included when told
    absent: frozenset[tuple[str, str]]  # (class, room) from -holds(exists(C,R),step)
    inaccessible: frozenset[str]
    target_rooms: tuple[str, ...]  # rooms the KB places the target in (a human, a past mission)


@dataclass(frozen=True)
class _Pending:
    kind: str  # "in" or "accessible"
    args: tuple[str, ...]
    negated: bool
    source: str
    confidence: float

    def symbol(self, step: int) -> clingo.Symbol:
        if self.kind == "in":
            return holds_in(self.args[0], self.args[1], step, negated=self.negated)
        return holds_accessible(self.args[0], step, negated=self.negated)


class MissionKB:
    """The KB of one mission, for target ``target``: what the mission tells it is queued and
    told in batches (:meth:`flush`); what the KB holds is read through the methods below."""

    def __init__(self, kb: KnowledgeBase, target: str, classes: dict[str, str]) -> None:
        self._kb = kb
        self.target = target
        self.classes = classes
        self.step = max(1, kb.current_step)
        self.closed_rooms_seen: set[str] = set()
        self._pending: list[_Pending] = []
        self._believed: dict[str, str] = kb.known_locations(self.step)

    def advance(self) -> int:
        """Start a new batch: facts told from now on go to the next step (if there are any)."""
        self.flush()
        return self.step

    def flush(self) -> list[Conflict]:
        """Tell the pending facts at a new step, in one transaction."""
        if not self._pending:
            return []
        self.step += 1
        reports = [Report(p.symbol(self.step), p.source, p.confidence) for p in self._pending]
        self._pending = []
        return self._kb.tell(*reports)

    def snapshot(self) -> KBFacts:
        self.flush()
        locations = self._kb.known_locations(self.step)
        self._believed = dict(locations)
        target_room = locations.get(self.target)
        return KBFacts(
            step=self.step,
            locations=locations,
            absent=frozenset(self._kb.known_absent(self.step)),
            inaccessible=frozenset(self._kb.inaccessible_rooms(self.step)),
            target_rooms=(target_room,) if target_room else (),
        )

    def believed_location(self, obj: str) -> str | None:
        """Where the KB (with what is pending) places ``obj``, without solving."""
        return self._believed.get(obj)

    def tell_location(self, obj: str, room: str, source: str, confidence: float) -> bool:
        """Queue ``holds(in(obj, room), I)`` unless the KB already says so; True if queued."""
        if self._believed.get(obj) == room:
            return False
        self._believed[obj] = room
        self._pending.append(_Pending("in", (obj, room), False, source, confidence))
        return True

    def tell_seen(
        self,
        seen: Iterable[SeenObject],
        room_of: Callable[[Cell], str | None],
        rng: np.random.Generator,
    ) -> bool:
        """Queue the rooms of the objects a look recognised, each kept with its confidence
        (drawn with the sensing stream); True if one was queued."""
        told = False
        for obj in seen:
            if rng.random() < obj.confidence:
                room = room_of(obj.cell)
                if room is not None and self.tell_location(
                    obj.name, room, "sensor", obj.confidence
                ):
                    told = True
        return told

    def tell_door_closed(self, room: str) -> None:
        """The robot found ``room``'s door closed: told at a new step, with full confidence."""
        self.advance()
        self.tell_accessible(room, False, "sensor", 1.0)

    def tell_accessible(self, room: str, accessible: bool, source: str, confidence: float) -> None:
        """Queue ``holds(accessible(room), I)`` or its negation."""
        if not accessible and source == "sensor":
            self.closed_rooms_seen.add(room)
        self._pending.append(_Pending("accessible", (room,), not accessible, source, confidence))

    def prior(
        self,
        facts: KBFacts,
        target_class: str,
        hierarchy: ClassHierarchy,
        rooms: tuple[str, ...],
        target: str | None = None,
    ) -> Prior:
        """Postulates 1-3 over what ``facts`` say, for ``target`` (by default this mission's
        first): one snapshot serves every target of a mission."""
        if target is None or target == self.target:
            target, human_rooms = self.target, facts.target_rooms
        else:
            room = facts.locations.get(target)
            human_rooms = (room,) if room else ()
        return compute_prior(
            target,
            target_class,
            hierarchy,
            rooms,
            facts.locations,
            self.classes,
            absent=facts.absent,
            human_rooms=human_rooms,
        )

    @property
    def revisions(self) -> int:
        """The KB's revisions, and one for the pending batch if there is one."""
        return self._kb.revisions + (1 if self._pending else 0)

    @property
    def told_revisions(self) -> int:
        """The tell and retract calls that changed the KB (the pending batch not counted)."""
        return self._kb.revisions

    @property
    def conflicts(self) -> tuple[Conflict, ...]:
        return self._kb.conflicts

    @property
    def facts(self) -> tuple[ToldFact, ...]:
        """The told facts (reports) in force, oldest first; the pending ones not yet."""
        return self._kb.facts

    @property
    def current_step(self) -> int:
        """The KB's last ground step (:attr:`step` once the pending facts are told)."""
        return self._kb.current_step

    def known_locations(self, step: int | None = None) -> dict[str, str]:
        """Object -> room as the KB holds it at ``step`` (default its last step)."""
        return self._kb.known_locations(step)

    def holds(self, atom: clingo.Symbol | str) -> bool | None:
        """True if the KB's answer set holds ``atom``, False if its complement, None if neither."""
        return self._kb.holds(atom)

    def answer_set(self, step: int | None = None) -> frozenset[str]:
        """The KB's answer set up to ``step`` (default its last step), as strings."""
        return self._kb.answer_set(step)

    def journal_record(self) -> dict[str, object] | None:
        """The journal this mission started from and where it stood then (the outcome's
        ``kb_journal``, DESIGN 11: ``file``, its absolute path, and :class:`JournalStart`'s
        fields), or None without one."""
        start, journal = self._kb.journal_start, self._kb.journal
        if start is None or journal is None:
            return None
        return {"file": str(journal.path.resolve()), **start.document()}

    def close(self) -> None:
        self.flush()
        self._kb.close()


def world_objects(world: World) -> dict[str, str]:
    """Object -> primary class for every object of the world and every target (absent ones too)."""
    objects = {o.name: o.cls for o in world.objects}
    for t in world.targets:
        objects.setdefault(t.name, t.cls)
    return objects


def build_kb(scenario: Scenario, world: World, journal: str | Path | None) -> KnowledgeBase:
    """The KB of ``world``: statics, the known objects' rooms at step 1, the scenario's facts
    and rule files, and (with ``journal``) what earlier missions committed."""
    known = {name: world.object(name).room for name in sorted(world.known)}
    return KnowledgeBase.from_facts(
        world.floorplan.rooms,
        world_objects(world),
        world.hierarchy,
        known_locations=known,
        extra_facts=scenario.knowledge.facts,
        rule_files=scenario.knowledge.rules,
        journal_path=journal,
        tellable=[t.name for t in world.targets],
    )


def open_mission_kb(scenario: Scenario, world: World, journal: str | Path | None) -> MissionKB:
    kb = build_kb(scenario, world, journal)
    return MissionKB(kb, world.target.name, world_objects(world))


def world_prior(
    scenario: Scenario, world: World, journal: str | Path | None
) -> tuple[KBFacts, Prior]:
    """The KB's facts at its current step and the prior they give ``world.target``."""
    mkb = open_mission_kb(scenario, world, journal)
    try:
        facts = mkb.snapshot()
        t = world.target
        return facts, mkb.prior(facts, t.cls, world.hierarchy, world.floorplan.rooms)
    finally:
        mkb.close()
