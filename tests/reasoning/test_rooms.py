"""The room planner (reasoning/rooms.py, reasoning/asp/rooms.lp): optimal on small floors, closed
doors, typed inputs."""

from __future__ import annotations

import itertools
import math
import random
from dataclasses import replace

import clingo
import pytest

from reasoning.rooms import (
    ENCODING,
    START,
    RoomDoor,
    RoomsProblem,
    _parts,
    expected_cost,
    greedy_order,
    plan_rooms,
)


def random_problem(
    seed: int, n: int, targets: int = 1, closed: int = 0, human_near: bool = False
) -> RoomsProblem:
    """``n`` rooms at random places, one door each (a second for some), times in tenths of a
    unit and masses in ten-thousandths, so the encoding's integers are exact."""
    rng = random.Random(seed)
    rooms = tuple(f"r{i}" for i in range(n))
    doors = [RoomDoor(f"d{i}", r, "closed" if i < closed else "open") for i, r in enumerate(rooms)]
    doors += [RoomDoor(f"e{i}", r, "unknown") for i, r in enumerate(rooms) if i >= closed and i % 3]
    pos = {p: (rng.randint(0, 40), rng.randint(0, 40)) for p in (START, *rooms)}
    offset = {d.name: rng.randint(0, 5) for d in doors}
    travel = {
        (a, d.name): (abs(pos[a][0] - pos[d.room][0]) + abs(pos[a][1] - pos[d.room][1])) / 10
        + offset[d.name] / 10
        for a in (START, *rooms)
        for d in doors
        if d.room != a
    }
    mass = {}
    for g in range(targets):
        w = [rng.randint(0, 100) for _ in rooms]
        total = sum(w) + rng.randint(0, 60)
        mass[f"t{g}"] = {
            r: math.floor(x / total * 1e4) / 1e4 for r, x in zip(rooms, w, strict=True)
        }
    return RoomsProblem(
        rooms=rooms,
        search_units={r: rng.randint(5, 60) / 10 for r in rooms},
        doors=tuple(doors),
        travel_units=travel,
        mass=mass,
        human_near=human_near,
        question_units=2.0,
        absence_units=rng.randint(0, 30) / 10,
    )


def brute_force(problem: RoomsProblem) -> float:
    """The least expected cost over every order of the reachable rooms and, with a human near,
    every set of closed doors asked open."""
    closed = [d.name for d in problem.doors if d.state == "closed" and d.askable]
    ask_sets = (
        [set(c) for k in range(len(closed) + 1) for c in itertools.combinations(closed, k)]
        if problem.human_near
        else [set()]
    )
    best = math.inf
    for asks in ask_sets:
        usable = {d.room for d in problem.doors if d.state != "closed" or d.name in asks}
        if any(problem.door(a).room not in usable for a in asks):
            continue
        rooms = [r for r in problem.rooms if r in usable]
        for order in itertools.permutations(rooms):
            best = min(best, expected_cost(problem, order, asks))
    return best


@pytest.mark.parametrize(
    ("seed", "n", "targets", "closed", "human_near"),
    [
        (0, 2, 1, 0, False),
        (1, 4, 1, 0, False),
        (2, 5, 2, 0, False),
        (3, 6, 1, 1, True),
        (4, 6, 2, 2, False),
        (5, 7, 1, 0, False),
        (6, 7, 2, 1, True),
        (7, 7, 3, 0, False),
    ],
)
def test_plan_is_the_best_order(seed, n, targets, closed, human_near):
    """On floors of up to 7 rooms the plan's expected cost is the least over all orders."""
    problem = random_problem(seed, n, targets, closed, human_near)
    plan = plan_rooms(problem, conflicts=10**7)  # proved optimal long before
    assert plan.optimal
    best = brute_force(problem)
    assert plan.expected_cost == pytest.approx(best, rel=1e-9, abs=1e-9)
    # greedy is a fair baseline, and on some of these floors it is not the best order
    assert plan.expected_cost <= expected_cost(problem, greedy_order(problem)) + 1e-9


@pytest.mark.parametrize(("seed", "n", "closed"), [(21, 3, 2), (42, 7, 0), (86, 3, 1)])
def test_the_first_plan_is_waited_for_past_the_budget(seed, n, closed):
    """A budget of one conflict finds no plan on these problems: the solve goes on (twice the
    budget each time) until one is found, the same one each time."""
    problem = random_problem(seed, n, 1, closed)
    plan = plan_rooms(problem, conflicts=1)
    assert plan.models >= 1 and plan.rooms
    assert math.isfinite(plan.expected_cost)
    assert plan_rooms(problem, conflicts=1) == plan


def test_greedy_is_not_always_best():
    """Brute force beats the greedy order on at least one small floor (the test above checks
    something greedy alone would fail)."""
    worse = 0
    for seed in range(8):
        problem = random_problem(seed, 6)
        g = expected_cost(problem, greedy_order(problem))
        worse += g > brute_force(problem) + 1e-6
    assert worse > 0


def _only_route_closed(human_near: bool) -> RoomsProblem:
    """Three rooms; the lab's one door is closed and the lab holds most of the mass."""
    rooms = ("lab", "office", "kitchen")
    doors = (
        RoomDoor("lab door", "lab", "closed"),
        RoomDoor("office door", "office", "open"),
        RoomDoor("kitchen door", "kitchen", "unknown"),
    )
    travel = {(a, d.name): 3.0 for a in (START, *rooms) for d in doors if d.room != a}
    return RoomsProblem(
        rooms=rooms,
        search_units={"lab": 4.0, "office": 4.0, "kitchen": 4.0},
        doors=doors,
        travel_units=travel,
        mass={"printer": {"lab": 0.7, "office": 0.1, "kitchen": 0.1}},
        human_near=human_near,
        question_units=2.0,
        absence_units=1.0,
    )


def test_closed_door_asks_a_human_when_one_is_near():
    """The only door of the likeliest room is closed: with a human near, the plan asks for it
    and searches that room first."""
    plan = plan_rooms(_only_route_closed(human_near=True))
    assert plan.asks == {"lab door"}
    assert plan.order[0] == "lab" and plan.entries["lab"] == "lab door"
    assert plan.deferred == ()


def test_closed_door_left_to_the_end_without_a_human():
    """With no human near, the room behind the closed door is left to the end."""
    plan = plan_rooms(_only_route_closed(human_near=False))
    assert plan.asks == frozenset()
    assert set(plan.order) == {"office", "kitchen"}
    assert plan.deferred == ("lab",)
    assert plan.rooms[-1] == "lab"


def test_a_door_a_human_was_asked_to_open_is_not_asked_again():
    """A closed door that is not askable (a human was asked to open it and did not) leaves its
    room to the end, a human near or not."""
    problem = _only_route_closed(human_near=True)
    doors = tuple(replace(d, askable=False) if d.state == "closed" else d for d in problem.doors)
    plan = plan_rooms(replace(problem, doors=doors))
    assert plan.asks == frozenset()
    assert plan.deferred == ("lab",)


@pytest.mark.parametrize("name", ["a). #show x", 'a") :- b. %', "#program base.", "x. y :- not z"])
def test_inputs_are_typed(name):
    """A room, door or target named with ASP syntax is a string constant, not program text."""
    rooms = (name, "office")
    doors = (RoomDoor(name + " door", name, "open"), RoomDoor("office door", "office", "open"))
    problem = RoomsProblem(
        rooms=rooms,
        search_units={name: 1.0, "office": 1.0},
        doors=doors,
        travel_units={(a, d.name): 1.0 for a in (START, *rooms) for d in doors if d.room != a},
        mass={name: {name: 0.5, "office": 0.2}},
    )
    plan = plan_rooms(problem)
    assert set(plan.order) == {name, "office"}
    assert plan.order[0] == name  # its mass per unit of time is the greater
    assert plan.entries[name] == name + " door"
    # every part is grounded with symbols, none of them program text, and nothing else shows
    ctl = clingo.Control(["--warn=none"])
    ctl.load(str(ENCODING))
    parts = _parts(problem)
    assert all(isinstance(a, clingo.Symbol) for _, args in parts for a in args)
    ctl.ground(parts)
    with ctl.solve(yield_=True) as handle:
        shown = {s.name for s in next(iter(handle)).symbols(shown=True)}
    assert shown <= {"next", "enter", "ask", "deferred"}


def test_bad_inputs_name_what_is_wrong():
    """A mass outside [0, 1] or a door of an unknown room is refused, naming it."""
    doors = (RoomDoor("d", "lab", "open"),)
    with pytest.raises(ValueError, match="mass: 'printer' in 'lab'"):
        RoomsProblem(("lab",), {"lab": 1.0}, doors, {}, {"printer": {"lab": 1.5}})
    with pytest.raises(ValueError, match="door 'd' opens 'kitchen'"):
        RoomsProblem(("lab",), {"lab": 1.0}, (RoomDoor("d", "kitchen"),), {}, {})
