"""The world generator (DESIGN 4): a pure function of (scenario, numpy Generator).

Draw order, fixed so that one seed gives one world on either backend:

1. listed objects given by room get a free cell of that room;
2. with ``[generate]``: each primary class, in declaration order, takes the home room of an
   earlier sibling class with probability ``p_share_sibling_home`` (0.5), else a uniformly
   drawn room; each of its ``per_class`` objects lands in the home room with probability
   ``p_home``, else in a uniformly drawn other room, on a room cell holding fewer than four
   objects (objects sharing a cell stand in its quadrants);
3. targets: the scenario's (or the caller's), else one object drawn uniformly;
4. knowledge: ``round(fraction * n)`` of the ``n`` non-target objects, drawn without
   replacement, unless the scenario names them.
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Sequence

import numpy as np

from asppomdp.errors import ScenarioError
from asppomdp.grid import Cell, shared_distance_field
from robot.floorplan import FloorPlan
from robot.scenario.expect import drawn_count
from robot.scenario.load import MAX_OBJECTS_PER_CELL, Scenario, generated_name
from robot.world import PlacedObject, Target, World


def _has_room(cells: list[Cell], load: Counter[Cell]) -> bool:
    return any(load[c] < MAX_OBJECTS_PER_CELL for c in cells)


def _free_cell(cells: list[Cell], load: Counter[Cell], rng: np.random.Generator) -> Cell | None:
    free = [c for c in cells if load[c] < MAX_OBJECTS_PER_CELL]
    if not free:
        return None
    return free[int(rng.integers(len(free)))]


def _place(
    name: str, cls: str, cell: Cell, room: str, load: Counter[Cell], out: list[PlacedObject]
) -> None:
    out.append(PlacedObject(name, cls, cell, room, slot=load[cell]))
    load[cell] += 1


def home_rooms(scenario: Scenario, rng: np.random.Generator) -> dict[str, str]:
    """Step 2's home room per primary class (siblings share a home with the set probability)."""
    assert scenario.generate is not None
    rooms = scenario.floorplan.rooms
    h = scenario.hierarchy
    homes: dict[str, str] = {}
    for cls in h.primary:
        earlier = [s for s in h.children.get(h.parent.get(cls, ""), ()) if s in homes]
        if earlier and rng.random() < scenario.generate.p_share_sibling_home:
            homes[cls] = homes[earlier[int(rng.integers(len(earlier)))]]
        else:
            homes[cls] = rooms[int(rng.integers(len(rooms)))]
    return homes


def chosen_objects(
    chosen: Sequence[Target], by_name: dict[str, PlacedObject]
) -> list[PlacedObject]:
    return [by_name[t.name] for t in chosen if t.name in by_name]


def build_world(
    scenario: Scenario,
    rng: np.random.Generator,
    *,
    targets: Sequence[str] | None = None,
    knowledge_fraction: float | None = None,
    random_start: bool = False,
    start: Cell | None = None,
    start_heading_deg: float = 0.0,
) -> World:
    """Draw the world of ``scenario``.

    ``targets`` (object names, ``"absent:<class>"``, ``"*"`` for an object drawn uniformly,
    ``"*N"`` for ``N`` distinct objects drawn one after another,
    ``"absent:*"`` for an absent target of a class drawn uniformly; ``[]`` draws one object)
    overrides the scenario's targets;
    ``knowledge_fraction`` overrides ``[knowledge].fraction`` (ignored when names are listed).
    ``random_start`` draws the robot's start uniformly among the free cells (no wall, door or
    object) it can reach from ``[robot].start`` through the open doors, as the paper's trials
    do; it is drawn before the known objects, so every knowledge level of one seed shares the
    world, the target and the start. ``start`` (checked by :func:`start_error`) puts the robot
    there instead: the start is drawn as ``random_start`` draws it, then replaced, so the
    world is the one a trial of this seed searches, from that start. ``start_heading_deg`` is
    the robot's heading there, counter-clockwise from east (the map's +x).
    """
    plan = scenario.floorplan
    rooms = plan.rooms
    cells_by_room = {r: plan.cells_of(r) for r in rooms}
    load: Counter[Cell] = Counter()
    placed: list[PlacedObject] = []
    for o in scenario.objects:  # fixed cells first, so drawn cells respect them
        if o.cell is not None:
            _place(o.name, o.cls, o.cell, plan.room_of(o.cell) or "", load, placed)
    for o in scenario.objects:
        if o.room is not None:
            cell = _free_cell(cells_by_room[o.room], load, rng)
            if cell is None:
                raise ScenarioError(scenario.source, "objects", f"room {o.room!r} is full")
            _place(o.name, o.cls, cell, o.room, load, placed)
    order = {o.name: i for i, o in enumerate(scenario.objects)}
    placed.sort(key=lambda p: order[p.name])

    gen = scenario.generate
    if gen is not None:
        homes = home_rooms(scenario, rng)
        for cls in scenario.hierarchy.primary:
            for i in range(1, gen.per_class + 1):
                room = homes[cls]
                if len(rooms) > 1 and rng.random() >= gen.p_home:
                    others = [r for r in rooms if r != room]
                    room = others[int(rng.integers(len(others)))]
                cell = _free_cell(cells_by_room[room], load, rng)
                if cell is None:  # home full: any room with space, drawn uniformly
                    spare = [r for r in rooms if _has_room(cells_by_room[r], load)]
                    room = spare[int(rng.integers(len(spare)))]
                    cell = _free_cell(cells_by_room[room], load, rng)
                    assert cell is not None
                _place(generated_name(cls, i), cls, cell, room, load, placed)

    by_name = {p.name: p for p in placed}
    chosen: list[Target] = []
    wanted = list(targets) if targets is not None else None
    if wanted is None:
        for t in scenario.targets:
            wanted = wanted or []
            wanted.append(t.object if t.object else f"absent:{t.absent_class}")
    if not wanted:
        if not placed:
            raise ScenarioError(scenario.source, "targets", "no object to draw a target from")
        wanted = [placed[int(rng.integers(len(placed)))].name]
    for w in wanted:
        n_drawn = drawn_count(w)
        if n_drawn:  # present objects drawn uniformly, one after another, each once
            pool = [p for p in placed if p not in chosen_objects(chosen, by_name)]
            if len(pool) < n_drawn:
                raise ScenarioError(
                    scenario.source, "targets", f"{w!r}: {len(pool)} objects to draw from"
                )
            for _ in range(n_drawn):
                p = pool.pop(int(rng.integers(len(pool))))
                chosen.append(Target(p.name, p.cls, present=True))
            continue
        if w.startswith("absent:"):
            cls = w.split(":", 1)[1]
            if cls == "*":  # an absent target of a primary class drawn uniformly
                cls = scenario.hierarchy.primary[int(rng.integers(len(scenario.hierarchy.primary)))]
            if cls not in scenario.hierarchy.primary:
                raise ScenarioError(scenario.source, "targets", f"{cls!r} is not a primary class")
            n = 1 + sum(1 for p in placed if p.cls == cls)
            while generated_name(cls, n) in by_name:
                n += 1
            chosen.append(Target(generated_name(cls, n), cls, present=False))
        else:
            if w not in by_name:
                raise ScenarioError(scenario.source, "target", f"unknown object {w!r}")
            chosen.append(Target(w, by_name[w].cls, present=True))

    drawn = scenario.robot_start
    if random_start or start is not None:
        drawn = _random_start(plan, drawn, load, rng)
    start = drawn if start is None else start

    target_names = {t.name for t in chosen}
    others = [p.name for p in placed if p.name not in target_names]
    if scenario.knowledge.known is not None and knowledge_fraction is None:
        known = frozenset(n for n in scenario.knowledge.known if n not in target_names)
    else:
        frac = scenario.knowledge.fraction if knowledge_fraction is None else knowledge_fraction
        k = round(frac * len(others))
        picks = rng.choice(len(others), size=k, replace=False) if k else np.array([], int)
        known = frozenset(others[int(i)] for i in picks)

    return World(
        floorplan=plan,
        hierarchy=scenario.hierarchy,
        objects=tuple(placed),
        targets=tuple(chosen),
        known=known,
        robot_start=start,
        seed=scenario.seed,
        robot_start_heading_deg=start_heading_deg,
    )


def start_error(scenario: Scenario, cell: Cell) -> str | None:
    """Why ``cell`` cannot be a start in ``scenario`` (outside the map, a wall, a closed door,
    cut off from the rooms), or None."""
    plan = scenario.floorplan
    rows, cols = plan.shape
    if not (0 <= cell[0] < rows and 0 <= cell[1] < cols):
        return f"{list(cell)} is outside the map ({rows} rows, {cols} columns)"
    if plan.door_mask[cell] and not plan.passable[cell]:
        return f"{list(cell)} is a closed door"
    if not plan.passable[cell]:
        return f"{list(cell)} is a wall"
    all_open = plan.passable | plan.door_mask
    if shared_distance_field(all_open, scenario.robot_start)[cell] == float("inf"):
        return f"{list(cell)} cannot be reached from [robot].start {list(scenario.robot_start)}"
    return None


def _random_start(
    plan: FloorPlan, start: Cell, load: Counter[Cell], rng: np.random.Generator
) -> Cell:
    """A free cell reachable from ``start`` (open doors only), drawn uniformly."""
    reach = shared_distance_field(plan.passable, start)
    free = reach < float("inf")
    free &= ~plan.door_mask
    for cell in load:
        free[cell] = False
    cells = np.argwhere(free)
    if cells.size == 0:
        return start
    r, c = cells[int(rng.integers(len(cells)))]
    return (int(r), int(c))
