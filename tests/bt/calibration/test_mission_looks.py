"""Missions' own looks at siblings, recorded for the resemblance's scale (grid missions here:
the recorder reads the mission, whatever its backend)."""

from __future__ import annotations

import json

import pytest

from bt.calibration.fit.mission_looks import LookRecorder
from bt.runner import RunOptions, build_run, run_mission
from robot.scenario.load import load_scenario


def test_each_look_records_the_instance_operators_answers_on_sibling_regions():
    """A record holds, per region with siblings of the target and not the target where the SP
    applied feature matching, those siblings (the nearest's distance is the region's) and the
    answer the scene gave, which the recorder reads off the SP."""
    run = build_run(load_scenario("office"), RunOptions(sim="grid", seed=100002, target="absent:*"))
    mission = run.mission
    rec = LookRecorder(mission, 100002)
    answers = []

    class Spy:
        def after_look(self, m):
            k = next(i for i, o in enumerate(m.sp_config.operators) if o.name == "features")
            answers.append({r: z for (o, r), z in m.scene.sp.applied.items() if o == k})

    mission.hooks = (*mission.hooks, rec, Spy())
    run_mission(run)
    target = mission.target
    names = {o.name: o for o in mission.world.objects}
    assert rec.records and not target.present
    for r in rec.records:
        assert r["case"] == "mission" and r["target"] == target.name and r["world"] == -1
        for reg in r["regions"]:
            assert reg["state"] == "distractor" and set(reg["ops"]) == {"features"}
            assert all(names[n].cls == target.cls for n, _ in reg["siblings"])
            assert reg["distance_m"] == min(d for _, d in reg["siblings"])
        assert {c[2] for c in r["cells"]} == set(range(len(r["regions"])))
    # each answer is the one the SP saw on that image region at that look
    assert len(answers) == rec.looks
    for r in rec.records:
        for reg in r["regions"]:
            assert answers[r["look"]][reg["region"]] == reg["ops"]["features"]
    json.dumps(rec.records)


@pytest.mark.slow
def test_calibration_collects_pybullet_missions_looks_in_seed_order():
    """collect_mission_looks runs one PyBullet mission a seed (an absent target for an even
    seed) and returns their records, each naming its seed."""
    from bt.calibration.fit.mission_looks import collect_mission_looks

    recs = collect_mission_looks([100000])
    assert recs and {r["seed"] for r in recs} == {100000}
    assert all(r["case"] == "mission" and r["regions"] for r in recs)
    assert [r["look"] for r in recs] == sorted(r["look"] for r in recs)
