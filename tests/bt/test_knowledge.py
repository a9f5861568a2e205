"""What the mission tells its KB: the merging experiment's periodic additions (a mission
hook), the objects a look recognised and a door found closed."""

from __future__ import annotations

import pytest

from bt.hooks import KnowledgeAdditions
from bt.runner import RunOptions, build_run, mission_hooks, run_mission
from robot.scenario.load import load_scenario


@pytest.fixture
def mission():
    run = build_run(load_scenario("office"), RunOptions(sim="grid", seed=3, knowledge_fraction=0.2))
    m = run.mission
    m.query_kb()
    yield m
    m.kb.close()


def _unknown(m):
    return [
        o.name
        for o in m.world.objects
        if m.kb.believed_location(o.name) is None and o.name != m.target.name
    ]


def test_every_nth_look_tells_the_true_rooms_of_objects_the_kb_did_not_know(mission):
    """On look 4 of every 4, two unknown objects get their true rooms (source external);
    on look 3 nothing is told."""
    m = mission
    hook = KnowledgeAdditions(every=4, count=2)
    before = set(_unknown(m))
    m.steps = 3
    hook.after_look(m)
    assert set(_unknown(m)) == before and not m.kb_dirty and not m.events
    m.steps = 4
    hook.after_look(m)
    learned = before - set(_unknown(m))
    assert len(learned) == 2 and m.kb_dirty
    assert all(m.kb.believed_location(n) == m.world.object(n).room for n in learned)
    assert m.events[-1] == {"step": m.kb.step, "event": "knowledge-added", "count": 2}
    assert m.target.name not in learned


def test_nothing_left_to_learn_records_nothing(mission):
    """Once the KB knows every object, the hook tells nothing and records no event."""
    m = mission
    for name in _unknown(m):
        m.kb.tell_location(name, m.world.object(name).room, "external", 1.0)
    m.kb_dirty, m.steps = False, 4
    KnowledgeAdditions(every=4).after_look(m)
    assert not m.kb_dirty and not m.events


@pytest.mark.parametrize(
    ("every", "fixed_kb", "hooks"), [(0, False, 0), (4, False, 1), (4, True, 0)]
)
def test_the_runner_adds_the_hook_only_when_asked_and_the_kb_may_learn(every, fixed_kb, hooks):
    """``knowledge_additions_every`` > 0 adds the hook; a fixed KB (H3) learns nothing."""
    opts = RunOptions(sim="grid", knowledge_additions_every=every, fixed_kb=fixed_kb)
    run = build_run(load_scenario("office"), opts)
    assert len(mission_hooks(run.mission.config)) == len(run.mission.hooks) == hooks
    run.mission.kb.close()


def test_a_mission_with_additions_records_them():
    """A whole mission with additions every 2 looks tells the KB along the way."""
    opts = RunOptions(sim="grid", seed=1, knowledge_fraction=0.2, knowledge_additions_every=2)
    doc = run_mission(build_run(load_scenario("office"), opts))
    added = [e for e in doc["events"] if e["event"] == "knowledge-added"]
    assert added and all(e["count"] == 2 for e in added)


def test_seen_objects_are_told_with_their_confidence_drawn(mission):
    """A recognised object is told where it was seen when the draw keeps it: confidence 1
    always, 0 never; a cell in no room tells nothing."""
    import numpy as np

    from robot.backend import SeenObject

    m = mission
    name = _unknown(m)[0]
    cell = m.world.object(name).cell
    rng = np.random.default_rng(0)
    assert not m.kb.tell_seen(
        [SeenObject(name, m.world.object(name).cls, cell, 0.0)], m.plan.room_of, rng
    )
    assert not m.kb.tell_seen(
        [SeenObject(name, m.world.object(name).cls, cell, 1.0)], lambda c: None, rng
    )
    assert m.kb.tell_seen(
        [SeenObject(name, m.world.object(name).cls, cell, 1.0)], m.plan.room_of, rng
    )
    assert m.kb.believed_location(name) == m.world.object(name).room


def test_a_closed_door_is_told_at_a_new_step(mission):
    """A door found closed starts a new batch and is remembered as seen closed."""
    m = mission
    m.kb.tell_door_closed("lab")
    assert "lab" in m.kb.closed_rooms_seen
    facts = m.kb.snapshot()
    assert "lab" in facts.inaccessible
