"""``run --start``: a trial's row reruns from its columns; a bad start exits 2 saying why."""

from __future__ import annotations

import csv
import json
import math

import pytest

from bt.cli.main import main
from bt.experiments.trials import ROW_KEYS, TIMINGS

# the office with nobody in: the experiments' trials have no human (DESIGN 10), and `run`
# takes a scenario's human as it is; its KB knows a drawn half of the objects, drawn after the
# start, so a rerun meets the trial's KB only if the start is drawn as the trial drew it
NOBODY = "[human]\npresence_prob = 0.5"


@pytest.fixture(scope="module")
def scenario(tmp_path_factory):
    from robot.scenario.load import BUNDLED_DIR

    text = (BUNDLED_DIR / "office.toml").read_text()
    assert NOBODY in text
    path = tmp_path_factory.mktemp("scenario") / "office.toml"
    path.write_text(text.replace(NOBODY, "[human]\npresence_prob = 0.0"))
    return path


def _run_json(capsys, argv: list[str]) -> dict:
    assert main(["run", *argv, "--no-artifacts", "--json"]) == 0
    return json.loads(capsys.readouterr().out)


def test_a_trial_reruns_from_its_rows_columns(tmp_path, capsys, scenario):
    """Every row of a small grid robot-baselines run: `run` with the row's scenario, seed,
    target, strategies, time limit and start gives the row's outcome back."""
    out = tmp_path / "exp"
    argv = ["experiment", "robot-baselines", "--sim", "grid", "--trials", "3", "--jobs", "1",
            "--scenario", str(scenario), "--targets", "printer3", "--out", str(out),
            "--json"]  # fmt: skip
    assert main(argv) == 0
    capsys.readouterr()
    with (out / "trials.csv").open() as fh:
        rows = list(csv.DictReader(fh))
    starts = {(r["start_row"], r["start_col"]) for r in rows}
    assert len(starts) > 1  # the trials drew their starts
    for row in rows:
        doc = _run_json(capsys, [
            row["scenario"], "--sim", row["sim"], "--seed", row["seed"],
            "--target", row["target"], "--policy", row["policy"], "--merge", row["merge"],
            "--existence", row["existence"], "--time-limit", row["time_limit_units"],
            "--start", f"{row['start_row']},{row['start_col']},{row['start_heading']}",
        ])  # fmt: skip
        assert doc["start"] == {
            "cell": [int(row["start_row"]), int(row["start_col"])],
            "heading_deg": float(row["start_heading"]),
        }
        compared = [k for k in ROW_KEYS if k in doc and k not in TIMINGS]
        assert len(compared) == 11
        for key in compared:
            got = "" if doc[key] is None else str(doc[key])
            assert got == row[key], (key, row["point"], row["seed"])


def test_the_start_is_where_the_robot_starts(capsys):
    """The outcome names the start given; without one, the scenario's, facing east."""
    doc = _run_json(capsys, ["apartment", "--sim", "grid"])
    assert doc["start"] == {"cell": [5, 9], "heading_deg": 0.0}
    doc = _run_json(capsys, ["apartment", "--sim", "grid", "--start", "6,2,90"])
    assert doc["start"] == {"cell": [6, 2], "heading_deg": 90.0}
    assert doc["path_length_m"] > 0


def test_the_heading_turns_the_robot_in_pybullet():
    """PyBullet's robot stands at the start's cell, facing its heading."""
    from bt.runner import RunOptions, build_run
    from robot.scenario.load import load_scenario

    run = build_run(load_scenario("apartment"), RunOptions(sim="bullet", start=(6, 2),
                                                          start_heading_deg=90.0))  # fmt: skip
    try:
        pose = run.mission.backend.robot_pose()
        assert run.world.floorplan.xy_to_cell(pose.x, pose.y) == (6, 2)
        assert abs(pose.yaw - math.pi / 2) < 0.05
    finally:
        run.mission.backend.close()
        run.mission.kb.close()


@pytest.mark.parametrize(
    ("value", "says"),
    [
        ("99,1", "--start: [99, 1] is outside the map (9 rows, 12 columns)"),
        ("0,0", "--start: [0, 0] is a wall"),
        ("2,7", "--start: [2, 7] is a closed door"),
        ("a,b", "--start: 'a,b': ROW and COL must be whole numbers"),
        ("1.5,2", "ROW and COL must be whole numbers"),
        ("6,2,east", "--start: '6,2,east': HEADING must be a number of degrees"),
        ("6,2,inf", "HEADING must be a finite number of degrees"),
        ("6", "--start: '6' is not ROW,COL or ROW,COL,HEADING"),
        ("6,2,0,1", "is not ROW,COL or ROW,COL,HEADING"),
    ],
)
def test_a_bad_start_exits_2_saying_why(tmp_path, capsys, value, says):
    """Nothing is run or written: exit 2, one message naming the flag, no traceback."""
    out = tmp_path / "run"
    assert main(["run", "apartment", "--sim", "grid", "--out", str(out), "--start", value]) == 2
    err = capsys.readouterr().err
    assert says in err and "Traceback" not in err
    assert not out.exists()
