"""The sensing model against a backend's answers on missions' own looks (grid missions here:
on the grid the recorder must reproduce the very rates the backend sampled with)."""

from __future__ import annotations

import math

import pytest

from bt.calibration.fit.looks import FitRecorder, collect_look_fit, replay_looks, summarise
from bt.experiments import EXPERIMENTS
from bt.runner import RunOptions, build_run, grid_sensing, run_mission
from robot.scenario.load import load_scenario


def test_on_the_grid_each_record_is_labelled_and_rated_as_the_backend_sampled_it():
    """Per look, the recorder's state, distance and rate of every applied operator's region
    equal what the grid's own scene used to draw the answer (the scene's labels and
    GridSensing.rate), and the answer is the scene's."""
    run = build_run(load_scenario("office"), RunOptions(sim="grid", seed=3, target="*"))
    mission = run.mission
    sensing = grid_sensing(run.world, mission.sensing)
    rec = FitRecorder(mission, sensing, {"seed": 3})
    truth = []

    class Spy:
        def after_look(self, m):
            scene = m.scene.scene
            states = scene.region_states(m.target.cls)
            ops = [o.name for o in m.sp_config.operators]
            for (k, r), z in sorted(m.scene.sp.applied.items()):
                state, d, th = states[r]
                sibs = scene._siblings[(m.target.cls, m.target.name)][r]
                p = m.backend.sensing.rate(
                    ops[k], state, d, th, sibs, m.target.name, scene.target_visible(m.target.name)
                )
                truth.append((ops[k], r, state, round(d, 4), z, round(p, 6)))

    mission.hooks = (*mission.hooks, rec, Spy())
    run_mission(run)
    got = [
        (r["operator"], r["region"], r["state"], r["distance_m"], r["detected"], r["p_model"])
        for r in rec.records
    ]
    assert len(got) > 10 and got == truth
    assert {r["state"] for r in rec.records} >= {"target", "empty"}
    shares = [r["visible_fraction"] for r in rec.records if r["state"] == "target"]
    assert shares and all(0.0 <= f <= 1.0 for f in shares)
    assert all(r["visible_fraction"] is None for r in rec.records if r["state"] != "target")
    angles = [r["oblique_deg"] for r in rec.records if r["state"] == "target"]
    assert all(0.0 <= a <= 45.0 for a in angles)
    assert all(r["camera_pitch_deg"] is None for r in rec.records)  # the grid has no attitude
    assert rec.looks == mission.steps


def test_the_grid_fits_its_own_model_and_a_wrong_model_is_caught():
    """On grid missions of the robot baselines the observed positives stay within chance of
    the expected ones for every operator and state; rating the same looks with features
    matching at half its rate on the target shows as a large positive z."""
    specs = [s for s in EXPERIMENTS["robot-baselines"].specs(4, 0) if s.point == "ours"]
    records, trials = collect_look_fit(specs, "grid")
    assert len(trials) == len(specs) == 20 and all(t["looks"] > 0 for t in trials)
    fit = summarise(records, (0.0, 1.0, 2.0, 3.0))
    for op, states in fit.items():
        for state, cell in states.items():
            assert cell["z"] is None or abs(cell["z"]) < 3.5, (op, state, cell)
    target = fit["features"]["target"]
    assert target["n"] > 20
    assert sum(c["n"] for c in target["by_distance"].values()) == target["n"]
    halved = [
        {**r, "p_model": r["p_model"] / 2}
        if r["operator"] == "features" and r["state"] == "target"
        else r
        for r in records
    ]
    assert summarise(halved)["features"]["target"]["z"] > 3.5


def test_summarise_counts_bins_and_scores_the_difference():
    rows = [
        {"operator": "colour", "state": "target", "distance_m": d, "detected": z, "p_model": p}
        for d, z, p in [(0.5, True, 0.9), (1.2, True, 0.8), (5.0, False, 0.5), (9.0, True, 0.5)]
    ]
    fit = summarise(rows, (0.0, 1.0, 2.0, 3.0))["colour"]["target"]
    assert (fit["n"], fit["observed"], fit["expected"]) == (4, 3, 2.7)
    var = 0.9 * 0.1 + 0.8 * 0.2 + 0.25 + 0.25
    assert fit["z"] == pytest.approx(round(0.3 / math.sqrt(var), 2))
    assert {k: v["n"] for k, v in fit["by_distance"].items()} == {"0-1": 1, "1-2": 1, "2+": 2}
    assert "distractor" not in summarise(rows)["colour"]


def test_summarise_splits_the_target_by_the_share_seen():
    rows = [
        {"operator": "features", "state": "target", "distance_m": 2.0, "detected": z,
         "p_model": p, "visible_fraction": f}
        for f, z, p in [(0.1, False, 0.05), (0.1, False, 0.05), (1.0, True, 0.9), (0.6, True, 0.3)]
    ]  # fmt: skip
    got = summarise(rows)["features"]["target"]["by_visible"]
    assert {k: (v["n"], v["observed"]) for k, v in got.items()} == {
        "0-0.25": (2, 0), "0.5-0.75": (1, 1), "0.999-1": (1, 1)
    }  # fmt: skip


def test_summarise_splits_the_target_by_the_labels_obliqueness():
    rows = [
        {"operator": "features", "state": "target", "distance_m": 2.0, "detected": z,
         "p_model": 0.5, "oblique_deg": a}
        for a, z in [(5.0, True), (12.0, True), (40.0, False), (45.0, True)]
    ]  # fmt: skip
    got = summarise(rows)["features"]["target"]["by_oblique"]
    assert {k: (v["n"], v["observed"]) for k, v in got.items()} == {"0-30": (2, 2), "35-45": (2, 1)}


@pytest.mark.slow
def test_replayed_looks_stand_the_robot_where_the_mission_looked():
    """A grid mission's looks at its target, rendered again in PyBullet with the robot stood
    by hand at each recorded pose: every look at the target comes back with the rig's answer,
    a level camera at the rig's height, and the target's cell mostly in the region the grid
    put it in (the grid's pinhole and PyBullet's agree)."""
    spec = next(s for s in EXPERIMENTS["robot-baselines"].specs(1, 0) if s.point == "ours")
    records, _ = collect_look_fit([spec], "grid")
    mine = [r for r in records if r["state"] == "target"]
    assert mine
    rows = replay_looks((spec, records))
    assert [(r["look"], r["operator"]) for r in rows] == [
        (r["look"], r["operator"]) for r in sorted(mine, key=lambda r: r["look"])
    ]
    assert all(isinstance(r["rig_detected"], bool) for r in rows)
    assert all(
        r["rig_detected"] == (r["rig_score"] >= 0.5) for r in rows if r["operator"] == "features"
    )
    assert {r["target_side"] for r in rows} <= {0, 1, 2, 3}
    assert {r["rig_camera_pitch_deg"] for r in rows} == {15.0}
    assert {r["rig_camera_roll_deg"] for r in rows} == {0.0}
    same = sum(r["rig_target_region"] == r["region"] for r in rows)
    assert same >= 0.8 * len(rows)
