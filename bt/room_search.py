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
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Protocol

from bt.rooms import FloorRooms, rooms_problem
from pomdp.search_state import SearchState
from pomdp.vs_pomdp import TimeModel
from reasoning.rooms import START, RoomPlan, RoomsProblem, plan_rooms
from robot.backend import Backend
from robot.floorplan import FloorPlan
from robot.world import Target


class Mission(Protocol):
    """What the room search reads of :class:`bt.mission.Mission`."""

    @property
    def prior(self) -> object: ...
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


# a look into the current room that gains less than this (nats) teaches nothing
MIN_GAIN_NATS = 1e-6


@dataclass(frozen=True)
class PlanRecord:
    """One plan as the trace records it."""

    step: int
    reason: str
    rooms: tuple[str, ...]
    asks: tuple[str, ...]
    expected_cost: float
    optimal: bool
    solve_ms: float

    def as_json(self) -> dict[str, Any]:
        return {
            "step": self.step,
            "event": "plan",
            "reason": self.reason,
            "rooms": list(self.rooms),
            "current": self.rooms[0] if self.rooms else None,
            "asks": list(self.asks),
            "expected_cost": round(self.expected_cost, 4),
            "optimal": self.optimal,
            "solve_ms": round(self.solve_ms, 2),
        }


class RoomSearch:
    """The room plan of one mission (see the module docstring)."""

    def __init__(
        self, plan: FloorPlan, time_limit_s: float = 0.06, cells_per_look: float = 12.0
    ) -> None:
        self.floor = FloorRooms(plan)
        self.time_limit_s = time_limit_s
        self.cells_per_look = cells_per_look
        self.searched: set[str] = set()
        self.plan: RoomPlan | None = None
        self.problem: RoomsProblem | None = None
        self._seen: tuple[int, frozenset[str], int] | None = None
        self.records: list[PlanRecord] = []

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
        if seen[1] != last[1]:
            return "door found closed"
        if seen[2] != last[2]:
            return "human's answer"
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
        if reason is None and self.current is not None and self._room_done(m):
            self.searched.add(self.current)
            reason = f"search of {self.current} ended"
        if reason is None:
            return None
        shares = self._shares(m)
        left = [r for r in m.plan.rooms if r not in self.searched and r not in m.inaccessible]
        if not left:
            self.plan = None
            return None
        exists = 1.0 - m.search.p_absent
        start = m.backend.robot_cell()
        self.problem = rooms_problem(
            self.floor,
            start,
            left,
            {m.target.name: {r: exists * shares.get(r, 0.0) for r in left}},
            closed_rooms=m.inaccessible,
            time_model=m.time_model,
            cells_per_look=self.cells_per_look,
        )
        if not any(k[0] == START for k in self.problem.travel_units):
            self.plan = None
            return None
        try:
            self.plan = plan_rooms(self.problem, self.time_limit_s)
        except ValueError:  # no room left that the robot can drive into
            self.plan = None
            return None
        record = PlanRecord(
            step=step,
            reason=reason,
            rooms=self.plan.rooms,
            asks=tuple(sorted(self.plan.asks)),
            expected_cost=self.plan.expected_cost,
            optimal=self.plan.optimal,
            solve_ms=self.plan.solve_s * 1e3,
        )
        self.records.append(record)
        return record
