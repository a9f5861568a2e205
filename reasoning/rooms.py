"""The order in which to search the rooms: clingo's optimisation over a coarse domain.

The coarse level of the search (docs/ARCHITECTURE.md, "Planning over rooms").

The encoding is ``reasoning/asp/rooms.lp``. Its inputs are a :class:`RoomsProblem`, typed:
rooms, doors and names are clingo strings, times and probabilities integers (scaled by
:data:`TIME_SCALE` and :data:`MASS_SCALE`), each grounded as a parameterised ``#program`` part,
so no input ever becomes program text. The caller builds the problem from the floor plan, the
KB and the belief (``bt/rooms.py``); this module knows neither.

The plan minimises the expected time to decide (:func:`expected_cost`): for each undecided
target, the sum over rooms of the probability that it is there (and so in no earlier room)
times the time at which that room's search ends, plus the probability that it is found in none
of them times the time of declaring absence after the last room. The solve is anytime: it stops
after a budget of solver conflicts (:func:`conflict_budget`) and keeps the best plan found
(:attr:`RoomPlan.optimal` says whether it was proved best). The budget counts the solver's work,
not the clock's, so a plan does not depend on how loaded the machine is (same seed, same run).

Multi-shot does not pay here: every replan changes the belief, and with it every weight of the
objective, so each solve grounds a fresh control (a few tens of ground rules per room pair).
"""

from __future__ import annotations

import math
import time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Literal

import clingo

ENCODING = Path(__file__).parent / "asp" / "rooms.lp"
START = "start"  # the place the robot plans from (a clingo constant; rooms are strings)
TIME_SCALE = 10  # a time unit is 10 integer steps in the encoding's weights
MASS_SCALE = 10_000  # a probability of 1 is 10 000
# the solver's work bound per plan on a floor of BUDGET_ROOMS rooms to search, in conflicts
# (benchmarks/rooms_planner.py measures its time); see conflict_budget
CONFLICTS = 100
BUDGET_ROOMS = 30
MAX_CONFLICTS = 2000
DoorState = Literal["open", "closed", "unknown"]


@dataclass(frozen=True)
class RoomDoor:
    """A door ``name`` opening ``room`` onto the hallway, as the KB knows it; a closed door is
    ``askable`` unless a human was already asked to open it (and did not)."""

    name: str
    room: str
    state: DoorState = "unknown"
    askable: bool = True


@dataclass(frozen=True)
class RoomsProblem:
    """What the planner needs, in time units and probabilities.

    - ``rooms``: the rooms to search, each with ``search_units`` (its search time);
    - ``doors``: every door of those rooms;
    - ``travel_units[(place, door)]``: from ``place`` (:data:`START` or a room) through ``door``
      to the room it opens; a missing pair cannot be driven;
    - ``mass[target][room]``: the probability that undecided ``target`` is in ``room``; the rest
      of 1 is its probability of being in no room to search;
    - ``human_near``: a human can be asked to open a closed, askable door, at
      ``question_units``;
    - ``absence_units``: the time of declaring a target absent after the last room.
    """

    rooms: tuple[str, ...]
    search_units: Mapping[str, float]
    doors: tuple[RoomDoor, ...]
    travel_units: Mapping[tuple[str, str], float]
    mass: Mapping[str, Mapping[str, float]]
    human_near: bool = False
    question_units: float = 2.0
    absence_units: float = 0.0

    def __post_init__(self) -> None:
        if len(set(self.rooms)) != len(self.rooms):
            raise ValueError("rooms: a room is listed twice")
        for r in self.rooms:
            if not self.search_units.get(r, -1.0) >= 0.0:
                raise ValueError(f"search_units: room {r!r} has no non-negative search time")
        names = [d.name for d in self.doors]
        if len(set(names)) != len(names):
            raise ValueError("doors: a door is listed twice")
        for d in self.doors:
            if d.room not in self.rooms:
                raise ValueError(f"doors: door {d.name!r} opens {d.room!r}, not a room to search")
            if d.state not in ("open", "closed", "unknown"):
                raise ValueError(f"doors: door {d.name!r} has state {d.state!r}")
        for (place, door), t in self.travel_units.items():
            if (place != START and place not in self.rooms) or door not in names:
                raise ValueError(f"travel_units: ({place!r}, {door!r}) names no place and door")
            if not (math.isfinite(t) and t >= 0.0):
                raise ValueError(f"travel_units: ({place!r}, {door!r}) is {t}")
        for g, by_room in self.mass.items():
            for r, p in by_room.items():
                if r not in self.rooms or not 0.0 <= p <= 1.0 + 1e-9:
                    raise ValueError(f"mass: {g!r} in {r!r} is {p}")
            if sum(by_room.values()) > 1.0 + 1e-6:
                raise ValueError(f"mass: {g!r} sums to more than 1")

    def door(self, name: str) -> RoomDoor:
        return next(d for d in self.doors if d.name == name)


@dataclass(frozen=True)
class RoomPlan:
    """A plan: ``order`` the rooms to search, entered through ``entries[room]``; ``asks`` the
    closed doors a human is asked to open; ``deferred`` the rooms no usable door leads into,
    left to the end. ``expected_cost`` is :func:`expected_cost` of the plan, in time units;
    ``models`` and ``conflicts`` the solver's plans found and conflicts spent."""

    order: tuple[str, ...]
    entries: Mapping[str, str]
    asks: frozenset[str]
    deferred: tuple[str, ...]
    expected_cost: float
    optimal: bool
    models: int
    conflicts: int
    solve_s: float = field(compare=False)

    @property
    def rooms(self) -> tuple[str, ...]:
        """Every room, in the order planned: the searched ones, then the deferred."""
        return self.order + self.deferred


def askable_doors(problem: RoomsProblem) -> tuple[str, ...]:
    """The closed doors a human near may be asked to open."""
    return tuple(d.name for d in problem.doors if d.state == "closed" and d.askable)


def conflict_budget(rooms: int, conflicts: int = CONFLICTS) -> int:
    """The solver's bound for a plan of ``rooms`` rooms: ``conflicts`` at :data:`BUDGET_ROOMS`
    rooms, scaled by ``(BUDGET_ROOMS / rooms)²`` (a conflict's work grows with the ground
    program, about the square of the rooms), at most :data:`MAX_CONFLICTS`."""
    scaled = conflicts * BUDGET_ROOMS**2 // max(rooms, 1) ** 2
    return max(conflicts, min(scaled, MAX_CONFLICTS))


def _t(x: float) -> int:
    return round(x * TIME_SCALE)


def _p(x: float) -> int:
    return round(x * MASS_SCALE)


def greedy_order(problem: RoomsProblem) -> tuple[str, ...]:
    """The rooms in the order of the greatest mass per unit of time next (Smith's rule, which is
    optimal when travel costs nothing), closed rooms asked open when a human is near and
    left out otherwise: the plan the solver tries first."""
    asks = set(askable_doors(problem)) if problem.human_near else set()
    mass = {r: sum(by.get(r, 0.0) for by in problem.mass.values()) for r in problem.rooms}
    left = [r for r in problem.rooms if math.isfinite(leg_units(problem, START, r, asks))]
    left += [
        r
        for r in problem.rooms
        if r not in left and any(math.isfinite(leg_units(problem, a, r, asks)) for a in left)
    ]
    order: list[str] = []
    place = START
    while left:
        legs = {r: leg_units(problem, place, r, asks) for r in left}
        ok = [r for r in left if math.isfinite(legs[r])]
        if not ok:
            break
        nxt = max(ok, key=lambda r: (mass[r] + 1e-9) / max(legs[r], 1e-9))
        order.append(nxt)
        left.remove(nxt)
        place = nxt
    return tuple(order)


def _kept_travel(
    problem: RoomsProblem, hints: Sequence[str], neighbours: int
) -> list[tuple[tuple[str, str], float]]:
    """The travel pairs the solver may use: from each place, the doors of its ``neighbours``
    nearest rooms, and the legs of the hinted order (so a plan always exists)."""
    room_of = {d.name: d.room for d in problem.doors}
    by_place: dict[str, list[tuple[float, str, str]]] = {}
    for (a, d), t in problem.travel_units.items():
        by_place.setdefault(a, []).append((t, room_of[d], d))
    keep: set[tuple[str, str]] = set()
    for a, legs in by_place.items():
        near: list[str] = []
        for _, room, _d in sorted(legs):
            if room not in near:
                near.append(room)
        chosen = set(near[:neighbours])
        keep.update((a, d) for _t_, room, d in legs if room in chosen)
    for a, r in zip((START, *hints), hints, strict=False):
        keep.update((a, d.name) for d in problem.doors if d.room == r)
    return sorted((k, problem.travel_units[k]) for k in keep if k in problem.travel_units)


def _parts(problem: RoomsProblem, neighbours: int = 5) -> list[tuple[str, Sequence[clingo.Symbol]]]:
    S, N = clingo.String, clingo.Number
    start = clingo.Function(START)

    def place(a: str) -> clingo.Symbol:
        return start if a == START else S(a)

    hints = greedy_order(problem)
    parts: list[tuple[str, Sequence[clingo.Symbol]]] = [("base", ())]
    parts += [("room", [S(r), N(_t(problem.search_units[r]))]) for r in problem.rooms]
    parts += [("door", [S(d.name), S(d.room)]) for d in problem.doors]
    parts += [("closed", [S(d.name)]) for d in problem.doors if d.state == "closed"]
    parts += [("askable", [S(d)]) for d in askable_doors(problem)]
    parts += [
        ("travel", [place(a), S(d), N(_t(t))])
        for (a, d), t in _kept_travel(problem, hints, neighbours)
    ]
    parts += [("hint", [place(a), S(r)]) for a, r in zip((START, *hints), hints, strict=False)]
    for g, by_room in sorted(problem.mass.items()):
        parts += [("mass", [S(g), S(r), N(_p(p))]) for r, p in sorted(by_room.items())]
        parts.append(("out", [S(g), N(max(MASS_SCALE - sum(_p(p) for p in by_room.values()), 0))]))
    parts.append(("costs", [N(_t(problem.question_units)), N(_t(problem.absence_units))]))
    return parts


def plan_rooms(
    problem: RoomsProblem, conflicts: int | None = None, neighbours: int = 5
) -> RoomPlan:
    """The best plan found within ``conflicts`` of the solver's conflicts (default
    :data:`CONFLICTS`; the first plan is always waited for). The bound is on the solver's work,
    not on the clock, so the same problem gives the same plan however loaded the machine is.
    From each place the solver may drive to the ``neighbours`` nearest rooms and along the
    greedy order it tries first (:func:`greedy_order`); with no more rooms than
    ``neighbours + 1`` every order is open to it. Raises ``ValueError`` when no plan exists."""
    budget = conflict_budget(len(problem.rooms)) if conflicts is None else conflicts
    if budget < 1:
        raise ValueError(f"conflicts: {budget} is not a positive number of conflicts")
    t0 = time.perf_counter()
    ctl = clingo.Control(
        ["--opt-strategy=bb", "--heuristic=Domain", "--warn=none", f"--solve-limit={budget}"]
    )
    ctl.load(str(ENCODING))
    ctl.ground(_parts(problem, neighbours))
    ctl.assign_external(clingo.Function("human_near"), problem.human_near)
    best: list[Sequence[clingo.Symbol]] = []
    count = [0]

    def on_model(model: clingo.Model) -> None:
        count[0] += 1
        best[:] = [model.symbols(shown=True)]

    spent = 0
    result = ctl.solve(on_model=on_model)
    spent += int(ctl.statistics["solving"]["solvers"]["conflicts"])
    while not best and not result.exhausted:  # no plan yet: solve on, twice the budget each time
        budget *= 2
        ctl.configuration.solve.solve_limit = str(budget)  # type: ignore[union-attr]
        result = ctl.solve(on_model=on_model)
        spent += int(ctl.statistics["solving"]["solvers"]["conflicts"])
    if not best:
        raise ValueError("rooms: no plan reaches every room to search")
    order, entries, asks, deferred = _read(best[0])
    deferred_in_order = tuple(r for r in problem.rooms if r in deferred)
    return RoomPlan(
        order=order,
        entries=entries,
        asks=frozenset(asks),
        deferred=deferred_in_order,
        expected_cost=expected_cost(problem, order, asks, entries),
        optimal=bool(result.exhausted),
        models=count[0],
        conflicts=spent,
        solve_s=time.perf_counter() - t0,
    )


def _read(
    symbols: Sequence[clingo.Symbol],
) -> tuple[tuple[str, ...], dict[str, str], set[str], set[str]]:
    succ: dict[str, str] = {}
    entries: dict[str, str] = {}
    asks: set[str] = set()
    deferred: set[str] = set()
    for s in symbols:
        args = [a.string if a.type == clingo.SymbolType.String else a.name for a in s.arguments]
        if s.name == "next":
            succ[args[0]] = args[1]
        elif s.name == "enter":
            entries[args[0]] = args[1]
        elif s.name == "ask":
            asks.add(args[0])
        elif s.name == "deferred":
            deferred.add(args[0])
    order = []
    place = START
    while place in succ:
        place = succ[place]
        order.append(place)
    return tuple(order), entries, asks, deferred


def leg_units(
    problem: RoomsProblem,
    place: str,
    room: str,
    asks: frozenset[str] | set[str],
    door: str | None = None,
) -> float:
    """The time of driving from ``place`` into ``room`` (through ``door``, or its quickest usable
    door) and searching it, with the question's cost if that door is asked open."""
    best = math.inf
    for d in problem.doors:
        if d.room != room or (door is not None and d.name != door):
            continue
        if d.state == "closed" and d.name not in asks:
            continue
        t = problem.travel_units.get((place, d.name), math.inf)
        t += problem.question_units if d.name in asks else 0.0
        best = min(best, t)
    return best + problem.search_units[room]


def expected_cost(
    problem: RoomsProblem,
    order: Sequence[str],
    asks: frozenset[str] | set[str] = frozenset(),
    entries: Mapping[str, str] | None = None,
) -> float:
    """The expected time to decide of searching ``order`` (the issue's objective, summed over the
    undecided targets): ``Σ_R P(R)·E(R) + P(in no room of order)·(E(last) + absence_units)``,
    ``E(R)`` the time at which the search of ``R`` ends. ``inf`` if a leg cannot be driven."""
    clock = 0.0
    place = START
    ends: dict[str, float] = {}
    for room in order:
        clock += leg_units(problem, place, room, asks, (entries or {}).get(room))
        ends[room] = clock
        place = room
    total = 0.0
    for by_room in problem.mass.values():
        found = 0.0
        for room, p in by_room.items():
            if room in ends:
                total += p * ends[room]
                found += p
        total += max(1.0 - found, 0.0) * (clock + problem.absence_units)
    return total
