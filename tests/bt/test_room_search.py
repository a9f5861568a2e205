"""Coarse to fine (bt/room_search.py): grid missions that follow an ASP plan of the rooms."""

from __future__ import annotations

import multiprocessing
import os
import threading
import time

import numpy as np
import py_trees
import pytest
import tomllib

from bt.runner import RunOptions, build_run, run_mission
from bt.tree import blackboard_keys, build_tree
from robot.scenario.generate import GenerateRequest, generate_scenario
from robot.scenario.load import Scenario, load_scenario, parse_scenario
from tests.conftest import REPO

CLOSED_LAB = REPO / "tests" / "scenarios" / "closed_lab.toml"


def _plans(doc: dict) -> list[dict]:
    return [e for e in doc["events"] if e["event"] == "plan"]


def test_office_with_the_asp_planner_finds_its_target():
    """The office's grid mission with ``planner="asp"`` finds its target, planning at the start
    over every room."""
    run = build_run(load_scenario("office"), RunOptions(sim="grid", planner="asp"))
    doc = run_mission(run)
    assert doc["outcome"] == "found", doc
    assert doc["error_cells"] <= 1
    plans = _plans(doc)
    assert plans[0]["reason"] == "start"
    assert sorted(plans[0]["rooms"]) == sorted(run.world.floorplan.rooms)
    assert all(p["expected_cost"] > 0 for p in plans)


def test_flat_mission_makes_no_plan():
    """The default (``planner="none"``) mission records no plan."""
    doc = run_mission(build_run(load_scenario("office"), RunOptions(sim="grid")))
    assert _plans(doc) == []


def test_replan_after_a_door_found_closed():
    """The KB points at the lab, whose door is closed: the plan starts there, the robot finds
    the door closed, and the replan, with no human near, leaves the lab to the end."""
    run = build_run(load_scenario(str(CLOSED_LAB)), RunOptions(sim="grid", planner="asp"))
    doc = run_mission(run)
    plans = _plans(doc)
    assert plans[0]["current"] == "lab", plans[0]
    closed = [p for p in plans if p["reason"] == "door found closed"]
    assert closed, [p["reason"] for p in plans]
    assert closed[0]["current"] != "lab" and closed[0]["rooms"][-1] == "lab", closed[0]
    assert closed[0]["deferred"] == ["lab"] and closed[0]["asks"] == []
    assert not [e for e in doc["events"] if e["event"] == "question"]
    assert doc["outcome"] in ("found", "absent", "timeout")


def test_a_human_near_is_asked_to_open_the_closed_door():
    """The target is in the lab, whose one door is closed, and a human is always near (the
    entropy trigger off, so only the plan asks): after the robot finds the door closed, the
    plan asks the human to open it and searches the lab first; the question is asked (its
    time charged, its answer told to the KB), the human opens the door, and the robot finds
    the target in the lab."""
    opts = RunOptions(
        sim="grid", planner="asp", target="printer1", seed=4,
        human_presence_prob=1.0, entropy_threshold=1.0,
    )  # fmt: skip
    run = build_run(load_scenario(str(CLOSED_LAB)), opts)
    doc = run_mission(run)
    plans = _plans(doc)
    closed = [p for p in plans if p["reason"] == "door found closed"]
    assert closed, [p["reason"] for p in plans]
    lab_door = run.world.floorplan.doors_of("lab")[0].cell
    assert closed[0]["human_near"] and closed[0]["current"] == "lab", closed[0]
    assert closed[0]["asks"] == [f"door {lab_door[0]},{lab_door[1]}"]
    asked = [e for e in doc["events"] if e["event"] == "question"]
    assert [(e["request"], e["room"], e["accessible"]) for e in asked] == [("open", "lab", True)]
    assert doc["human_queries"] == 1
    assert run.mission.backend.is_room_open("lab")
    assert "lab" not in run.mission.kb.snapshot().inaccessible
    after = plans[plans.index(closed[0]) + 1]
    assert after["reason"] == "human's answer" and after["current"] == "lab", after
    assert doc["outcome"] == "found", doc
    assert run.world.floorplan.room_of(tuple(doc["claimed_cell"])) == "lab"


def _generated(rooms: int, seed: int) -> Scenario:
    req = GenerateRequest(rooms, (30, 30), 20, seed=seed)
    return parse_scenario(tomllib.loads(generate_scenario(req)), f"generated {rooms} rooms")


def test_views_go_into_the_current_room():
    """Every VS action chosen under a plan looks into the plan's current room (on a floor of
    ten rooms with no knowledge, where the flat policy's views go elsewhere)."""
    opts = RunOptions(sim="grid", planner="asp", knowledge_fraction=0.0, max_ticks=3000)
    run = build_run(_generated(10, 3), opts)
    bb = py_trees.blackboard.Client(name="test")
    for key in ("plan", "action"):
        bb.register_key(key, access=py_trees.common.Access.READ)
    m, checked = run.mission, 0
    grid = m.search.grid
    for _ in range(3000):
        run.tree.tick()
        if m.outcome is not None:
            break
        action = bb.get("action") if bb.exists("action") else None
        plan = bb.get("plan") if bb.exists("plan") else None
        if action is None or plan is None or plan["current"] is None:
            continue
        rooms = grid.state_room[m.search.vs.actions.view_states(action["index"])]
        assert grid.room_names.index(plan["current"]) in set(np.asarray(rooms).tolist())
        checked += 1
    assert checked > 0


def test_select_action_in_a_room_looks_into_it():
    """Asked for each office room in turn, the policy picks a view into that room, not into
    the likeliest one."""
    run = build_run(load_scenario("office"), RunOptions(sim="grid", planner="asp"))
    m = run.mission
    m.query_kb()
    m.generate_prior()
    m.merge_prior()
    grid = m.search.grid
    for room in grid.room_names:
        action = m.select_action(room)
        assert action is not None
        rooms = grid.state_room[m.search.vs.actions.view_states(action.index)]
        assert grid.room_names.index(room) in set(np.asarray(rooms).tolist()), room


@pytest.mark.parametrize("planner", ["none", "asp"])
def test_tree_shows_plan_rooms_only_with_the_planner(planner):
    """``build_tree("asp")`` adds "Plan rooms", which writes ``plan`` for "Select VS action";
    the default tree is today's."""
    root = build_tree(planner)
    names = [n.name for n in root.iterate()]
    keys = {e["key"]: e for e in blackboard_keys(root)}
    if planner == "none":
        assert "Plan rooms" not in names and "plan" not in keys
    else:
        assert names.index("Plan rooms") + 1 == names.index("Select VS action")
        assert keys["plan"] == {
            "key": "plan",
            "writers": ["Plan rooms"],
            "readers": ["Select VS action"],
        }


def _burn(seconds: float) -> None:
    end = time.perf_counter() + seconds
    while time.perf_counter() < end:
        pass


def _same_run_part(doc: dict) -> dict:
    """The outcome document less its wall-clock measures (DESIGN 9)."""
    return {k: v for k, v in doc.items() if k not in ("wall_s", "planning_s_per_decision")}


def test_a_planned_mission_is_the_same_under_load():
    """Same seed, same run: a planned mission on a generated floor of 30 rooms, its target
    absent (37 plans, of 30 rooms down to one, most cut short by the solver's bound), gives the
    same outcome document again while processes burn every core alongside it, for the plan's
    bound is the solver's work, not the clock's."""
    req = GenerateRequest(30, (60, 60), 40, seed=0)
    scenario = parse_scenario(tomllib.loads(generate_scenario(req)), "generated 30 rooms")
    opts = RunOptions(
        sim="grid", planner="asp", seed=1, target="absent:*", existence="paper",
        human_presence_prob=0.0,
    )  # fmt: skip
    quiet = run_mission(build_run(scenario, opts))
    assert quiet["outcome"] == "absent"
    assert len(_plans(quiet)) > 20 and not all(p["optimal"] for p in _plans(quiet))
    ctx = multiprocessing.get_context("spawn")
    burners = [ctx.Process(target=_burn, args=(120.0,)) for _ in range(2 * (os.cpu_count() or 1))]
    for b in burners:
        b.start()
    try:
        threading.Thread(target=_burn, args=(10.0,), daemon=True).start()
        loaded = run_mission(build_run(scenario, opts))
    finally:
        for b in burners:
            b.terminate()
        for b in burners:
            b.join()
    assert _same_run_part(loaded) == _same_run_part(quiet)


@pytest.mark.slow
@pytest.mark.parametrize("world", ["office", "generated"])
def test_pybullet_with_the_asp_planner_finds_its_target(world):
    """PyBullet: the office's mission and one on a generated floor of ten rooms (seed 1) with
    ``planner="asp"`` find their targets, following plans over the rooms."""
    scenario = load_scenario("office") if world == "office" else _generated(10, 0)
    opts = RunOptions(sim="bullet", planner="asp", seed=None if world == "office" else 1)
    run = build_run(scenario, opts)
    doc = run_mission(run)
    assert doc["outcome"] == "found", doc
    assert doc["error_cells"] <= 1
    assert _plans(doc)[0]["reason"] == "start"
