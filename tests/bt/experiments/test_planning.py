"""The planning experiment: its points, its paired report, and the flat trials' rows as they
were."""

from __future__ import annotations

from pathlib import Path

from bt.experiments import EXPERIMENTS
from bt.experiments.definitions import PLANNERS, PLANNING_CASES, PLANNING_FLOORS
from bt.experiments.report import markdown_table, planning_pairs, summarise
from bt.experiments.trials import TrialSpec, run_trial
from robot.scenario.load import load_scenario


def test_points_pair_every_world_and_case_with_both_planners():
    """Office and the 10-, 20-, 30-room floors, three cases, both planners; one seed list."""
    specs = EXPERIMENTS["planning"].specs(2, 5)
    points = {s.point for s in specs}
    worlds = ["office", *(f"{n}-rooms" for n in PLANNING_FLOORS)]
    assert points == {f"{w}/{c}/{p}" for w in worlds for c in PLANNING_CASES for p in PLANNERS}
    assert {s.seed for s in specs} == {5, 6}
    for s in specs:
        assert s.planner == s.point.rsplit("/", 1)[1]
        assert (s.target == "absent:*") == ("/absent/" in s.point)
        assert (s.knowledge_fraction == 0.0) == ("/no-knowledge/" in s.point)
    thirty = next(s for s in specs if s.point.startswith("30-rooms"))
    assert Path(thirty.scenario).is_file()
    assert len(load_scenario(thirty.scenario).floorplan.rooms) == 30


def test_flat_rows_have_no_planner_column():
    """A flat trial's row is the paper's (no planner column); a planned one names its planner."""
    flat = run_trial(TrialSpec("t", "p", "office", seed=1, human_presence_prob=0.0))
    planned = run_trial(
        TrialSpec("t", "p", "office", seed=1, human_presence_prob=0.0, planner="asp")
    )
    assert "planner" not in flat and planned["planner"] == "asp"
    assert planned["outcome"] == "found"


def _row(point: str, seed: int, success: bool, time: float) -> dict:
    return {
        "point": point, "seed": seed, "target": "x", "success": success, "time_units": time,
        "path_length_m": 2 * time, "decisions": time / 2, "outcome": "found", "spl": 0.5,
        "error_cells": 0, "human_queries": 0, "planning_s_per_decision": 0.01,
    }  # fmt: skip


def test_pairs_compare_the_trials_both_solved():
    """Time, path and decision ratios are over the trials both planners solved."""
    rows = [
        _row("a/absent/none", 0, True, 10.0),
        _row("a/absent/asp", 0, True, 6.0),
        _row("a/absent/none", 1, True, 20.0),
        _row("a/absent/asp", 1, False, 50.0),
        _row("a/absent/none", 2, True, 30.0),
        _row("a/absent/asp", 2, True, 18.0),
    ]
    pairs = planning_pairs(rows)["a/absent"]
    assert pairs["trials"] == 3 and pairs["success"] == [3, 2] and pairs["solved_by_both"] == 2
    assert pairs["time_ratio"] == 0.6 and pairs["path_ratio"] == 0.6
    assert pairs["time_diff_ci95"] is not None and pairs["time_diff_ci95"][1] < 0
    table = markdown_table(summarise(EXPERIMENTS["planning"], rows))
    assert "| a/absent | 3 | 3, 2 | 0.60 |" in table
