"""Scenario files: the bundled ones load, and malformed ones are refused naming their key."""

from __future__ import annotations

import copy
from pathlib import Path

import pytest
import tomllib

from asppomdp.errors import ScenarioError
from robot.scenario.load import load_scenario, load_scenario_shared, parse_scenario
from tests.conftest import SCENARIOS

BUNDLED = sorted(p.stem for p in SCENARIOS.glob("*.toml"))


@pytest.mark.parametrize("name", BUNDLED)
def test_bundled_scenarios_load(name):
    """Every bundled scenario validates and every room has a door."""
    s = load_scenario(name)
    assert s.name == name
    assert {d.room for d in s.floorplan.doors} == set(s.floorplan.rooms)


def test_office_matches_design():
    """The office is the paper's 15x15 grid with four 5x5 rooms and fifty objects."""
    s = load_scenario("office")
    assert s.floorplan.shape == (15, 15)
    assert [len(s.floorplan.cells_of(r)) for r in s.floorplan.rooms] == [25] * 4
    assert len(s.object_names()) == 50
    assert len(s.hierarchy.primary) == 10


def _office() -> dict:
    return tomllib.loads((SCENARIOS / "office.toml").read_text())


def _set(doc: dict, path: str, value) -> None:
    keys = path.split(".")
    for k in keys[:-1]:
        doc = doc.setdefault(k, {})
    if value is _DELETE:
        del doc[keys[-1]]
    else:
        doc[keys[-1]] = value


_DELETE = object()
GRID = _office()["map"]["grid"]

MALFORMED = [
    ("unknown top-level key", lambda d: d.update(colour="red"), "colour"),
    ("unknown nested key", lambda d: _set(d, "map.colour", 1), "map.colour"),
    ("missing map", lambda d: d.pop("map"), "map"),
    ("missing robot start", lambda d: _set(d, "robot.start", _DELETE), "robot.start"),
    ("negative cell size", lambda d: _set(d, "map.cell_size_m", -1.0), "map.cell_size_m"),
    (
        "ragged grid",
        lambda d: _set(d, "map.grid", GRID.replace("...............\n", "..\n", 1)),
        "map.grid",
    ),
    (
        "unknown grid char",
        lambda d: _set(d, "map.grid", GRID.replace("aaaaa", "aaxaa", 1)),
        "map.grid",
    ),
    (
        "legend letter unused",
        lambda d: _set(d, "map.rooms", {**d["map"]["rooms"], "z": "attic"}),
        "map.rooms.z",
    ),
    (
        "room name not a constant",
        lambda d: _set(d, "map.rooms", {**d["map"]["rooms"], "a": "Lab 1"}),
        "map.rooms.a",
    ),
    (
        "duplicate room name",
        lambda d: _set(d, "map.rooms", {**d["map"]["rooms"], "b": "lab"}),
        "map.rooms.b",
    ),
    (
        "door between two rooms",
        lambda d: _set(d, "map.grid", GRID.replace(".#aaaaa#bbbbb#.", ".#aaaaa+bbbbb#.", 1)),
        "map.grid",
    ),
    (
        "room without a way in",
        lambda d: _set(d, "map.grid", GRID.replace(".####+###+####.", ".#############.", 1)),
        "map.rooms",
    ),
    (
        "class cycle",
        lambda d: _set(d, "classes", {**d["classes"], "printer": ["imaging"]}),
        "classes",
    ),
    (
        "class with two parents",
        lambda d: _set(d, "classes", {**d["classes"], "telecom": ["phone", "router", "printer"]}),
        "classes.printer",
    ),
    (
        "duplicate subclass",
        lambda d: _set(d, "classes", {**d["classes"], "telecom": ["phone", "phone"]}),
        "classes.telecom",
    ),
    (
        "object of unknown class",
        lambda d: d.update(objects=[{"name": "x1", "class": "toaster", "room": "lab"}]),
        "objects[0].class",
    ),
    (
        "object both cell and room",
        lambda d: d.update(
            objects=[{"name": "x1", "class": "printer", "room": "lab", "cell": [2, 2]}]
        ),
        "objects[0]",
    ),
    (
        "object on a wall",
        lambda d: d.update(objects=[{"name": "x1", "class": "printer", "cell": [1, 1]}]),
        "objects[0].cell",
    ),
    (
        "object outside grid",
        lambda d: d.update(objects=[{"name": "x1", "class": "printer", "cell": [40, 1]}]),
        "objects[0].cell",
    ),
    (
        "object in unknown room",
        lambda d: d.update(objects=[{"name": "x1", "class": "printer", "room": "attic"}]),
        "objects[0].room",
    ),
    (
        "five objects in one cell",
        lambda d: d.update(
            objects=[{"name": f"x{i}", "class": "printer", "cell": [2, 2]} for i in range(5)]
        ),
        "objects[4].cell",
    ),
    (
        "duplicate object name",
        lambda d: d.update(objects=[{"name": "x1", "class": "printer", "room": "lab"}] * 2),
        "objects[1].name",
    ),
    (
        "generated name clash",
        lambda d: d.update(objects=[{"name": "printer1", "class": "printer", "room": "lab"}]),
        "generate",
    ),
    ("robot on a wall", lambda d: _set(d, "robot.start", [1, 1]), "robot.start"),
    ("robot outside grid", lambda d: _set(d, "robot.start", [0, 99]), "robot.start"),
    ("unknown target", lambda d: _set(d, "targets", [{"object": "printer9"}]), "targets[0].object"),
    (
        "absent target without class",
        lambda d: _set(d, "targets", [{"absent": True}]),
        "targets[0].class",
    ),
    (
        "human rates not summing to 1",
        lambda d: _set(d, "human.answers", {"correct": 0.7, "unknown": 0.2, "wrong": 0.2}),
        "human.answers",
    ),
    (
        "presence probability above 1",
        lambda d: _set(d, "human.presence_prob", 1.5),
        "human.presence_prob",
    ),
    (
        "knowledge fraction above 1",
        lambda d: _set(d, "knowledge.fraction", 2.0),
        "knowledge.fraction",
    ),
    (
        "unknown known object",
        lambda d: _set(d, "knowledge.known", ["nothing1"]),
        "knowledge.known[0]",
    ),
    ("missing rule file", lambda d: _set(d, "knowledge.rules", ["nope.lp"]), "knowledge.rules[0]"),
    ("missing sensing model", lambda d: _set(d, "sensing.model", "nope.json"), "sensing.model"),
    ("unknown policy", lambda d: _set(d, "search.policy", "oracle"), "search.policy"),
    ("seed not an integer", lambda d: _set(d, "scenario.seed", "seven"), "scenario.seed"),
    (
        "generated object named like a room",
        lambda d: _set(d, "map.rooms", dict(d["map"]["rooms"], a="printer1")),
        "generate",
    ),
    (
        "listed object named like a class",
        lambda d: _set(d, "objects", [{"name": "laptop", "class": "printer", "room": "lab"}]),
        "objects[0].name",
    ),
]


@pytest.mark.parametrize("label, mutate, key", MALFORMED, ids=[m[0] for m in MALFORMED])
def test_malformed_scenario_names_its_key(label, mutate, key):
    """Each malformed scenario is refused with a ScenarioError that names the key at fault."""
    doc = copy.deepcopy(_office())
    mutate(doc)
    with pytest.raises(ScenarioError) as info:
        parse_scenario(doc, "bad.toml", base_dir=SCENARIOS)
    assert info.value.source == "bad.toml"
    assert info.value.key.startswith(key), (info.value.key, str(info.value))
    assert str(info.value).startswith("bad.toml: ")


def test_toml_syntax_error_names_file(tmp_path: Path):
    """A file that is not TOML is refused naming the file."""
    bad = tmp_path / "broken.toml"
    bad.write_text("[scenario\nname = 1\n")
    with pytest.raises(ScenarioError, match=r"broken\.toml: toml"):
        load_scenario(bad)


def test_missing_file_is_refused():
    """A scenario name that is neither a file nor bundled is refused."""
    with pytest.raises(ScenarioError, match="no such scenario"):
        load_scenario("no_such_scenario_here")


def test_validate_and_run_agree_on_a_name_that_is_two_things(tmp_path: Path, capsys):
    """A generated object named like a room is refused by `scenario validate` as by `run`,
    before anything runs, naming the file and the key."""
    from bt.cli.main import main

    text = (SCENARIOS / "office.toml").read_text(encoding="utf-8")
    bad = tmp_path / "clash.toml"
    bad.write_text(text.replace('a = "lab"', 'a = "printer1"'), encoding="utf-8")
    validate = ["scenario", "validate", str(bad)]
    run = ["run", str(bad), "--sim", "grid", "--out", str(tmp_path / "run")]
    for argv in (validate, run):
        assert main(argv) == 2
        err = capsys.readouterr().err
        assert str(bad) in err and "generate" in err and "printer1" in err
    assert not (tmp_path / "run").exists()


def test_a_shared_scenario_is_loaded_again_when_its_file_changes(tmp_path: Path):
    path = tmp_path / "office.toml"
    text = (SCENARIOS / "office.toml").read_text(encoding="utf-8")
    path.write_text(text, encoding="utf-8")
    first = load_scenario_shared(path)
    assert load_scenario_shared(path) is first  # same bytes: validated once
    assert first == load_scenario(path)
    path.write_text(text.replace("time_limit = 100", "time_limit = 60"), encoding="utf-8")
    changed = load_scenario_shared(path)
    assert changed.time_limit_units == 60 and first.time_limit_units == 100
    path.write_text(text.replace("[map]", "[map]\nbogus = 1"), encoding="utf-8")
    with pytest.raises(ScenarioError, match=r"map\.bogus"):
        load_scenario_shared(path)
