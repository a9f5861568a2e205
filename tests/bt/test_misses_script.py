"""scripts/misses.py: a failed trial's end sorted by what its claim names."""

from __future__ import annotations

from robot.world import PlacedObject, Target, World
from tests.conftest import load_script
from tests.robot.bullet_worlds import HIERARCHY, small_plan

OBJECTS = (
    PlacedObject("printer1", "printer", (4, 3), "lab"),
    PlacedObject("printer2", "printer", (4, 6), "lab"),
    PlacedObject("laptop1", "laptop", (3, 2), "lab"),
)


def _world(present: bool = True) -> World:
    return World(
        floorplan=small_plan(),
        hierarchy=HIERARCHY,
        objects=OBJECTS if present else OBJECTS[1:],
        targets=(Target("printer1", "printer", present=present),),
        known=frozenset(),
        robot_start=(0, 1),
        seed=0,
    )


def test_each_end_is_named_by_where_the_claim_falls():
    m = load_script("misses")
    world = _world()
    assert m.kind_of(world, "timeout", (4, 3)) == "timeout"  # the best cell at the limit
    assert m.kind_of(world, "absent", None) == "ended absent"
    assert m.kind_of(world, "found", (5, 5)) == "next to a sibling"  # printer2 one cell off
    assert m.kind_of(world, "found", (5, 2)) == "target's room"
    assert m.kind_of(world, "found", (0, 4)) == "another room"  # the hallway
    assert m.kind_of(_world(present=False), "found", (4, 3)) == "claimed a cell"
    assert m.away_from_home(world) is False  # printer1 stands with its sibling
    assert m.away_from_home(_world(present=False)) is None


def test_the_summary_counts_kinds_and_times_only_the_claims():
    m = load_script("misses")
    rows = [
        {"point": "1.0", "kind": "timeout", "time_units": 100.5, "error_cells": 0,
         "away_from_home": False},
        {"point": "1.0", "kind": "another room", "time_units": 1.5, "error_cells": 7,
         "away_from_home": False},
        {"point": "1.0", "kind": "next to a sibling", "time_units": 30.5, "error_cells": 2,
         "away_from_home": True},
    ]  # fmt: skip
    got = m.summary(rows)["1.0"]
    assert got["failed"] == 3
    assert got["kinds"] == {"timeout": 1, "next to a sibling": 1, "another room": 1}
    assert got["claims_mean_time_units"] == 16.0 and got["claims_within_10_units"] == 1
    assert got["away_from_home"] == {"timeout": 0, "next to a sibling": 1, "another room": 0}
    assert got["timeouts_best_cell_the_target"] == 1


def test_a_missing_trials_file_is_a_usage_error(tmp_path, capsys):
    assert load_script("misses").main([str(tmp_path / "none.csv"), "h1-combined"]) == 2
    assert "none.csv: no such file" in capsys.readouterr().err
