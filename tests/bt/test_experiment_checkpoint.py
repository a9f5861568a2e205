"""A stopped experiment resumes from its checkpoint and runs only the trials it lacks."""

from __future__ import annotations

import csv
import json

from bt.cli import main
from bt.experiments import EXPERIMENTS
from bt.experiments.checkpoint import FILE, Checkpoint
from bt.experiments.trials import run_trial

ARGS = ["experiment", "merging", "--trials", "2", "--jobs", "1", "--scenario", "apartment"]
WALL = ("wall_s", "planning_s_per_decision")


def _rows(folder):
    with (folder / "trials.csv").open() as fh:
        return list(csv.DictReader(fh))


def _without_wall(rows):
    return [{k: v for k, v in r.items() if k not in WALL} for r in rows]


def test_resume_runs_only_the_missing_trials_and_gives_the_same_results(tmp_path, capsys):
    """A checkpoint holding half the trials (and a row cut off by the stop) resumes to the same
    CSV as an uninterrupted run; the checkpoint's rows are kept, not rerun."""
    whole = tmp_path / "whole"
    assert main([*ARGS, "--out", str(whole), "--json"]) == 0
    assert not (whole / FILE).exists()  # removed once the results are written
    capsys.readouterr()

    stopped = tmp_path / "stopped"
    specs = EXPERIMENTS["merging"].specs(2, 0, "apartment")
    half = specs[: len(specs) // 2]
    checkpoint = Checkpoint(stopped)
    for spec in half:
        row = run_trial(spec)
        row["wall_s"] = -1.0  # a mark: this row must come from the checkpoint
        checkpoint.append(spec, row)
    checkpoint.close()
    with (stopped / FILE).open("a") as fh:
        fh.write('{"spec": {"experiment": "mer')  # the stop cut the last line off

    assert main([*ARGS, "--out", str(stopped), "--resume", "--json"]) == 0
    captured = capsys.readouterr()
    assert f"{len(half)} of {len(specs)} trials already done" in captured.err
    assert "partial last row dropped" in captured.err
    assert json.loads(captured.out)["resumed_trials"] == len(half)
    resumed = _rows(stopped)
    assert _without_wall(resumed) == _without_wall(_rows(whole))
    marks = [float(r["wall_s"]) == -1.0 for r in resumed]
    assert marks == [True] * len(half) + [False] * (len(specs) - len(half))
    assert not (stopped / FILE).exists()


def test_a_stopped_run_is_not_overwritten_without_resume(tmp_path, capsys):
    out = tmp_path / "run"
    spec = EXPERIMENTS["merging"].specs(2, 0, "apartment")[0]
    checkpoint = Checkpoint(out)
    checkpoint.append(spec, run_trial(spec))
    checkpoint.close()
    before = (out / FILE).read_bytes()
    assert main([*ARGS, "--out", str(out)]) == 2
    assert "--resume" in capsys.readouterr().err
    assert (out / FILE).read_bytes() == before
    assert not (out / "trials.csv").exists()


def test_resume_needs_out_and_a_readable_checkpoint(tmp_path, capsys):
    assert main([*ARGS, "--resume"]) == 2
    assert "--out" in capsys.readouterr().err
    out = tmp_path / "run"
    out.mkdir()
    (out / FILE).write_text('{"spec": {}, "row": {}}\nnot json\n{"spec": {}, "row": {}}\n')
    assert main([*ARGS, "--out", str(out), "--resume"]) == 2
    err = capsys.readouterr().err
    assert f"{out / FILE}:1" in err and "spec has no" in err
    (out / FILE).write_text("not json\n{}\n")
    assert main([*ARGS, "--out", str(out), "--resume"]) == 2
    assert f"{out / FILE}:1: not a JSON row" in capsys.readouterr().err


def test_rows_of_other_settings_are_not_taken_for_this_run(tmp_path, capsys):
    """A checkpoint row of another seed is left out: that trial of this run still runs."""
    out = tmp_path / "run"
    spec = EXPERIMENTS["merging"].specs(1, 50, "apartment")[0]  # seed 50, not this run's 0
    checkpoint = Checkpoint(out)
    checkpoint.append(spec, run_trial(spec))
    checkpoint.close()
    assert main([*ARGS, "--out", str(out), "--resume", "--json"]) == 0
    captured = capsys.readouterr()
    assert "1 rows of other trials left out" in captured.err
    assert "resumed_trials" not in json.loads(captured.out)
    assert {r["seed"] for r in _rows(out)} == {"0", "1"}
