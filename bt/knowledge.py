"""The mission's view of the KB: what the prior needs, and telling what the robot learns.

A thin adapter over :class:`reasoning.kb.KnowledgeBase`. The mission's KB step is one VS action
(or one question); the KB is advanced before facts learned by that action are told, so a newer
observation overrides inertia (rule 4). With a journal (``--kb FILE``) the KB starts from every
fact a previous mission committed and the mission's steps continue after them.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from reasoning.facts import holds_accessible, holds_in
from reasoning.kb import Conflict, KnowledgeBase
from robot.scenario import Scenario
from robot.world import World


@dataclass(frozen=True)
class KBFacts:
    """What one solve of the KB says at ``step`` that the prior and the search need."""

    step: int
    locations: dict[str, str]  # object -> room, target included when told
    absent: frozenset[tuple[str, str]]  # (class, room) from -holds(exists(C,R),step)
    inaccessible: frozenset[str]
    target_rooms: tuple[str, ...]  # rooms the KB places the target in (a human, a past mission)


class MissionKB:
    """The KB of one mission, for target ``target``."""

    def __init__(self, kb: KnowledgeBase, target: str, classes: dict[str, str]) -> None:
        self.kb = kb
        self.target = target
        self.classes = classes
        self.step = max(1, kb.current_step)
        self.closed_rooms_seen: set[str] = set()

    def advance(self) -> int:
        """Move to the next step. It is ground lazily, by the first fact told or query made at
        it: telling a fact about a new name at a step not yet ground needs no rebuild."""
        self.step += 1
        return self.step

    def snapshot(self) -> KBFacts:
        locations = self.kb.known_locations(self.step)
        target_room = locations.get(self.target)
        return KBFacts(
            step=self.step,
            locations=locations,
            absent=frozenset(self.kb.known_absent(self.step)),
            inaccessible=frozenset(self.kb.inaccessible_rooms(self.step)),
            target_rooms=(target_room,) if target_room else (),
        )

    def tell_location(self, obj: str, room: str, source: str, confidence: float) -> bool:
        """Tell ``holds(in(obj, room), step)`` unless the KB already says so; True if told."""
        if self.kb.known_locations(self.step).get(obj) == room:
            return False
        self.kb.tell(holds_in(obj, room, self.step), source=source, confidence=confidence)
        return True

    def tell_accessible(self, room: str, accessible: bool, source: str, confidence: float) -> None:
        """Tell ``holds(accessible(room), step)`` or its negation."""
        if not accessible and source == "sensor":
            self.closed_rooms_seen.add(room)
        atom = holds_accessible(room, self.step, negated=not accessible)
        self.kb.tell(atom, source=source, confidence=confidence)

    @property
    def revisions(self) -> int:
        return self.kb.revisions

    @property
    def conflicts(self) -> tuple[Conflict, ...]:
        return self.kb.conflicts

    def close(self) -> None:
        self.kb.close()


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
