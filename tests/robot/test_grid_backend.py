"""The grid backend: A* motion, doors met as in the PyBullet world, sampled sensing."""

from __future__ import annotations

import dataclasses
import itertools

import numpy as np
import pytest

from bt.runner import grid_sensing
from pomdp.sensing import load_sensing_model
from robot.grid import GridBackend, GridScene
from robot.occlusion import TargetView
from robot.scenario.load import load_scenario
from robot.scenario.worlds import build_world


@pytest.fixture
def office_backend():
    scenario = load_scenario("office")
    world = build_world(scenario, np.random.default_rng(7))
    sensing = load_sensing_model("default")
    return GridBackend(world, grid_sensing(world, sensing), np.random.default_rng(0)), sensing


def _drive(nav, limit=200):
    for _ in range(limit):
        status = nav.step()
        if status.state != "running":
            return status
    raise AssertionError("navigation did not end")


def test_drives_along_a_path_one_cell_a_step(office_backend):
    """Navigating from the corner into the lab arrives, one neighbouring cell per step."""
    backend, _ = office_backend
    nav = backend.navigate((4, 4))
    cells = [backend.robot_cell()]
    while (s := nav.step()).state == "running":
        cells.append(s.cell)
    assert s.state == "arrived" and backend.robot_cell() == (4, 4)
    steps = [max(abs(a[0] - b[0]), abs(a[1] - b[1])) for a, b in itertools.pairwise(cells)]
    assert set(steps) <= {1}
    assert s.path_length_m >= 8.0


def test_closed_door_blocks_and_names_the_room(office_backend):
    """A door closed in the true world ends the drive blocked, naming its room; avoiding the
    room the planner reports it unreachable instead of hanging."""
    backend, _ = office_backend
    backend.set_door("lab", False)
    assert not backend.is_room_open("lab")
    status = _drive(backend.navigate((4, 4)))
    assert status.state == "blocked" and status.blocked_room == "lab"
    assert backend.floorplan.room_of(backend.robot_cell()) is None
    again = _drive(backend.navigate((4, 4), avoid_rooms=frozenset({"lab"})))
    assert again.state == "unreachable"


def test_operator_answers_follow_the_region_state_and_repeat_within_a_view(office_backend):
    """Over fresh images, an operator on the target's region fires at its calibrated rate for
    the region's state and distance; asked again on one view it gives the same answer."""
    backend, sensing = office_backend
    target = backend.target_cell
    assert target is not None
    _drive(backend.navigate((2, 9)))
    scene = backend.observe(target)
    region = int(scene.region_of_cells(np.array([target]))[0])
    assert region >= 0
    state, d, th = scene.region_states("printer")[region]
    assert state == "target"
    first = scene.apply("colour", region, "printer")
    assert all(scene.apply("colour", region, "printer") == first for _ in range(20))
    # a later scene of the same view is the same image: the same answers, the same names
    again = backend.observe(target)
    assert again.apply("colour", region, "printer") == first
    assert again.seen_objects() == scene.seen_objects()

    def fresh():  # what other images of this geometry would answer
        backend.view_memo.clear()
        return backend.observe(target)

    hits = sum(fresh().apply("colour", region, "printer").detected for _ in range(2000))
    colour = next(o for o in sensing.sp.operators if o.name == "colour")
    assert abs(hits / 2000 - float(colour.p_positive("target", d, th))) < 0.04


def test_region_states_name_distractors_and_other_objects(office_backend):
    """A region holding only a same-class object is a distractor region for that class and an
    'other' region for another class; an object-free region is empty."""
    backend, _ = office_backend
    world = backend.world
    _drive(backend.navigate((2, 9)))
    scene = backend.observe((4, 10))
    cells = np.array([o.cell for o in world.objects])
    regions = scene.region_of_cells(cells)
    seen = [(o, int(r)) for o, r in zip(world.objects, regions) if r >= 0]
    assert seen
    obj, r = next((o, r) for o, r in seen if o.name != world.target.name)
    same_class = {o.cls for o, rr in seen if rr == r and o.name != world.target.name}
    if world.target.name not in {o.name for o, rr in seen if rr == r}:
        assert scene.region_states(obj.cls)[r][0] == "distractor"
        other_cls = next(c for c in ("laptop", "router", "phone", "camera") if c not in same_class)
        assert scene.region_states(other_cls)[r][0] == "other"
    occupied = {rr for _, rr in seen}
    empty = [k for k in range(9) if k not in occupied]
    assert all(scene.region_states(obj.cls)[k][0] == "empty" for k in empty)


def test_seen_objects_are_in_view_and_not_the_target(office_backend):
    """Objects reported seen stand in the viewed set, carry their model confidence, and never
    include the target."""
    backend, _ = office_backend
    _drive(backend.navigate((2, 9)))
    seen = []
    for _ in range(20):
        seen += backend.observe((4, 10)).seen_objects()
    assert seen
    assert all(s.name != backend.world.target.name for s in seen)
    assert all(0.0 < s.confidence <= 1.0 for s in seen)
    assert all(backend.floorplan.room_of(s.cell) == "office" for s in seen)


def test_object_room_is_the_worlds_truth_and_none_for_an_absent_object():
    """What a simulated human knows of where an object is comes from the simulator."""
    import numpy as np

    from robot.grid import GridBackend
    from robot.scenario.load import load_scenario
    from robot.scenario.worlds import build_world

    sc = load_scenario("office")
    world = build_world(sc, np.random.default_rng(0), targets=["absent:printer"])
    sensing = grid_sensing(world, load_sensing_model("default"))
    backend = GridBackend(world, sensing, np.random.default_rng(0))
    some = world.objects[0]
    assert backend.object_room(some.name) == some.room
    assert backend.object_room(world.target.name) is None


def _sibling_view(backend):
    """A view from a free cell two or three cells from a sibling of the target, facing it,
    whose region holding the sibling is a distractor region; with the sibling's name."""
    world = backend.world
    plan = world.floorplan
    cls = world.target.cls
    for sib in (o for o in world.objects if o.cls == cls and o.name != world.target.name):
        r0, c0 = sib.cell
        for dr, dc in itertools.product(range(-3, 4), repeat=2):
            vp = (r0 + dr, c0 + dc)
            inside = 0 <= vp[0] < plan.shape[0] and 0 <= vp[1] < plan.shape[1]
            if not (2 <= abs(dr) + abs(dc) <= 3 and inside and plan.passable[vp]):
                continue
            scene = GridScene(backend, vp, sib.cell)
            region = int(scene.region_of_cells(np.array([sib.cell]))[0])
            if region >= 0 and scene.region_states(cls)[region][0] == "distractor":
                return vp, sib, region
    raise AssertionError("no view of a sibling")


def test_the_instance_operator_mistakes_a_resembling_sibling_view_after_view(office_backend):
    """Looking for the target by name, ``features`` fires on a region holding a sibling that
    resembles it at the resemblance's rate, in image after image; on one that does not, at
    the calibrated distractor rate only. Class-level ``colour`` is not affected."""
    backend, _ = office_backend
    vp, sib, region = _sibling_view(backend)
    target, cls = backend.world.target.name, backend.world.target.cls
    plain = backend.sensing
    seen = []

    def resemblance(t, other, p_target):
        seen.append((t, other))
        return 0.8 * p_target if other == sib.name else 0.0

    def rate(sensing, op):
        backend.sensing = sensing
        hits = 0
        for _ in range(1500):
            backend.view_memo.clear()
            hits += GridScene(backend, vp, sib.cell).apply(op, region, cls, target).detected
        return hits / 1500

    scene = GridScene(backend, vp, sib.cell)
    _, d, th = scene.region_states(cls)[region]
    p_dis = plain.p_positive("features", "distractor", d, th)
    p_tgt = plain.p_positive("features", "target", d, th)
    assert rate(plain, "features") == pytest.approx(p_dis, abs=0.02)  # no resemblance known
    alike = dataclasses.replace(
        plain, resemblance=resemblance, instance_operators=frozenset({"features"})
    )
    expected = 1 - (1 - p_dis) * (1 - 0.8 * p_tgt)
    assert p_tgt > 0.3 and rate(alike, "features") == pytest.approx(expected, abs=0.04)
    assert (target, sib.name) in seen
    assert rate(alike, "colour") == pytest.approx(rate(plain, "colour"), abs=0.04)
    unlike = dataclasses.replace(alike, resemblance=lambda t, o, p: 0.0)
    assert rate(unlike, "features") == pytest.approx(p_dis, abs=0.02)


def _target_view(backend):
    """A view of the target from a free cell two or three cells away, with its region."""
    world = backend.world
    plan = world.floorplan
    here = next(o.cell for o in world.objects if o.name == world.target.name)
    for dr, dc in itertools.product(range(-3, 4), repeat=2):
        vp = (here[0] + dr, here[1] + dc)
        inside = 0 <= vp[0] < plan.shape[0] and 0 <= vp[1] < plan.shape[1]
        if not (2 <= abs(dr) + abs(dc) <= 3 and inside and plan.passable[vp]):
            continue
        scene = GridScene(backend, vp, here)
        region = int(scene.region_of_cells(np.array([here]))[0])
        if region >= 0 and scene.region_states(world.target.cls)[region][0] == "target":
            return vp, here, region
    raise AssertionError("no view of the target")


def test_a_hidden_target_is_missed_view_after_view_and_a_whole_one_matched_more(office_backend):
    """With a visibility model the target's rate follows the share of it the view shows: the
    grid asks the world's geometry for that share once a view, and draws at the shifted rate;
    without one, at the calibrated rate."""
    backend, _ = office_backend
    vp, here, region = _target_view(backend)
    cls, name = backend.world.target.cls, backend.world.target.name
    plain = dataclasses.replace(backend.sensing, target_visible=None, visibility=None)
    asked = []

    def seen(share):
        def target_visible(v, look_at, target):
            asked.append((v, look_at, target))
            return TargetView(share, 0.0)

        return dataclasses.replace(
            plain,
            target_visible=target_visible,
            visibility=lambda op, p, seen: p / 10 if seen.share < 0.5 else min(1.0, p * 1.2),
        )

    def rate(sensing):
        backend.sensing = sensing
        hits = 0
        for _ in range(1500):
            backend.view_memo.clear()
            scene = GridScene(backend, vp, here)
            hits += scene.apply("features", region, cls, name).detected
            scene.apply("colour", region, cls, name)
        return hits / 1500

    _, d, th = GridScene(backend, vp, here).region_states(cls)[region]
    p = plain.p_positive("features", "target", d, th)
    assert rate(plain) == pytest.approx(p, abs=0.03)
    assert rate(seen(0.2)) == pytest.approx(p / 10, abs=0.02)
    assert rate(seen(1.0)) == pytest.approx(min(1.0, p * 1.2), abs=0.03)
    assert len(asked) == 3000 and set(asked) == {(vp, here, name)}  # once a view, not an operator


def test_the_shipped_visibility_model_sees_the_world_it_was_given(office_backend):
    """grid_sensing builds what a view shows of the target from the world's own boxes: a
    share within [0, 1] and an obliqueness within [0, 45] degrees; an absent target has none."""
    backend, sensing = office_backend
    assert sensing.visibility is not None
    gs = grid_sensing(backend.world, sensing)
    assert gs.target_visible is not None and gs.visibility is not None
    vp, here, _ = _target_view(backend)
    seen = gs.target_visible(vp, here, backend.world.target.name)
    assert seen is not None and 0.0 <= seen.share <= 1.0 and 0.0 <= seen.oblique_deg <= 45.0
    world = build_world(load_scenario("office"), np.random.default_rng(7), targets=["absent:*"])
    assert grid_sensing(world, sensing).target_visible is None
