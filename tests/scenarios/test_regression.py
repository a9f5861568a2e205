"""Scenario regression tests: each scenario here is run on both backends and must keep its
outcome. A PyBullet mission drives under physics in DIRECT mode."""

from __future__ import annotations

from pathlib import Path

import pytest

from bt.runner import RunOptions, build_run, run_mission
from robot.scenario import load_scenario

HERE = Path(__file__).parent

# scenario file -> (outcome, max error in cells) expected on the grid backend
GRID_EXPECTED = {
    "two_rooms.toml": ("found", 1),
    "closed_lab.toml": ("found", 1),
}


def _run(name: str, sim: str, **opts) -> dict:
    run = build_run(load_scenario(HERE / name), RunOptions(sim=sim, **opts))
    return run_mission(run)


def _stable(doc: dict) -> dict:
    """The outcome document without its wall-clock fields."""
    return {k: v for k, v in doc.items() if k not in ("wall_s", "planning_s_per_decision")}


@pytest.mark.parametrize("name", sorted(GRID_EXPECTED))
def test_grid_regression(name):
    """The grid backend keeps each scenario's expected outcome."""
    outcome, max_error = GRID_EXPECTED[name]
    doc = _run(name, "grid")
    assert doc["outcome"] == outcome, doc
    assert doc["error_cells"] is not None and doc["error_cells"] <= max_error


@pytest.mark.slow
def test_bullet_mission_localizes_target():
    """A PyBullet mission (DIRECT) on the two-room world drives to the office and finds the
    monitor within one cell, having driven a real path."""
    doc = _run("two_rooms.toml", "bullet")
    assert doc["outcome"] == "found", doc
    assert doc["error_cells"] <= 1
    assert doc["path_length_m"] > 3.0


@pytest.mark.slow
def test_bullet_same_seed_same_outcome():
    """Two PyBullet missions from one seed give the same outcome document."""
    a = _run("two_rooms.toml", "bullet", seed=3)
    b = _run("two_rooms.toml", "bullet", seed=3)
    assert _stable(a) == _stable(b)
