"""Scenario regression tests. What each world here must show lives in its own file, as
``[[expect]]`` tables that the asppomdp pytest plugin collects (one test per table, from the
folders of ``asppomdp_scenarios`` in pyproject.toml); what a table cannot say is tested here."""

from __future__ import annotations

from pathlib import Path

import pytest

from bt.runner import RunOptions, build_run, run_mission
from robot.scenario.load import load_scenario

HERE = Path(__file__).parent


def _run(name: str, sim: str, **opts) -> dict:
    run = build_run(load_scenario(HERE / name), RunOptions(sim=sim, **opts))
    return run_mission(run)


def _stable(doc: dict) -> dict:
    """The outcome document without its wall-clock fields."""
    return {k: v for k, v in doc.items() if k not in ("wall_s", "planning_s_per_decision")}


def test_every_scenario_here_has_expectations():
    """Each world in this folder states what its runs must show, so the plugin tests it."""
    for path in sorted(HERE.glob("*.toml")):
        assert load_scenario(path).expectations, path.name


@pytest.mark.slow
def test_bullet_same_seed_same_outcome():
    """Two PyBullet missions from one seed give the same outcome document, having driven a real
    path under physics."""
    a = _run("two_rooms.toml", "bullet", seed=3)
    b = _run("two_rooms.toml", "bullet", seed=3)
    assert _stable(a) == _stable(b)
    assert a["path_length_m"] > 3.0
