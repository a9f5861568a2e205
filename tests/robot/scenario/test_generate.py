"""Generated scenarios: the loader accepts them, one seed writes one file, bad requests name
their option, and a grid mission runs on one."""

from __future__ import annotations

from collections import Counter

import numpy as np
import pytest
import tomllib

from asppomdp.grid import distance_field
from robot.scenario.generate import (
    MAX_CLASSES,
    GenerateError,
    GenerateRequest,
    class_hierarchy,
    default_classes,
    generate_scenario,
    parse_size,
    time_limit_units,
)
from robot.scenario.load import load_scenario
from robot.scenario.worlds import build_world
from tests.conftest import SCENARIOS


def _write(tmp_path, req: GenerateRequest):
    path = tmp_path / f"gen-{req.seed}.toml"
    path.write_text(generate_scenario(req))
    return load_scenario(path)


@pytest.mark.parametrize(
    "req",
    [
        GenerateRequest(4, (15, 15), 50, seed=0),
        GenerateRequest(8, (25, 25), 103, classes=10, seed=1),
        GenerateRequest(20, (41, 56), 200, classes=20, seed=2),
        GenerateRequest(1, (7, 7), 3, seed=3),
    ],
)
def test_generated_scenarios_validate(tmp_path, req):
    """The loader accepts the file; it holds the rooms, objects and classes asked for."""
    s = _write(tmp_path, req)
    k = req.classes or default_classes(req.objects)
    assert s.floorplan.shape == req.size
    assert len(s.floorplan.rooms) == req.rooms
    assert len(s.hierarchy.primary) == k
    assert s.generate is not None and s.generate.per_class == req.objects // k
    assert len(s.object_names()) == req.objects
    assert s.time_limit_units == time_limit_units(req.size)
    assert s.targets == ()  # each run draws its target
    world = build_world(s, np.random.default_rng(9))
    assert len(world.objects) == req.objects
    assert Counter(o.cls for o in world.objects).keys() == set(s.hierarchy.primary)
    # every room reachable from the robot's start through its door
    reach = distance_field(s.floorplan.passable, s.robot_start)
    for room in s.floorplan.rooms:
        assert all(np.isfinite(reach[c]) for c in s.floorplan.cells_of(room)), room


def test_same_seed_same_bytes_other_seed_differs():
    """The same request writes byte-identical text; another seed writes another plan."""
    req = GenerateRequest(8, (25, 25), 100, seed=11)
    a, b = generate_scenario(req), generate_scenario(req)
    assert a == b
    c = generate_scenario(GenerateRequest(8, (25, 25), 100, seed=12))
    assert tomllib.loads(a)["map"]["grid"] != tomllib.loads(c)["map"]["grid"]


def test_ten_classes_are_the_offices():
    """--classes 10 writes the office's hierarchy, in the office's order."""
    office = tomllib.loads((SCENARIOS / "office.toml").read_text())["classes"]
    assert class_hierarchy(10) == office
    assert list(class_hierarchy(10)) == list(office)


@pytest.mark.parametrize("k", [1, 3, 10, 11, 20, 30, MAX_CLASSES])
def test_class_hierarchy_has_k_primary_classes(k):
    """Every k up to the catalogue gives a tree with k primary classes and no empty group."""
    tree = class_hierarchy(k)
    leaves = {c for subs in tree.values() for c in subs} - set(tree)
    assert len(leaves) == k
    assert all(subs for subs in tree.values())


@pytest.mark.parametrize(
    "objects, expected", [(1, 1), (5, 5), (50, 10), (100, 10), (200, 20), (300, 30), (9999, 43)]
)
def test_default_classes(objects, expected):
    """One class per ten objects, at least ten (not more than the objects), at most 43."""
    assert default_classes(objects) == expected


def test_time_limit_grows_with_area():
    """100 units on the office's 15x15, in proportion to rows x cols elsewhere."""
    assert time_limit_units((15, 15)) == 100
    assert time_limit_units((30, 30)) == 400
    assert time_limit_units((41, 56)) == round(100 * 41 * 56 / 225)


def test_leftover_objects_are_listed():
    """objects % classes objects beyond per_class are listed, one more of each first class."""
    doc = tomllib.loads(generate_scenario(GenerateRequest(4, (15, 15), 53, seed=0)))
    assert doc["generate"]["per_class"] == 5
    assert [o["name"] for o in doc["objects"]] == ["laptop6", "desktop6", "monitor6"]
    assert {o["room"] for o in doc["objects"]} <= set(doc["map"]["rooms"].values())


@pytest.mark.parametrize(
    "req, option",
    [
        (GenerateRequest(30, (15, 15), 50), "rooms"),
        (GenerateRequest(0, (15, 15), 50), "rooms"),
        (GenerateRequest(53, (200, 200), 50), "rooms"),
        (GenerateRequest(4, (6, 15), 50), "size"),
        (GenerateRequest(4, (15, 15), 0), "objects"),
        (GenerateRequest(4, (15, 15), 1000), "objects"),
        (GenerateRequest(4, (15, 15), 5, classes=6), "classes"),
        (GenerateRequest(4, (15, 15), 500, classes=MAX_CLASSES + 1), "classes"),
        (GenerateRequest(4, (15, 15), 50, classes=0), "classes"),
        (GenerateRequest(4, (15, 15), 50, seed=-1), "seed"),
    ],
)
def test_bad_requests_name_their_option(req, option):
    """Rooms that cannot fit, zero objects, too many objects, ... name the option at fault."""
    with pytest.raises(GenerateError, match=f"^--{option}: ") as err:
        generate_scenario(req)
    assert err.value.option == option


@pytest.mark.parametrize("text", ["15", "15x", "x15", "15x15x2", "a x b", "-3x9", ""])
def test_malformed_size(text):
    """A size that is not ROWSxCOLS names --size."""
    with pytest.raises(GenerateError, match=r"^--size: "):
        parse_size(text)


def test_grid_mission_runs_on_a_generated_floor(tmp_path):
    """A grid mission on a generated 8-room floor runs to a decision."""
    from bt.runner import RunOptions, build_run, run_mission

    s = _write(tmp_path, GenerateRequest(8, (25, 25), 60, seed=5))
    doc = run_mission(build_run(s, RunOptions(sim="grid", seed=2, time_limit_units=40)))
    assert doc["outcome"] in ("found", "absent", "timeout")
    assert doc["decisions"] > 0 and doc["path_length_m"] > 0
    assert doc["true_cell"] is not None
