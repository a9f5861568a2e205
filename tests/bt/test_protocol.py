"""The experiments' trial protocol (DESIGN 10): random starts shared by the points of a seed,
independent random streams, the H3 baseline's claim at the time limit, a fixed KB, and SPL."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from bt.experiments import EXPERIMENTS
from bt.experiments.trials import TrialSpec, run_trial
from bt.runner import RandomStreams, RunOptions, build_run, run_mission
from robot.scenario.load import load_scenario
from robot.scenario.worlds import build_world

OFFICE = load_scenario("office")


def _world(seed: int, **kw):
    return build_world(OFFICE, RandomStreams.from_seed(seed).world, targets=["*"], **kw)


def test_each_trial_draws_its_start_and_every_point_of_a_seed_shares_it():
    """The start is drawn per seed among free reachable cells, before the known objects, so
    every knowledge level of a seed has the same world, target and start."""
    starts = set()
    for seed in range(8):
        worlds = [_world(seed, knowledge_fraction=k, random_start=True) for k in (0.0, 0.5, 1.0)]
        assert len({w.robot_start for w in worlds}) == 1
        assert len({(w.target, tuple(o.cell for o in w.objects)) for w in worlds}) == 1
        assert [len(w.known) for w in worlds] == [0, 24, 49]
        start = worlds[0].robot_start
        plan = OFFICE.floorplan
        assert plan.passable[start] and not plan.door_mask[start]
        assert start not in {o.cell for o in worlds[0].objects}
        starts.add(start)
    assert len(starts) >= 6  # drawn, not the scenario's [robot].start
    assert _world(3).robot_start == OFFICE.robot_start  # without random_start


def test_trials_start_at_random_and_a_mission_drives_from_there():
    spec = TrialSpec("t", "p", "office", seed=5, human_presence_prob=0.0)
    assert spec.random_start
    run = build_run(OFFICE, RunOptions(sim="grid", seed=5, random_start=True))
    assert run.mission.backend.robot_cell() == run.world.robot_start != OFFICE.robot_start


def _first_step(human: bool):
    run = build_run(
        OFFICE,
        RunOptions(sim="grid", seed=11, fixed_kb=True, human_presence_prob=1.0 if human else 0.0),
    )
    m = run.mission
    if human:
        m.config = replace(m.config, entropy_threshold=0.0)
    while m.steps < 1:
        run.tree.tick()
    return m


def test_the_human_stream_leaves_the_sensing_stream_alone():
    """A question asked (its presence and answer drawn) before the first look changes nothing
    the sensor draws: with a fixed KB the answer moves no belief, the robot takes the same look,
    and the grid backend samples the same operator outputs."""
    asked, quiet = _first_step(True), _first_step(False)
    assert asked.human_queries == 1 and quiet.human_queries == 0
    assert asked.action is not None and quiet.action is not None
    assert asked.action.index == quiet.action.index
    np.testing.assert_array_equal(asked.search.evidence, quiet.search.evidence)


def test_the_h3_baseline_claims_absent_at_the_time_limit():
    """Without existence tracking an absent target can only be claimed absent when time runs
    out (the paper's baseline); the plain mission times out."""
    opts = dict(sim="grid", seed=2, target="absent:printer", existence="off", time_limit_units=12)
    base = run_mission(build_run(OFFICE, RunOptions(**opts, absent_at_time_limit=True)))
    plain = run_mission(build_run(OFFICE, RunOptions(**opts)))
    assert plain["outcome"] == "timeout" and not plain["success"]
    assert base["outcome"] == "absent" and base["success"] and base["claimed_cell"] is None
    assert base["time_units"] >= 12


def test_h3_points_fix_the_kb_and_only_the_baseline_claims_at_the_limit():
    specs = EXPERIMENTS["h3-absent"].specs(1, 0)
    assert all(s.fixed_kb and s.random_start for s in specs)
    assert {s.point for s in specs if s.absent_at_time_limit} == {"off/present", "off/absent"}


def test_a_fixed_kb_learns_no_locations():
    """With the KB fixed, what the robot sees and finds is not told: no revision."""
    opts = dict(sim="grid", seed=4, target="*", human_presence_prob=0.0)
    learning = run_mission(build_run(OFFICE, RunOptions(**opts)))
    fixed = run_mission(build_run(OFFICE, RunOptions(**opts, fixed_kb=True)))
    assert learning["kb_revisions"] > 0
    assert fixed["kb_revisions"] == 0


@pytest.mark.parametrize("target", ["*", "absent:printer"])
def test_spl_is_null_for_an_absent_target(target):
    row = run_trial(
        TrialSpec("t", "p", "office", seed=3, target=target, human_presence_prob=0.0,
                  time_limit_units=40.0)
    )  # fmt: skip
    if row["target_present"]:
        assert row["spl"] is not None and 0.0 <= row["spl"] <= 1.0
    else:
        assert row["spl"] is None
