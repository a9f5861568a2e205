"""A stopped experiment resumes from its checkpoint and runs only the trials it lacks."""

from __future__ import annotations

import csv
import json

from bt.cli.main import main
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


def test_rows_of_other_settings_are_refused_and_kept(tmp_path, capsys):
    """A checkpoint row of another seed is not this run's: the resume is refused (finishing
    would remove the checkpoint, and that run's row with it) and the file stays as it was."""
    out = tmp_path / "run"
    spec = EXPERIMENTS["merging"].specs(1, 50, "apartment")[0]  # seed 50, not this run's 0
    checkpoint = Checkpoint(out)
    checkpoint.append(spec, run_trial(spec))
    checkpoint.close()
    before = (out / FILE).read_bytes()
    assert main([*ARGS, "--out", str(out), "--resume", "--json"]) == 2
    err = capsys.readouterr().err
    assert f"{out / FILE}:1: a trial of another run (seed 50; this run's: 0, 1)" in err
    assert (out / FILE).read_bytes() == before
    assert not (out / "trials.csv").exists()


def test_report_done_writes_the_complete_experiments_of_a_stopped_run(tmp_path, capsys):
    """``--report-done`` runs nothing: the experiment whose trials are all in the checkpoint gets
    its CSV, summary and plot (the same as a whole run's); the other is reported with what it
    lacks; the checkpoint stays."""
    argv = ["experiment", "all", "--trials", "1", "--robot-trials", "1", "--scenario", "apartment"]
    out = tmp_path / "run"
    specs = EXPERIMENTS["h1-asp"].specs(1, 0, "apartment")
    checkpoint = Checkpoint(out)
    for spec in specs:
        checkpoint.append(spec, run_trial(spec))
    checkpoint.close()
    before = (out / FILE).read_bytes()
    assert main([*argv, "--out", str(out), "--resume", "--report-done", "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    by = {e["experiment"]: e for e in doc["experiments"]}
    assert by["h1-asp"]["done"] == by["h1-asp"]["trials"] == len(specs)
    assert (out / "h1-asp" / "h1-asp.png").read_bytes()[:4] == b"\x89PNG"
    assert len(_rows(out / "h1-asp")) == len(specs)
    assert by["merging"]["done"] == 0 and "files" not in by["merging"]
    assert not (out / "merging").exists()
    assert (out / FILE).read_bytes() == before
    assert main([*argv, "--out", str(out), "--report-done"]) == 2  # needs --resume


def test_a_stopped_run_holds_whole_seeds_and_reports_them_as_a_smaller_run(
    tmp_path, capsys, monkeypatch
):
    """Trials run seed by seed, every point of a seed together; ``--report-done`` summarises
    a run stopped part-way on the seeds every point holds, as a run of that many trials would
    be, and leaves the checkpoint."""
    from bt.experiments import trials as trials_mod
    from bt.experiments.trials import TrialSpec

    out = tmp_path / "run"
    argv = ["experiment", "merging", "--trials", "3", "--jobs", "1", "--scenario", "apartment"]
    real, ran = trials_mod._trial, []

    def stopped_after_seven(spec, watch=()):
        if len(ran) == 7:
            raise KeyboardInterrupt  # the stop, mid-run
        ran.append((spec.point, spec.seed))
        return real(spec, watch)

    monkeypatch.setattr(trials_mod, "_trial", stopped_after_seven)
    assert main([*argv, "--out", str(out)]) != 0  # the CLI reports the interruption
    monkeypatch.undo()
    capsys.readouterr()
    base = TrialSpec("merging", "", "apartment", 0)
    points = [p for p, _ in EXPERIMENTS["merging"].points(base)]
    assert ran == [(p, s) for s in (0, 1) for p in points][:7]  # seed by seed
    before = (out / FILE).read_bytes()
    assert main([*argv, "--out", str(out), "--resume", "--report-done", "--json"]) == 0
    entry = json.loads(capsys.readouterr().out)["experiments"][0]
    assert entry["done"] == 7 and entry["seeds_done"] == 1 and "files" not in entry
    folder = out / "partial-1"
    summary = json.loads((folder / "summary.json").read_text())
    assert summary["trials_per_point"] == 1 and summary["of_trials_per_point"] == 3
    assert {(r["point"], r["seed"]) for r in _rows(folder)} == {(p, "0") for p in points}
    assert (out / FILE).read_bytes() == before
    assert main([*argv, "--out", str(out), "--resume", "--report-done"]) == 0
    assert "its first 1 trials a point written to" in capsys.readouterr().out
