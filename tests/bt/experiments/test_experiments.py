"""Experiments: specs share seeds across points, and every experiment writes CSV, JSON, PNG."""

from __future__ import annotations

import csv
import hashlib
import json
from pathlib import Path

import pytest

import asppomdp
from bt.cli.main import main
from bt.experiments import EXPERIMENTS
from bt.experiments.report import markdown_table, wilson, write_csv
from bt.experiments.trials import (
    TIMINGS,
    TrialSpec,
    execute,
    progress_lines,
    run_trial,
    time_left,
)
from tests.conftest import REPO

TWO_ROOMS = str(REPO / "tests" / "scenarios" / "two_rooms.toml")


def test_points_share_seeds():
    """Trial i of every point uses seed seed0 + i (common random numbers)."""
    specs = EXPERIMENTS["merging"].specs(3, 10)
    by_point: dict[str, list[int]] = {}
    for s in specs:
        by_point.setdefault(s.point, []).append(s.seed)
    assert set(by_point) == {"bayesian", "none", "trust", "dirichlet"}
    assert all(seeds == [10, 11, 12] for seeds in by_point.values())


def test_trial_is_deterministic():
    """One spec run twice gives the same row (wall time aside)."""
    spec = TrialSpec("t", "p", "apartment", seed=4, human_presence_prob=0.0)
    a, b = run_trial(spec), run_trial(spec)
    for row in (a, b):
        row.pop("wall_s"), row.pop("planning_s_per_decision")
    assert a == b


def test_local_executor_keeps_spec_order():
    """Two worker processes return rows in the order of their specs."""
    specs = [TrialSpec("t", str(i), "apartment", seed=i, human_presence_prob=0.0) for i in range(4)]
    seen = []
    rows = execute(specs, 2, "local", lambda spec, row: seen.append((spec.point, row["point"])))
    assert [r["point"] for r in rows] == ["0", "1", "2", "3"]
    assert sorted(seen) == [(p, p) for p in ("0", "1", "2", "3")]  # each row with its spec


def _assert_rows_are_the_trials_run_alone(rows, specs):
    """Each row is what running its trial by itself gives, timings and ``same_as`` aside."""
    for row, spec in zip(rows, specs, strict=True):
        solo = run_trial(spec)
        assert {k: v for k, v in row.items() if k not in TIMINGS} == {
            k: v for k, v in solo.items() if k not in TIMINGS
        }


def test_trials_alike_but_for_the_human_take_a_mission_that_decides_as_they_would():
    """H2's points of a seed and H1-combined's at H2's knowledge run as one group: a trial
    whose human settings a mission already run would have decided every trigger with as it did
    takes its row (same_as the experiment and point that ran), and every row is what running
    that trial alone gives, timings aside; other trials all run."""
    specs = [
        *EXPERIMENTS["h2-human"].specs(5, 0),
        *EXPERIMENTS["h1-combined"].specs(5, 0),
        *EXPERIMENTS["merging"].specs(1, 0),
    ]
    rows = execute(specs, 2, "local", lambda spec, row: None)
    _assert_rows_are_the_trials_run_alone(rows, specs)
    reused = [r for r in rows if r["same_as"] is not None]
    by = {(r["experiment"], r["point"], r["seed"]): r for r in rows}
    assert any(not r["same_as"].startswith(r["experiment"] + ":") for r in reused)
    assert all(r["experiment"] == "h2-human" or r["point"] == "0.2" for r in reused)
    assert 0 < len(reused) < 55 + 5
    for r in reused:  # the mission it took ran, for the same seed
        source = by[(*r["same_as"].split(":"), r["seed"])]
        assert source["same_as"] is None and source["wall_s"] == r["wall_s"]


def test_an_h3_seeds_strategies_are_one_mission_watched_to_each_ending():
    """H3's existence strategies of a seed and case run one mission, without existence
    tracking, that watches the other two endings: each takes the row the mission had when it
    would have ended (same_as the point that ran), which is what running it alone gives,
    timings aside; an absent target's paper strategy ends before the time limit."""
    specs = EXPERIMENTS["h3-absent"].specs(4, 0)
    rows = execute(specs, 1, "local", lambda spec, row: None)
    _assert_rows_are_the_trials_run_alone(rows, specs)
    by = {(r["point"], r["seed"]): r for r in rows}
    for r in rows:
        strategy, _, case = r["point"].partition("/")
        if strategy == "off":
            assert r["same_as"] is None
            continue
        assert r["same_as"] == f"h3-absent:off/{case}"
        source = by[(f"off/{case}", r["seed"])]
        assert r["time_units"] <= source["time_units"] and r["wall_s"] <= source["wall_s"]
    earlier = [r for r in rows if r["point"] == "paper/absent" and r["outcome"] == "absent"]
    assert any(r["time_units"] < by[("off/absent", r["seed"])]["time_units"] for r in earlier)


def test_ray_executor_without_ray_is_a_clear_error(monkeypatch, capsys):
    """--executor ray without Ray installed exits 2 naming the extra to install."""
    import builtins

    real_import = builtins.__import__

    def no_ray(name, *args, **kwargs):
        if name == "ray":
            raise ImportError("no ray here")
        return real_import(name, *args, **kwargs)

    monkeypatch.setattr(builtins, "__import__", no_ray)
    code = main(["experiment", "h1-asp", "--trials", "1", "--executor", "ray", "--json"])
    assert code == 2
    assert "asppomdp[ray]" in capsys.readouterr().err


def test_progress_lines_say_the_time_left_at_the_rate_so_far(capsys, monkeypatch):
    """A line every 5% of the trials, the time left extrapolated from the rate so far, and
    none at the end."""
    import bt.experiments.trials as trials

    now = [0.0]
    monkeypatch.setattr(trials.time, "perf_counter", lambda: now[0])
    line = progress_lines("h2-human", 40)
    for _ in range(40):
        now[0] += 10.0  # 10 s a trial
        line(None)
    lines = capsys.readouterr().err.splitlines()
    assert len(lines) == 20
    assert lines[0] == "h2-human: 2/40 trials, 20 s, about 6 min left"
    assert lines[-2] == "h2-human: 38/40 trials, 380 s, about 20 s left"
    assert lines[-1] == "h2-human: 40/40 trials, 400 s"
    assert time_left(5.0, 0, 10) == "" and time_left(5.0, 10, 10) == ""
    assert time_left(60.0, 1, 3) == ", about 2 min left"


def test_wilson_interval():
    """The Wilson interval brackets the rate and narrows with more trials."""
    lo, hi = wilson(80, 100)
    assert lo < 0.8 < hi
    lo2, hi2 = wilson(800, 1000)
    assert hi2 - lo2 < hi - lo


@pytest.mark.parametrize("name", ["h1-asp", "h1-combined", "merging", "h2-human", "h3-absent"])
def test_experiment_writes_csv_json_and_png(name, tmp_path, capsys):
    """A small run of each grid experiment writes one CSV row per trial, a summary with every
    point, and a PNG plot."""
    out = tmp_path / name
    code = main(
        ["experiment", name, "--trials", "2", "--jobs", "1", "--scenario", "apartment",
         "--out", str(out), "--json"]
    )  # fmt: skip
    assert code == 0
    summary = json.loads(capsys.readouterr().out)
    exp = EXPERIMENTS[name]
    with (out / "trials.csv").open() as fh:
        rows = list(csv.DictReader(fh))
    n_points = len(summary["points"])
    assert len(rows) == 2 * n_points
    assert json.loads((out / "summary.json").read_text())["experiment"] == exp.name
    assert (out / f"{name}.png").read_bytes()[:4] == b"\x89PNG"
    for point in summary["points"].values():
        assert point["trials"] == 2
    # docs/EXPERIMENTS.md's table of it: a header, a rule, and one row a point (a strategy)
    table = markdown_table(summary).splitlines()
    n_rows = len(summary["pooled"]) if name == "h3-absent" else n_points
    assert len(table) == 2 + n_rows
    assert all(line.count("|") == table[0].count("|") for line in table)
    if name == "h1-combined":
        assert table[2].startswith("| 0% | ")
    # the record names its files relative to its folder, and what made it
    assert all((out / f).is_file() for f in summary["files"].values())
    assert not any(Path(f).is_absolute() for f in summary["files"].values())
    made = summary["provenance"]
    assert made["version"] == asppomdp.__version__
    assert made["commit"] is None or len(made["commit"]) == 40
    model = made["sensing_models"]["apartment"]
    assert model["file"] == "pomdp/data/sensing_default.json"
    assert (
        model["sha256"]
        == hashlib.sha256(
            (REPO / "pomdp" / "data" / "sensing_default.json").read_bytes()
        ).hexdigest()
    )


@pytest.mark.slow
def test_robot_baselines_on_pybullet(tmp_path, capsys):
    """robot-baselines drives PyBullet missions for each strategy and reports time ratios."""
    out = tmp_path / "rb"
    code = main(
        ["experiment", "robot-baselines", "--trials", "1", "--jobs", "2", "--scenario",
         TWO_ROOMS, "--targets", "monitor1", "--out", str(out), "--json"]
    )  # fmt: skip
    assert code == 0
    summary = json.loads(capsys.readouterr().out)
    ratios = summary["time_ratio_vs_ours"]
    assert ratios["ours"] == pytest.approx(1.0)
    assert set(ratios) == {"ours", "pomdp-only", "heuristic"}
    assert summary["sim"] == "bullet"


GRID_RB_ARGV = ["experiment", "robot-baselines", "--trials", "2", "--jobs", "1", "--scenario",
                TWO_ROOMS, "--targets", "monitor1", "--json"]  # fmt: skip


@pytest.fixture(scope="module")
def grid_robot_baselines(tmp_path_factory):
    """robot-baselines' 2 trials a strategy on the two-room world, on the grid (``--sim
    grid``): the run folder and the printed summary, shared by the tests that read them."""
    import contextlib
    import io

    out = tmp_path_factory.mktemp("rb") / "run"
    printed = io.StringIO()
    with contextlib.redirect_stdout(printed):
        assert main([*GRID_RB_ARGV, "--sim", "grid", "--out", str(out)]) == 0
    return out, json.loads(printed.getvalue())


@pytest.mark.xdist_group("grid-robot-baselines")  # one worker runs their shared run
def test_sim_runs_an_experiment_on_the_other_backend(grid_robot_baselines, tmp_path, capsys):
    """--sim grid runs robot-baselines' trials on the grid: the same trials (seeds, targets,
    strategies) as on PyBullet, their rows and summary saying which backend ran them."""
    out, summary = grid_robot_baselines
    assert summary["sim"] == "grid"
    with open(out / "trials.csv", newline="") as fh:
        rows = list(csv.DictReader(fh))
    assert {r["sim"] for r in rows} == {"grid"}
    assert sorted((r["point"], r["seed"]) for r in rows) == sorted(
        (p, s) for p in ("ours", "pomdp-only", "heuristic") for s in ("0", "1")
    )
    assert {r["policy"] for r in rows if r["point"] == "heuristic"} == {"heuristic"}
    assert main([*GRID_RB_ARGV, "--sim", "gazebo", "--out", str(tmp_path / "x")]) == 2
    assert "gazebo" in capsys.readouterr().err
    assert not (tmp_path / "x").exists()


def test_bad_experiment_input_exits_2(capsys, tmp_path):
    """Zero trials or a bad scenario are refused with exit 2 before anything runs."""
    assert main(["experiment", "h1-asp", "--trials", "0", "--out", str(tmp_path / "x")]) == 2
    assert "--trials" in capsys.readouterr().err
    assert main(["experiment", "h1-asp", "--scenario", "nope", "--out", str(tmp_path / "y")]) == 2
    assert not (tmp_path / "x").exists() and not (tmp_path / "y").exists()


@pytest.mark.slow
def test_ray_executor_matches_local(tmp_path, capsys):
    """With Ray installed, --executor ray gives the same summary as local worker processes."""
    ray = pytest.importorskip("ray")
    docs = {}
    for executor in ("local", "ray"):
        out = tmp_path / executor
        argv = ["experiment", "h1-asp", "--trials", "3", "--jobs", "2", "--executor", executor,
                "--scenario", "apartment", "--out", str(out), "--json"]  # fmt: skip
        assert main(argv) == 0
        docs[executor] = json.loads(capsys.readouterr().out)["points"]
    ray.shutdown()
    assert docs["local"] == docs["ray"]


def test_unknown_target_is_refused_before_any_trial(tmp_path, capsys):
    """A target the scenario lacks is a user error (exit 2) found before workers start."""
    argv = ["experiment", "robot-baselines", "--trials", "1", "--targets", "ghost1",
            "--out", str(tmp_path / "rb")]  # fmt: skip
    assert main(argv) == 2
    assert "ghost1" in capsys.readouterr().err
    assert not (tmp_path / "rb").exists()


def test_scenario_error_survives_a_process_boundary():
    """A ScenarioError raised in a worker process pickles back whole."""
    import pickle

    from asppomdp.errors import ScenarioError

    err = pickle.loads(pickle.dumps(ScenarioError("f.toml", "targets", "unknown object")))
    assert str(err) == "f.toml: targets: unknown object" and err.key == "targets"


def test_time_ratios_use_trials_both_strategies_solved():
    """A trial one strategy failed counts for neither: ratios pair solved trials by seed."""
    from bt.experiments.report import _solved_by_both, _time_ratios

    rows = [
        {"point": "ours", "seed": 1, "target": "a", "success": True, "time_units": 10.0},
        {"point": "ours", "seed": 2, "target": "a", "success": True, "time_units": 20.0},
        {"point": "ours", "seed": 3, "target": "a", "success": False, "time_units": 100.0},
        {"point": "heuristic", "seed": 1, "target": "a", "success": True, "time_units": 25.0},
        {"point": "heuristic", "seed": 2, "target": "a", "success": False, "time_units": 100.0},
        {"point": "heuristic", "seed": 3, "target": "a", "success": True, "time_units": 30.0},
    ]
    ratios = _time_ratios(rows)
    assert ratios["ours"] == pytest.approx(1.0)
    assert ratios["heuristic"] == pytest.approx(2.5)  # seed 1 only
    assert _solved_by_both(rows) == {"heuristic": 1, "ours": 2}


@pytest.mark.slow
def test_baselines_take_longer_than_ours_by_the_papers_factors():
    """robot-baselines' claim, on the grid backend (the same sensor model as PyBullet): the
    paper's POMDP only takes ~1.6x and its heuristic ~2.4x our time. Over trials both solved,
    the grid gives 1.77x and 1.88x at 4 trials a target (this test) and 1.62x and 1.96x at 30
    (docs/figures/runs/robot-baselines-30-grid.json); PyBullet, the experiment's backend, 1.58x
    and 1.95x on the same 30 a target. Until the model knew how much of the target a view shows
    (9fdd457) this test gave 1.36x and 1.45x and was marked xfail."""
    from dataclasses import replace as dc_replace

    from bt.experiments.definitions import EXPERIMENTS
    from bt.experiments.report import _time_ratios
    from bt.experiments.trials import run_trial

    specs = EXPERIMENTS["robot-baselines"].specs(4, 0, None, None)
    rows = [run_trial(dc_replace(s, sim="grid")) for s in specs]
    ratios = _time_ratios(rows)
    assert ratios["pomdp-only"] is not None and ratios["pomdp-only"] >= 1.4
    assert ratios["heuristic"] is not None and ratios["heuristic"] >= 1.8


@pytest.mark.slow
def test_experiment_all_runs_the_six_with_an_index(tmp_path, capsys):
    """``experiment all`` runs every experiment in one pool and indexes their outputs."""
    out = tmp_path / "all"
    code = main(
        ["experiment", "all", "--trials", "1", "--robot-trials", "1", "--jobs", "2",
         "--scenario", TWO_ROOMS, "--targets", "monitor1", "--out", str(out), "--json"]
    )  # fmt: skip
    assert code == 0
    index = json.loads(capsys.readouterr().out)
    names = [e["experiment"] for e in index["experiments"]]
    assert names == sorted(n for n, e in EXPERIMENTS.items() if e.in_all)
    assert index["wall_s"] > 0
    assert json.loads((out / "index.json").read_text())["wall_s"] == index["wall_s"]
    md = (out / "index.md").read_text()
    for e in index["experiments"]:
        folder = out / e["experiment"]
        summary = json.loads((folder / "summary.json").read_text())
        assert summary["experiment"] == e["experiment"]
        assert (folder / f"{e['experiment']}.png").read_bytes()[:4] == b"\x89PNG"
        assert f"({e['experiment']}/{e['experiment']}.png)" in md
        assert all((out / f).is_file() for f in e["files"].values())
        assert markdown_table(summary) in md  # the tables docs/EXPERIMENTS.md gives
        assert all(p["trials"] >= 1 for p in e["points"].values())
    robot = next(e for e in index["experiments"] if e["experiment"] == "robot-baselines")
    assert set(robot["time_ratio_vs_ours"]) == {"ours", "pomdp-only", "heuristic"}


def test_robot_trials_is_only_for_all(capsys, tmp_path):
    code = main(["experiment", "h1-asp", "--robot-trials", "2", "--out", str(tmp_path / "x")])
    assert code == 2
    assert "--robot-trials" in capsys.readouterr().err
    assert not (tmp_path / "x").exists()


@pytest.mark.xdist_group("grid-robot-baselines")
def test_paired_runs_compare_two_runs_trial_by_trial(grid_robot_baselines, tmp_path):
    """Two runs of one experiment pair on (point, seed, target): a trial scored differently,
    a longer time and a trial only one run holds each show, and gzipped trials read alike."""
    import gzip
    import subprocess
    import sys

    from bt.experiments.report import paired_runs, read_trials

    out, _ = grid_robot_baselines
    rows = read_trials(out / "trials.csv")
    same = paired_runs(rows, rows)
    assert same["trials"] == 6 and same["success_agree"] == 6 and same["unpaired"] == [0, 0]
    assert all(p["time_diff_mean"] == 0.0 for p in same["points"].values())

    with open(out / "trials.csv", newline="") as fh:
        raw = list(csv.DictReader(fh))
    changed = [dict(r) for r in raw if not (r["point"] == "ours" and r["seed"] == "1")]
    flip = next(r for r in changed if r["point"] == "heuristic" and r["seed"] == "0")
    flip["success"] = str(flip["success"] != "True")
    flip["time_units"] = str(float(flip["time_units"]) + 5.0)
    b = tmp_path / "b.trials.csv.gz"
    with gzip.open(b, "wt", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=list(raw[0]))
        w.writeheader()
        w.writerows(changed)
    doc = paired_runs(rows, read_trials(b))
    assert doc["unpaired"] == [1, 0] and doc["trials"] == 5
    assert doc["points"]["ours"]["trials"] == 1
    heur = doc["points"]["heuristic"]
    assert heur["success_agree"] == 1
    assert heur["time_diff_mean"] == pytest.approx(2.5)  # +5 on one of two trials

    assert doc["success_agree"] == 4

    def compare(*paths):
        cmd = [sys.executable, "scripts/compare_runs.py", *map(str, paths)]
        return subprocess.run(cmd, cwd=REPO, capture_output=True, text=True, check=False)

    done = compare(out, b)
    assert done.returncode == 0, done.stderr
    assert "4 of 5 paired trials scored alike; unpaired 1 in A, 0 in B" in done.stdout
    assert "| heuristic | 2 |" in done.stdout
    missing = compare(out, tmp_path / "nowhere")
    assert missing.returncode == 2 and "nowhere" in missing.stderr


def test_false_detections_counts_what_absent_target_looks_said():
    """scripts/false_detections.py: on absent targets every "detected" look is false; the
    totals add up over the trials, and an unknown point is refused with exit 2."""
    import subprocess
    import sys

    def script(*args):
        cmd = [sys.executable, "scripts/false_detections.py", *args]
        return subprocess.run(cmd, cwd=REPO, capture_output=True, text=True, check=False)

    done = script("--sim", "grid", "--seeds", "0-2")
    assert done.returncode == 0, done.stderr
    doc = json.loads(done.stdout)
    rows = doc["rows"]
    assert [r["seed"] for r in rows] == [0, 1, 2] and doc["trials"] == 3
    assert doc["looks"] == sum(r["looks"] for r in rows) > 0
    assert doc["false_detections"] == sum(r["false_detections"] for r in rows)
    assert all(r["outcome"] in ("absent", "timeout", "found") for r in rows)
    # "not here" raises the belief in absence, look by look
    assert all(r["absence_log_odds_per_negative"] > 0 for r in rows)
    bad = script("--point", "exact/nowhere", "--seeds", "0-0")
    assert bad.returncode == 2 and "exact/nowhere" in bad.stderr


def test_paired_points_pairs_cases_seeds_and_targets(tmp_path):
    """scripts/paired_points.py: B − A over the trials both points ran, H3's strategies
    paired case by case; a point no trial holds is refused with exit 2."""
    import subprocess
    import sys

    sys.path.insert(0, str(REPO / "scripts"))
    from paired_points import paired_points

    def row(point, seed, success, time):
        return {"point": point, "seed": str(seed), "target": f"t{seed}",
                "success": success, "time_units": time}  # fmt: skip

    rows = [row("paper/present", 0, True, 10.0), row("paper/absent", 0, True, 40.0),
            row("off/present", 0, True, 12.0), row("off/absent", 0, False, 100.0),
            row("paper/present", 1, False, 30.0), row("off/present", 1, True, 20.0),
            row("off/absent", 2, True, 100.0)]  # fmt: skip
    doc = paired_points(rows, "off", "paper")
    assert doc["pairs"] == 3  # off/absent seed 2 has no paper trial
    assert doc["success"] == [2, 2] and doc["only_a_solved"] == 1 and doc["only_b_solved"] == 1
    assert doc["success_diff"] == 0.0
    assert doc["time_diff"] == pytest.approx((-2.0 - 60.0 + 10.0) / 3, abs=1e-3)
    with pytest.raises(ValueError, match="'none'"):
        paired_points(rows, "off", "none")
    errors = {"0": "3", "1": "", "2": "0"}  # seed 1's trials claimed nothing
    for r in rows:
        r["error_cells"] = errors[r["seed"]] if r["point"].startswith("off") else "9"
    near = paired_points(rows, "off", "paper", within=5)
    assert near["success"] == [2, 0] and near["only_a_solved"] == 2

    path = tmp_path / "trials.csv"
    write_csv(path, rows)

    def script(*args):
        cmd = [sys.executable, "scripts/paired_points.py", *args]
        return subprocess.run(cmd, cwd=REPO, capture_output=True, text=True, check=False)

    done = script(str(tmp_path), "off", "paper")
    assert done.returncode == 0, done.stderr
    assert "3 pairs; successes off 2, paper 2" in done.stdout
    bad = script(str(path), "off", "none")
    assert bad.returncode == 2 and "'none'" in bad.stderr
