"""The world generator (DESIGN 4): determinism, placement rules and knowledge fraction."""

from __future__ import annotations

from collections import Counter

import numpy as np
import pytest

from robot.scenario.load import load_scenario
from robot.scenario.worlds import build_world


@pytest.fixture(scope="module")
def office():
    return load_scenario("office")


def test_same_seed_same_world(office):
    """Two worlds built from one seed are identical; another seed differs."""
    a = build_world(office, np.random.default_rng(5))
    b = build_world(office, np.random.default_rng(5))
    c = build_world(office, np.random.default_rng(6))
    assert a == b
    assert a.objects != c.objects


def test_placement_rules(office):
    """Fifty objects on room cells of their room, at most four a cell, distinct quadrants."""
    w = build_world(office, np.random.default_rng(1))
    assert len(w.objects) == 50
    per_cell = Counter(o.cell for o in w.objects)
    assert max(per_cell.values()) <= 4
    for o in w.objects:
        assert office.floorplan.room_of(o.cell) == o.room
    slots = Counter((o.cell, o.slot) for o in w.objects)
    assert max(slots.values()) == 1


def test_home_rooms_hold_most_objects(office):
    """With p_home = 0.95 about 95% of each class's objects sit in the class's modal room."""
    at_home = total = 0
    for seed in range(40):
        w = build_world(office, np.random.default_rng(seed))
        for cls in office.hierarchy.primary:
            rooms = Counter(o.room for o in w.objects if o.cls == cls)
            at_home += rooms.most_common(1)[0][1]
            total += sum(rooms.values())
    assert 0.90 < at_home / total < 0.99


@pytest.mark.parametrize("fraction", [0.0, 0.2, 0.5, 1.0])
def test_knowledge_fraction(office, fraction):
    """The KB knows round(fraction * 49) non-target objects and never the target."""
    w = build_world(office, np.random.default_rng(2), knowledge_fraction=fraction)
    assert len(w.known) == round(fraction * 49)
    assert w.target.name not in w.known


def test_absent_target(office):
    """An absent target gets a fresh name of its class and is not among the objects."""
    w = build_world(office, np.random.default_rng(0), targets=["absent:printer"])
    assert not w.target.present
    assert w.target.cls == "printer"
    assert w.target.name not in {o.name for o in w.objects}


def test_listed_objects_by_room_get_free_cells():
    """The apartment's objects listed by room land in that room; listed cells are kept."""
    s = load_scenario("apartment")
    w = build_world(s, np.random.default_rng(s.seed))
    assert w.object("tv1").cell == (6, 3)
    assert w.object("tablet1").room == "bedroom"
    assert w.known == frozenset({"tv1", "speaker1"})


def test_drawn_targets_come_from_the_same_generator(office):
    """`*` draws a present object and `absent:*` an absent one of a drawn class; same seed,
    same draw; different seeds spread over many objects."""
    names = {build_world(office, np.random.default_rng(s), targets=["*"]).target.name
             for s in range(30)}  # fmt: skip
    assert len(names) > 10
    a = build_world(office, np.random.default_rng(4), targets=["absent:*"]).target
    b = build_world(office, np.random.default_rng(4), targets=["absent:*"]).target
    assert a == b and not a.present and a.cls in office.hierarchy.primary


def test_full_home_rooms_overflow_into_rooms_with_space(office):
    """With more objects a class than its home room holds, the rest go to rooms with a free
    cell; no cell takes more than its share, and the same seed gives the same world."""
    from dataclasses import replace

    from robot.scenario.worlds import MAX_OBJECTS_PER_CELL

    crowded = replace(office, generate=replace(office.generate, per_class=30, p_home=1.0))
    a = build_world(crowded, np.random.default_rng(3))
    assert a == build_world(crowded, np.random.default_rng(3))
    assert len(a.objects) == 30 * len(office.hierarchy.primary)
    per_cell = Counter(o.cell for o in a.objects)
    assert max(per_cell.values()) <= MAX_OBJECTS_PER_CELL
    per_room = Counter(o.room for o in a.objects)
    assert len(per_room) == len(office.floorplan.rooms)  # every room took some overflow
    for o in a.objects:
        assert office.floorplan.room_of(o.cell) == o.room
