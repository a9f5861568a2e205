"""Coarse to fine: the room plan a mission follows with ``--planner asp``.

:class:`RoomSearch` holds the plan of :func:`reasoning.rooms.plan_rooms` and says which room
the VS policy searches (its :attr:`current` room, the plan's first). It replans when the KB
revised (a door found closed, a human's answer, objects recognised: the mission regenerated its
prior) and when the current room's search ends. The search of a room ends when no look into it
teaches anything, or when its share of the belief falls below the move-on threshold
(docs/ARCHITECTURE.md, "Planning over rooms"):

    q_R / s_R < max_N q_N / leg(R → N)

``q`` a room's share of the belief, ``s_R`` the search time of the current room ``R``,
``leg(R → N)`` the time of driving from ``R`` to another room ``N`` (searched or not) and
searching it. It is the ratio rule the plan's order rests on (a room before another when its
mass per unit of time is the greater), applied to the room being searched as its share falls: a
look into ``R`` is worth less than a move once ``R``'s mass per unit of search time is the
smaller. When every room has been searched, the policy weighs the whole belief again.

Why the robot comes back to rooms it left (docs/ARCHITECTURE.md, "Planning over rooms"): the
tour leaves mass in every room, and the flat search after it drives back for it. The rules
derived to leave less behind (below the rest of the plan's rate of finding mass; ``N`` only the
rooms the plan still visits) were measured no better, so this one stays.

A human near (the step's draw of "Look for a human", :attr:`bt.human.Asking.near`) is told to
the planner. A room the KB knows closed is then in the plan with its share of the KB's room
prior (the belief holds no states there) and its door may be asked open; without a human it is
left to the end. When the plan's current room is entered through a door it asks open,
:meth:`ask_open` asks the human near to open it (the mission charges the question's time): the
simulated human opens it at the question model's rate of correct answers and says so, or
says "no" or "I do not know"; the answer is told to the KB, and the plan is remade on it. A
door is asked once. A plan that leaves a closed room to the end is remade when a human comes
near, and one whose current room needs a human is remade when none is near.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Protocol

import numpy as np

from asppomdp.settings import MissionSettings
from bt.human import Asking
from bt.knowledge import MissionKB
from bt.rooms import FloorRooms, rooms_problem
from pomdp.human import Question
from pomdp.search_state import SearchState
from pomdp.vs_pomdp import TimeModel
from reasoning.priors import Prior
from reasoning.rooms import START, RoomPlan, RoomsProblem, plan_rooms
from robot.backend import Backend
from robot.floorplan import FloorPlan
from robot.world import Target


class Mission(Protocol):
    """What the room search reads of :class:`bt.mission.Mission`."""

    @property
    def prior(self) -> Prior | None: ...
    @property
    def inaccessible(self) -> frozenset[str]: ...
    @property
    def human_queries(self) -> int: ...
    @property
    def search(self) -> SearchState: ...
    @property
    def plan(self) -> FloorPlan: ...
    @property
    def backend(self) -> Backend: ...
    @property
    def target(self) -> Target: ...
    @property
    def time_model(self) -> TimeModel: ...
    @property
    def asking(self) -> Asking: ...
    @property
    def kb(self) -> MissionKB: ...
    @property
    def config(self) -> MissionSettings: ...


# a look into the current room that gains less than this (nats) teaches nothing
MIN_GAIN_NATS = 1e-6


@dataclass(frozen=True)
class PlanRecord:
    """One plan as the trace records it."""

    step: int
    reason: str
    rooms: tuple[str, ...]
    asks: tuple[str, ...]
    deferred: tuple[str, ...]
    human_near: bool
    expected_cost: float
    optimal: bool
    conflicts: int  # the solver's work (its bound is on this, not on the clock)

    def as_json(self) -> dict[str, Any]:
        return {
            "step": self.step,
            "event": "plan",
            "reason": self.reason,
            "rooms": list(self.rooms),
            "current": self.rooms[0] if self.rooms and self.rooms[0] not in self.deferred else None,
            "asks": list(self.asks),
            "deferred": list(self.deferred),
            "human_near": self.human_near,
            "expected_cost": round(self.expected_cost, 4),
            "optimal": self.optimal,
            "conflicts": self.conflicts,
        }


class RoomSearch:
    """The room plan of one mission (see the module docstring)."""

    def __init__(
        self, plan: FloorPlan, conflicts: int | None = None, cells_per_look: float = 12.0
    ) -> None:
        self.floor = FloorRooms(plan)
        self.conflicts = conflicts  # the solver's bound (None: reasoning.rooms.conflict_budget)
        self.cells_per_look = cells_per_look
        self.searched: set[str] = set()
        self.plan: RoomPlan | None = None
        self.problem: RoomsProblem | None = None
        self._seen: tuple[int, frozenset[str], int] | None = None
        self.records: list[PlanRecord] = []
        # whether the plan was made with a human near, and the rooms a human was asked to open
        self.near = False
        self.requested: set[str] = set()

    @property
    def current(self) -> str | None:
        """The room being searched: the plan's first, or None (search the whole belief)."""
        return self.plan.order[0] if self.plan is not None and self.plan.order else None

    def _shares(self, m: Mission) -> dict[str, float]:
        rb = m.search.room_belief()
        return {r: float(p) for r, p in zip(m.search.grid.room_names, rb, strict=True)}

    def _revision(self, m: Mission) -> str | None:
        """Why the KB's view changed since the last plan, or None."""
        seen = (id(m.prior), m.inaccessible, m.human_queries)
        last, self._seen = self._seen, seen
        if last is None:
            return "start"
        if seen[2] != last[2]:
            return "human's answer"
        if seen[1] != last[1]:
            return "door found closed"
        if seen[0] != last[0]:
            return "KB revised"
        return None

    def _room_done(self, m: Mission) -> bool:
        """The current room's search ends: no look into it teaches anything, or its share
        fell below the move-on threshold."""
        room, plan, problem = self.current, self.plan, self.problem
        assert room is not None and plan is not None and problem is not None
        if room in m.inaccessible:
            return True
        belief = m.search.belief
        in_room = m.search.grid.state_room == m.search.grid.room_names.index(room)
        if not (belief[in_room] > 0).any():
            return True
        masked = belief * in_room
        gain = m.search.vs.info_gain(masked / masked.sum())
        gain = gain[~m.search.vs.taken] if m.search.vs.taken.any() else gain
        if gain.size == 0 or float(gain.max()) < MIN_GAIN_NATS:
            return True
        shares = self._shares(m)
        others = [n for n in shares if n != room and n not in m.inaccessible]
        best = max((shares[n] / self._leg(m, room, n) for n in others), default=0.0)
        return shares[room] < best * problem.search_units[room]

    def _leg(self, m: Mission, room: str, other: str) -> float:
        """The time of driving from the centre of ``room`` to ``other``'s and searching it."""
        f = self.floor
        cells = f.cells(f.centres[room], f.centres[other])
        search = f.search_units(other, m.time_model, self.cells_per_look)
        return cells * m.time_model.travel_cost + search if math.isfinite(cells) else math.inf

    def update(self, m: Mission, step: int) -> PlanRecord | None:
        """Replan if the KB revised or the current room's search ended (at KB step ``step``);
        the new plan's record, or None when the plan stands."""
        reason = self._revision(m)
        near = m.asking.near
        if reason is None and self.current is not None:
            if self._asked(m):
                reason = None if near else "no human near to ask"
            elif self._room_done(m):
                self.searched.add(self.current)
                reason = f"search of {self.current} ended"
        if reason is None and near and not self.near and self._askable_deferred(m):
            reason = "a human is near"
        if reason is None:
            return None
        left = [r for r in m.plan.rooms if r not in self.searched]
        if not left:
            self.plan = None
            return None
        start = m.backend.robot_cell()
        self.near = near
        self.problem = rooms_problem(
            self.floor,
            start,
            left,
            {m.target.name: self._masses(m, left)},
            closed_rooms=m.inaccessible,
            open_rooms=frozenset(self.requested) - m.inaccessible,
            human_near=near,
            asked_rooms=frozenset(self.requested),
            time_model=m.time_model,
            cells_per_look=self.cells_per_look,
        )
        if not any(k[0] == START for k in self.problem.travel_units):
            self.plan = None
            return None
        try:
            self.plan = plan_rooms(self.problem, self.conflicts)
        except ValueError:  # no room left that the robot can drive into
            self.plan = None
            return None
        record = PlanRecord(
            step=step,
            reason=reason,
            rooms=self.plan.rooms,
            asks=tuple(sorted(self.plan.asks)),
            deferred=self.plan.deferred,
            human_near=near,
            expected_cost=self.plan.expected_cost,
            optimal=self.plan.optimal,
            conflicts=self.plan.conflicts,
        )
        self.records.append(record)
        return record

    def _masses(self, m: Mission, rooms: list[str]) -> dict[str, float]:
        """The probability that the target is in each of ``rooms``: a closed room's share of
        the KB's room prior (the belief holds no states there), and the rest of the mass
        spread as the belief spreads it over the open rooms."""
        exists = 1.0 - m.search.p_absent
        shares = self._shares(m)
        prior = m.prior.dirichlet if m.prior is not None else None
        closed: dict[str, float] = {}
        if prior is not None:
            total = float(np.sum(prior))
            closed = {
                r: float(prior[i]) / total
                for i, r in enumerate(m.plan.rooms)
                if r in m.inaccessible and total > 0.0
            }
        rest = max(1.0 - sum(closed.values()), 0.0)
        return {r: exists * closed.get(r, rest * shares.get(r, 0.0)) for r in rooms}

    def _askable_deferred(self, m: Mission) -> bool:
        """Whether the plan leaves a closed room to the end that a human could be asked to open."""
        plan = self.plan
        return plan is not None and any(
            r in m.inaccessible and r not in self.requested for r in plan.deferred
        )

    def _asked(self, m: Mission) -> bool:
        """Whether the plan enters its current room through a closed door it asks a human to
        open."""
        room, plan = self.current, self.plan
        if room is None or plan is None or room not in m.inaccessible:
            return False
        return plan.entries.get(room) in plan.asks and room not in self.requested

    def room_to_ask(self, m: Mission) -> str | None:
        """The current room, when the plan asks a human near to open its door now."""
        return self.current if self._asked(m) and m.asking.near else None

    def ask_open(self, m: Mission, room: str) -> tuple[bool, dict[str, Any]]:
        """Ask the human near to open ``room``'s door (a question, at the question's cost: the
        mission charges it) and tell the KB the answer. The simulated human opens it when she
        answers as a correct "is it accessible?" answer would once it is open (the question
        model's rates), and says so; otherwise the door stays closed and she says "no" or "I do
        not know". Whether a fact was told, and the question's event."""
        assert self.plan is not None
        self.requested.add(room)
        q = Question("accessible", room)
        a = m.asking.human.answer(q, True)
        if a.accessible:
            m.backend.set_door(room, True)
        c = m.config
        told, event = m.asking.take_in(
            m.kb, a, m.search.room_belief(), c.human_confidence, c.fixed_kb
        )
        event["request"] = "open"
        event["door"] = self.plan.entries.get(room)
        return told, event
