"""Several targets in one mission: one look serves each, one charge a look, refused lists."""

from __future__ import annotations

import json

import numpy as np
import pytest

from asppomdp.errors import AspPomdpError
from bt.cli.main import main
from bt.mission import Mission
from bt.record.browser import load_page
from bt.runner import RunOptions, build_run, run_mission
from robot.scenario.expect import target_list
from robot.scenario.load import load_scenario
from tests.bt.record.pages import body_attrs, element, needs_chromium, text

PAIR = "printer3,monitor1"


def _run(target: str = PAIR, seed: int = 0):
    return build_run(load_scenario("office"), RunOptions(sim="grid", seed=seed, target=target))


def test_the_joint_gain_of_a_stack_is_the_sum_of_each_target_s():
    run = _run()
    m = run.mission
    m.query_kb()
    m.generate_prior()
    m.merge_prior()
    vs = m.search.vs
    rows = m.beliefs()
    assert rows.shape[0] == 2
    # the stack's logarithms are float32: within 1e-6 nats a target
    both = vs.info_gain(rows[0]) + vs.info_gain(rows[1])
    np.testing.assert_allclose(vs.info_gain(rows), both, rtol=0, atol=2e-6)
    assert int(np.argmax(vs.info_gain(rows))) == int(np.argmax(both))
    assert vs.info_gain_of(rows, 7) == pytest.approx(float(vs.info_gain(rows)[7]), abs=2e-6)
    m.kb.close()


def test_one_image_s_operators_reach_every_target_and_are_charged_once():
    """Each (operator, region) pair of the first look runs once for each target on the one
    scene, both targets' SPs and beliefs take its answers, and the mission is charged the
    pairs' cost once."""
    run = _run()
    m = run.mission
    seen: list[dict] = []
    real = Mission.update_beliefs

    def spy(self, k):
        runs = self.joint.runs
        before = {
            n: ts.search.belief.copy() for n, ts in ((t.target.name, t) for t in self.targets)
        }
        units = self.operator_units
        applied = [set(r.sp.applied) for _, _, r in runs]
        obs = real(self, k)
        seen.append(
            {
                "names": [n for n, _, _ in runs],
                "applied": applied,
                "charged": self.operator_units - units,
                "moved": {n: not np.allclose(before[n], ts.search.belief) for n, ts in
                          ((t.target.name, t) for t in self.targets)},
            }
        )  # fmt: skip
        return obs

    Mission.update_beliefs = spy  # type: ignore[method-assign]
    try:
        while not seen:
            run.tree.tick()
    finally:
        Mission.update_beliefs = real  # type: ignore[method-assign]
    look = seen[0]
    assert look["names"] == ["printer3", "monitor1"]
    a, b = look["applied"]
    assert a and a == b  # the same pairs, each applied to both targets' SPs
    ops = m.sp_config.operators
    assert look["charged"] == pytest.approx(sum(ops[o].cost_units for o, _ in a))
    assert look["moved"] == {"printer3": True, "monitor1": True}
    m.kb.close()


def test_a_decided_target_stops_counting_in_the_action_choice():
    """Once one target is decided, its belief is no part of the policy's: a belief made to
    pull every look its way changes nothing."""
    run = _run()
    m = run.mission
    while not any(ts.decided for ts in m.targets) and m.outcome is None:
        run.tree.tick()
    assert m.outcome is None, "the mission ended with both targets decided at once"
    done = next(ts for ts in m.targets if ts.decided)
    left = next(ts for ts in m.targets if not ts.decided)
    assert m.beliefs().shape == (1, left.search.belief.size)
    state = m.policy.rng.bit_generator.state
    plain = m.select_action()
    assert plain is not None
    # the decided target's belief split between a state no look of the choice sees and one
    # an other look sees: that look would teach it most, were it still counted
    vs = m.search.vs
    seen = set(vs.actions.view_states(plain.index).tolist())
    elsewhere = next(
        k for k in range(vs.actions.n_actions) if not seen & set(vs.actions.view_states(k).tolist())
    )
    s1 = int(vs.actions.view_states(elsewhere)[0])
    s2 = next(
        s
        for s in range(vs.n_states)
        if s not in seen and s not in set(vs.actions.view_states(elsewhere).tolist())
    )
    pull = np.zeros_like(done.search.belief)
    pull[[s1, s2]] = 0.5
    done.search.belief = pull
    m.policy.rng.bit_generator.state = state
    again = m.select_action()
    assert again is not None
    assert (again.viewpoint_cell, again.target_cell) == (plain.viewpoint_cell, plain.target_cell)
    # counted, it would have pulled the look away
    m.policy.rng.bit_generator.state = state
    both = m.policy.choose(np.stack([left.search.belief, pull]), m.backend.robot_cell(), vs)
    assert (both.viewpoint_cell, both.target_cell) != (plain.viewpoint_cell, plain.target_cell)
    m.kb.close()


def test_a_two_target_grid_mission_finds_both():
    run = _run(seed=3)
    doc = run_mission(run)
    assert [t["target"] for t in doc["targets"]] == ["printer3", "monitor1"]
    assert [t["outcome"] for t in doc["targets"]] == ["found", "found"]
    assert doc["success"] and doc["outcome"] == "found"
    assert all(t["error_cells"] <= 1 for t in doc["targets"])
    times = [t["time_units"] for t in doc["targets"]]
    assert max(times) == pytest.approx(doc["time_units"]) and min(times) < max(times)


def test_a_single_target_run_holds_its_one_entry():
    doc = run_mission(_run(target="printer3"))
    (entry,) = doc["targets"]
    for key in ("target", "outcome", "claimed_cell", "true_cell", "error_cells", "success"):
        assert entry[key] == doc[key]
    assert entry["time_units"] == doc["time_units"]


@pytest.mark.parametrize(
    ("text", "says"),
    [
        ("printer3,printer3", "'printer3' is named twice"),
        ("printer3,,monitor1", "entry 2"),
        ("", "entry 1"),
        ("*,printer3", "'*' draws its targets and stands alone"),
        ("*0", "'*0' is not"),
    ],
)
def test_malformed_target_lists_are_refused(text, says):
    with pytest.raises(AspPomdpError, match=says):
        target_list(text)


@pytest.mark.parametrize(
    ("text", "says"),
    [("printer3,printer3", "named twice"), ("printer3,nosuch", "'nosuch'"), ("", "empty")],
)
def test_run_refuses_a_bad_target_list_with_status_2(text, says, tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    assert main(["run", "--sim", "grid", "--target", text]) == 2
    assert says in capsys.readouterr().err
    assert list(tmp_path.iterdir()) == []


def test_a_scenario_names_several_targets_in_one_table(tmp_path):
    text = load_scenario("office").source
    src = (
        open(text)
        .read()
        .replace(
            '[[targets]]\nobject = "printer3"', '[[targets]]\nobjects = ["printer3", "monitor1"]'
        )
    )
    path = tmp_path / "two.toml"
    path.write_text(src)
    s = load_scenario(str(path))
    assert [t.object for t in s.targets] == ["printer3", "monitor1"]
    run = build_run(s, RunOptions(sim="grid", seed=3))
    assert [t.name for t in run.world.targets] == ["printer3", "monitor1"]
    run.mission.kb.close()
    bad = src.replace('objects = ["printer3", "monitor1"]', 'objects = ["printer3", "printer3"]')
    path.write_text(bad)
    with pytest.raises(AspPomdpError, match=r"targets\[0\]\.objects\[1\]"):
        load_scenario(str(path))


@pytest.mark.slow
def test_a_two_target_pybullet_mission_finds_both():
    """PyBullet: one mission drives, renders and processes its images for both targets."""
    run = build_run(
        load_scenario("office"), RunOptions(sim="bullet", seed=4, target="printer3,monitor1")
    )
    doc = run_mission(run)
    assert [(t["target"], t["outcome"]) for t in doc["targets"]] == [
        ("printer3", "found"),
        ("monitor1", "found"),
    ], doc["targets"]
    assert doc["success"] and all(t["error_cells"] == 0 for t in doc["targets"])


@pytest.fixture(scope="module")
def two_target_run(tmp_path_factory: pytest.TempPathFactory):
    out = tmp_path_factory.mktemp("two") / "run"
    argv = ["run", "office", "--sim", "grid", "--seed", "3", "--target", PAIR, "--json"]
    assert main([*argv, "--out", str(out)]) == 0
    return out


def test_the_trace_and_replay_show_every_target(two_target_run, capsys):
    lines = [json.loads(x) for x in (two_target_run / "trace.jsonl").read_text().splitlines()]
    header = lines[0]["world"]
    assert [t["name"] for t in header["targets"]] == ["printer3", "monitor1"]
    beliefs = [x["viewer"]["beliefs"] for x in lines[1:] if "beliefs" in x.get("viewer", {})]
    assert beliefs and set(beliefs[-1]) == {"printer3", "monitor1"}
    assert beliefs[-1]["printer3"] != beliefs[-1]["monitor1"]
    capsys.readouterr()
    assert main(["replay", str(two_target_run / "trace.jsonl")]) == 0
    out = capsys.readouterr().out
    assert "printer3" in out and "monitor1" in out and "targets" in out


@needs_chromium
def test_the_viewer_draws_the_chosen_target_s_belief(two_target_run):
    page = two_target_run / "viewer.html"
    a = load_page(page, "tick=60&digest=1&target=printer3").dom
    b = load_page(page, "tick=60&digest=1&target=monitor1").dom
    assert body_attrs(a)["data-errors"] == "0" and body_attrs(b)["data-errors"] == "0"
    assert "belief of printer3" in text(a, "map-caption")
    assert "belief of monitor1" in text(b, "map-caption")
    assert element(a, "map")[1]["data-digest"] != element(b, "map")[1]["data-digest"]
    # the KB panel says whom each question was about, and when each target was decided
    log = text(a, "kb-log")
    assert "asked where monitor1 is" in log and "printer3 decided: found" in log


def test_expect_bounds_apply_to_each_target(tmp_path, capsys):
    """An `[[expect]]` table of two targets: its bounds hold for each, and a miss names the
    target that missed."""
    base = open(load_scenario("office").source).read()
    table = (
        '\n[[expect]]\nname = "both"\nsim = "grid"\nseeds = [3]\n'
        f'target = "{PAIR}"\noutcome = "found"\nmax_error_cells = 1\n'
        '\n[[expect]]\nname = "both quickly"\nsim = "grid"\nseeds = [3]\n'
        f'target = "{PAIR}"\nmax_time_units = 10\n'
    )
    path = tmp_path / "two.toml"
    path.write_text(base + table)
    assert main(["check", str(path), "--no-artifacts", "--json"]) == 1
    doc = json.loads(capsys.readouterr().out)
    by = {x["expectation"]: x for x in doc["expectations"]}
    assert by["both"]["status"] == "pass"
    assert by["both quickly"]["status"] == "fail"
    (run,) = by["both quickly"]["runs"]
    assert any(m.startswith("monitor1: time_units") for m in run["misses"]), run
    assert not any(m.startswith("printer3") for m in run["misses"]), run
    assert [t["target"] for t in run["targets"]] == ["printer3", "monitor1"]
    bad = base + table.replace(PAIR, "printer3,printer3", 1)
    path.write_text(bad)
    assert main(["check", str(path), "--no-artifacts"]) == 2
    assert "'printer3' is named twice" in capsys.readouterr().err


def test_explain_refuses_a_mission_of_several_targets(two_target_run, capsys):
    capsys.readouterr()
    assert main(["explain", str(two_target_run)]) == 2
    err = capsys.readouterr().err
    assert "one target" in err and "printer3, monitor1" in err


def test_star_n_draws_distinct_objects_and_star_1_is_star():
    from bt.streams import RandomStreams
    from robot.scenario.worlds import build_world

    office = load_scenario("office")

    def draw(text: str, seed: int):
        w = build_world(office, RandomStreams.from_seed(seed).world, targets=target_list(text))
        return [t.name for t in w.targets], w.known, w.robot_start

    for seed in range(5):
        names, _, _ = draw("*5", seed)
        assert len(set(names)) == 5
        assert draw("*1", seed) == draw("*", seed)
        assert draw("*3", seed)[0] == names[:3]  # one draw after another, from the seed
    with pytest.raises(AspPomdpError, match="'\\*51': 50 objects to draw from"):
        draw("*51", 0)


def test_run_prints_a_row_a_target(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    assert main(["run", "--sim", "grid", "--seed", "3", "--target", PAIR, "--no-artifacts"]) == 0
    out = capsys.readouterr().out
    for name in ("printer3", "monitor1"):
        (row,) = [line for line in out.splitlines() if line.strip("│ ").startswith(name)]
        assert "found at" in row and "error 0" in row
