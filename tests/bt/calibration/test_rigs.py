"""Calibration recorder: mission-like views labelled by cell projection, every operator on every
region, plain JSON, and one world gives one set of records."""

from __future__ import annotations

import json

import numpy as np
import pytest

from bt.calibration.rigs.views import (
    REGION_STATES,
    CalibrationRig,
    ViewSpec,
    camera_attitude,
    record_views,
    without_timing,
)
from robot.vision.operators import OPERATORS
from robot.world import PlacedObject
from tests.robot.bullet_worlds import small_world

OBJECTS = (
    PlacedObject("printer1", "printer", (4, 4), "lab"),
    PlacedObject("printer2", "printer", (5, 3), "lab"),
    PlacedObject("printer3", "printer", (3, 6), "lab"),
    PlacedObject("laptop1", "laptop", (5, 5), "lab", slot=1),
)
WORLD = small_world(objects=OBJECTS)
STATE_CELLS = np.argwhere(WORLD.floorplan.room_index >= 0)
VIEWS = [
    ViewSpec((3, 2), (4, 4), "printer1", "printer", STATE_CELLS),  # target, sibling, laptop
    ViewSpec((3, 2), (5, 5), "printer1", "printer", STATE_CELLS),
    ViewSpec((1, 4), (4, 4), "printer1", "printer", STATE_CELLS),  # through the door
    ViewSpec((3, 6), (5, 2), "ghost", "printer", STATE_CELLS),  # absent target, siblings only
    ViewSpec((0, 1), (0, 8), "printer1", "printer", STATE_CELLS),  # along the hallway: nothing
]


@pytest.fixture(scope="module")
def records():
    return record_views(WORLD, VIEWS, world_seed=11)


def _region_of(record, cell):
    return {(c[0], c[1]): c[2] for c in record["cells"]}.get(tuple(cell), -1)


def test_target_region_is_the_projection_of_the_target_cell(records):
    """A view facing the target puts it where ``region_of_cells`` of its cell says, labelled
    ``target``, with its distance and bearing from the camera's foot point."""
    with CalibrationRig(WORLD) as rig:
        rig.place_camera((3, 2), (4, 4))
        scene = rig.capture("printer1")
        expected = int(scene.region_of_cells(np.array([[4, 4]]))[0])
    rec = records[0]
    assert expected >= 0 and rec["target_region"] == expected
    assert rec["regions"][expected]["state"] == "target"
    assert rec["target_distance_m"] == pytest.approx(np.hypot(1.0, 2.0), abs=0.05)
    assert rec["target_bearing_deg"] == pytest.approx(0.0, abs=1.0)
    assert rec["target_px"] > 0


def test_the_rig_stands_the_robot_level_or_at_a_recorded_pitch():
    """Level on its wheels the camera pitches as its mount does (15 deg down); asked for a
    look's recorded pitch it tilts the robot to it, at the same place and heading; the
    objects stand where the world puts them."""
    with CalibrationRig(WORLD) as rig:
        level = camera_attitude(rig.place_pose(3.5, 2.5, 0.4))
        assert level["pitch_deg"] == pytest.approx(15.0, abs=0.05)
        for want in (14.3, 15.6):
            tilted = rig.place_pose(3.5, 2.5, 0.4, pitch_deg=want)
            assert camera_attitude(tilted)["pitch_deg"] == pytest.approx(want, abs=0.01)
            assert camera_attitude(tilted)["roll_deg"] == pytest.approx(0.0, abs=0.01)
            heading = np.arctan2(tilted.rotation[1, 0], tilted.rotation[0, 0])
            assert heading == pytest.approx(0.4, abs=1e-3)
        x, y, _yaw = rig.object_pose("printer1")
        assert WORLD.floorplan.xy_to_cell(x, y) == (4, 4)


def test_regions_are_labelled_from_object_cells(records):
    """Sibling regions are ``distractor``, other-class ``other``, object-free ``empty``."""
    seen_states = set()
    for rec in records:
        by_region: dict[int, list[PlacedObject]] = {}
        for o in OBJECTS:
            r = _region_of(rec, o.cell)
            if r >= 0:
                by_region.setdefault(r, []).append(o)
        for r, region in enumerate(rec["regions"]):
            here = by_region.get(r, [])
            if any(o.name == rec["target"] for o in here):
                want = "target"
            elif any(o.cls == rec["target_class"] for o in here):
                want = "distractor"
            elif here:
                want = "other"
            else:
                want = "empty"
            assert region["state"] == want, (rec["view"], r)
            seen_states.add(want)
    assert seen_states == set(REGION_STATES)
    first = records[0]["regions"]
    assert first[_region_of(records[0], (3, 6))]["state"] == "distractor"
    assert first[_region_of(records[0], (5, 5))]["state"] == "other"


def test_absent_target_and_empty_view(records):
    """A made-up target name has no region; a view with nothing in it is all ``empty``."""
    assert records[3]["target_region"] == -1 and records[3]["target_distance_m"] is None
    assert records[3]["target_present"] is False
    assert "distractor" in {g["state"] for g in records[3]["regions"]}
    assert records[4]["target_region"] == -1 and records[4]["cells"] == []
    assert {g["state"] for g in records[4]["regions"]} == {"empty"}
    assert all(g["distance_m"] is None for g in records[4]["regions"])


def test_every_operator_on_every_region(records):
    """Each region of each view holds every operator's outcome and score, once."""
    for rec in records:
        assert len(rec["regions"]) == 9
        for g in rec["regions"]:
            assert set(g["ops"]) == set(OPERATORS) == set(g["scores"])
            assert all(isinstance(v, bool) for v in g["ops"].values())
            assert all(0.0 <= v <= 1.0 for v in g["scores"].values())
            assert g["n_cells"] == sum(1 for c in rec["cells"] if c[2] == rec["regions"].index(g))


def test_cells_and_visible_objects(records):
    """Cells in the scene carry region, distance and bearing; ``visible`` never lists the
    target and ``recognised`` entries are labelled."""
    rec = records[0]
    assert rec["cells"] and all(c[2] >= 0 for c in rec["cells"])
    assert all(0.0 < c[3] <= 5.0 and -40.0 <= c[4] <= 40.0 for c in rec["cells"])
    names = {v["name"] for v in rec["visible"]}
    assert "printer1" not in names and names <= {o.name for o in OBJECTS}
    assert all(v["px"] >= 20 for v in rec["visible"])
    assert all(r["reported"] != x["target"] for x in records for r in x["recognised"])
    for r in rec["recognised"]:
        assert set(r) == {"reported", "cls", "distance_m", "score", "correct", "truth"}
        assert r["correct"] == (r["truth"] == r["reported"])
    assert rec["recogniser"] in ("recognise", "seen_objects")


def test_records_are_json_and_deterministic(records):
    """Records JSON-serialise, and rendering the same views again gives the same records
    (timings aside)."""
    text = json.dumps([without_timing(r) for r in records], sort_keys=True)
    assert json.loads(text)[0]["world_seed"] == 11
    assert all(set(r["timing"]) >= {"render_ms", "ops_ms"} for r in records)
    again = record_views(WORLD, VIEWS[:2], world_seed=11)
    assert [without_timing(r) for r in again] == [without_timing(r) for r in records[:2]]


def test_progress_callback():
    """The callback hears of each view."""
    calls = []
    record_views(WORLD, VIEWS[:2], progress=lambda i, n: calls.append((i, n)))
    assert calls == [(1, 2), (2, 2)]
