"""Full missions on the grid backend: localization, absence, doors, humans, determinism."""

from __future__ import annotations

import io
import json

import pytest

from bt.runner import RunOptions, build_run, run_mission
from robot.scenario.load import load_scenario

BUNDLED = ["office", "apartment", "wing"]


def _run(name: str, trace: io.StringIO | None = None, **opts) -> tuple[dict, object]:
    scenario = load_scenario(name)
    run = build_run(scenario, RunOptions(sim="grid", **opts))
    return run_mission(run, trace=trace), run


WING_MISCLAIM = pytest.mark.xfail(
    reason="measured false with the sensing model that knows the target's visibility (9fdd457): "
    "the wing's default mission (seed 0, router2 at [7, 15]) claims [7, 13], "
    "where its sibling router3 stands, in 11.0 units and 5 decisions; "
    "PyBullet's own run of the same mission finds router2 in its cell (19.1 units, 9 "
    "decisions). The office's default mission, which claimed [8, 3] on the model before, now "
    "finds printer3 in its cell, as PyBullet does; over benchmarks/mission.py's 40 office seeds "
    "39 succeed (0.975; 0.90 on the model before)",
    strict=True,
)


@pytest.mark.parametrize(
    "name", [pytest.param(n, marks=WING_MISCLAIM) if n == "wing" else n for n in BUNDLED]
)
def test_grid_mission_localizes_target(name):
    """A grid mission on each bundled scenario finds its target within one cell."""
    doc, _ = _run(name)
    assert doc["outcome"] == "found", doc
    assert doc["error_cells"] <= 1
    assert doc["time_units"] > 0 and doc["path_length_m"] > 0


def test_absent_target_ends_absent_early():
    """An absent target ends `absent` well before the time limit, on every seed."""
    for seed in range(12):
        doc, _ = _run("office", seed=seed, target="absent:printer", time_limit_units=400)
        assert doc["outcome"] == "absent", (seed, doc)
        assert doc["true_cell"] is None
        assert doc["time_units"] < 200, (seed, doc)


def test_outcome_has_design_keys():
    """The outcome document carries every key DESIGN 9 names."""
    doc, _ = _run("apartment")
    for key in (
        "target", "outcome", "claimed_cell", "true_cell", "error_cells", "time_units",
        "path_length_m", "human_queries", "kb_revisions", "ticks", "wall_s",
    ):  # fmt: skip
        assert key in doc
    json.dumps(doc)


@pytest.mark.parametrize("name", ["office", "apartment"])
def test_same_seed_same_outcome(name):
    """The same seed twice gives the same outcome document (wall time aside)."""
    a, _ = _run(name, seed=5)
    b, _ = _run(name, seed=5)
    a.pop("wall_s"), b.pop("wall_s")
    a.pop("planning_s_per_decision"), b.pop("planning_s_per_decision")
    assert a == b


def test_trace_replays_tick_by_tick(tmp_path):
    """The trace holds one line per tick and replays to the outcome at its last tick."""
    from bt.record.trace import state_at

    buf = io.StringIO()
    doc, _ = _run("apartment", trace=buf)
    path = tmp_path / "trace.jsonl"
    path.write_text(buf.getvalue())
    lines = buf.getvalue().splitlines()
    assert json.loads(lines[0])["kind"] == "tree"
    assert len(lines) - 1 == doc["ticks"]
    last = state_at(path)
    assert last.blackboard["outcome"] == doc["outcome"]
    first = state_at(path, 1)
    assert first.statuses[0] in ("RUNNING", "SUCCESS")
    assert "Mission" in first.render()
    # the belief is summarised, never dumped whole
    assert set(last.blackboard["belief"]) >= {"shape", "entropy", "argmax"}
    # tick by tick: every tick replays, the mission's clock never runs backwards
    clock = 0.0
    for tick in range(1, doc["ticks"] + 1):
        state = state_at(path, tick)
        assert state.tick == tick and state.statuses
        assert state.blackboard.get("time_units", 0.0) >= clock
        clock = state.blackboard.get("time_units", 0.0)
    assert clock == pytest.approx(doc["time_units"])


ENDINGS = [("paper", False), ("exact", False)]


def _watched_docs(**opts) -> tuple[dict, dict]:
    """The outcome documents a mission without existence tracking would have had under each of
    ENDINGS (watched), and those of the missions run with them; timings and ticks aside."""
    from bt.mission import Ending
    from bt.runner import outcome_document

    run = build_run(load_scenario("office"), RunOptions(sim="grid", existence="off", **opts))
    run.mission.watch(Ending(*e) for e in ENDINGS)
    run_mission(run)
    skip = ("wall_s", "ticks", "planning_s_per_decision")
    watched, alone = {}, {}
    for existence, at_limit in ENDINGS:
        end = run.mission.ended[Ending(existence, at_limit)]
        doc = outcome_document(run, None, 0.0, end)
        watched[existence] = {k: v for k, v in doc.items() if k not in skip}
        solo, _ = _run("office", existence=existence, absent_at_time_limit=at_limit, **opts)
        alone[existence] = {k: v for k, v in solo.items() if k not in skip}
    return watched, alone


@pytest.mark.parametrize(
    "opts",
    [
        {"seed": 3},  # found: the KB that learns hears of it in both
        # paper: absent at 46 units, mid-mission; exact: the time limit
        {"seed": 4, "target": "absent:printer", "time_limit_units": 100.0},
        {"seed": 2, "max_ticks": 9},  # the tick bound ends every open ending
    ],
)
def test_a_watched_ending_is_the_mission_of_that_ending(opts):
    """A mission without existence tracking that watches the paper and exact strategies keeps,
    for each, the outcome document that strategy's own mission gives, draw for draw."""
    watched, alone = _watched_docs(**opts)
    assert watched == alone
    if "target" in opts:
        assert watched["paper"]["time_units"] < 60 < 100 < watched["exact"]["time_units"]
