"""A checkpoint that cannot be read is refused, naming its file and line, and left as it was;
a run killed and resumed (twice, a torn last line between) equals an uninterrupted run."""

from __future__ import annotations

import csv
import json
import os
import signal
import subprocess
import sys
import time
from dataclasses import asdict

import pytest

from bt.cli.main import main
from bt.experiments import EXPERIMENTS
from bt.experiments.checkpoint import FILE, Checkpoint
from bt.experiments.trials import run_trial

ARGS = ["experiment", "merging", "--trials", "2", "--jobs", "1", "--scenario", "apartment"]
WALL = ("wall_s", "planning_s_per_decision")


def _line(experiment: str = "merging") -> bytes:
    """One checkpoint line: a real trial's row (seed 0), as a run appends it."""
    spec = EXPERIMENTS[experiment].specs(1, 0, "apartment")[0]
    return (json.dumps({"spec": asdict(spec), "row": run_trial(spec)}) + "\n").encode()


def _refused(tmp_path, capsys, content: bytes, argv=ARGS) -> str:
    """Resume on a checkpoint holding ``content``: exit 2, no traceback, nothing written, the
    checkpoint's bytes and time unchanged; the message."""
    out = tmp_path / "run"
    out.mkdir()
    path = out / FILE
    path.write_bytes(content)
    stamp = path.stat().st_mtime_ns
    assert main([*argv, "--out", str(out), "--resume"]) == 2
    err = capsys.readouterr().err
    assert "Traceback" not in err
    assert path.read_bytes() == content and path.stat().st_mtime_ns == stamp
    assert sorted(p.name for p in out.iterdir()) == [FILE]
    return err


@pytest.mark.parametrize(
    ("junk", "line", "says"),
    [
        (b"\x89PNG\r\n\x1a\n\xff\xfe\x00binary\n", 1, "not UTF-8 text"),
        (b"\n  \nok \xc3\x28\n", 3, "not UTF-8 text (byte 4 of the line)"),
        (b"\xff\xd8\xff\xe0 jpeg\n", 1, "not UTF-8 text (byte 1 of the line)"),
        (b"not json\n", 1, "not a JSON row"),
        (b"[1, 2]\n", 1, "not a trial (no 'spec' and 'row')"),
        (b'{"spec": {"seed": 0}, "row": {}}\n', 1, "spec has no experiment"),
    ],
)
def test_a_checkpoint_that_is_not_rows_is_refused_and_kept(tmp_path, capsys, junk, line, says):
    """Binary junk, text that is not JSON and JSON that is not a trial: exit 2, naming the
    file and the first bad line."""
    err = _refused(tmp_path, capsys, junk)
    assert f"{tmp_path / 'run' / FILE}:{line}: {says}" in err


def test_the_first_bad_line_is_named_after_good_rows(tmp_path, capsys):
    good = _line()
    err = _refused(tmp_path, capsys, good + b'{"spec": \n' + good)
    assert f"{FILE}:2: not a JSON row" in err


def test_rows_of_another_experiment_are_refused(tmp_path, capsys):
    err = _refused(tmp_path, capsys, _line() + _line("h1-asp"))
    assert f'{FILE}:2: a trial of another run (experiment "h1-asp"; this run\'s: "merging")' in err
    assert "choose another --out" in err


def test_a_torn_last_line_is_dropped_and_said(tmp_path, capsys):
    """A last line cut mid-character (not UTF-8) or mid-row is the stop's: it is dropped, the
    note says so, and the resumed run cuts it before appending."""
    out = tmp_path / "run"
    out.mkdir()
    (out / FILE).write_bytes(_line() + '{"spec": {"point": "caf\u00e9'.encode()[:-1])
    assert main([*ARGS, "--out", str(out), "--resume", "--report-done", "--json"]) == 0
    captured = capsys.readouterr()
    assert f"{out / FILE}:2: partial last row dropped" in captured.err
    assert "that trial runs again" in captured.err
    assert json.loads(captured.out)["experiments"][0]["done"] == 1


def test_resume_without_a_checkpoint_starts_afresh(tmp_path, capsys):
    out = tmp_path / "new"
    assert main([*ARGS, "--out", str(out), "--resume", "--json"]) == 0
    err = capsys.readouterr().err
    assert f"--resume: {out / FILE} holds no trials; starting afresh" in err
    assert (out / "trials.csv").is_file()


def test_out_a_file_or_the_checkpoint_a_folder_is_refused(tmp_path, capsys):
    afile = tmp_path / "afile"
    afile.write_text("mine\n")
    assert main([*ARGS, "--out", str(afile), "--resume"]) == 2
    assert f"--out: {afile} is a file, not a folder" in capsys.readouterr().err
    assert afile.read_text() == "mine\n"
    out = tmp_path / "run"
    (out / FILE).mkdir(parents=True)
    for extra in ([], ["--resume"]):
        assert main([*ARGS, "--out", str(out), *extra]) == 2
        assert f"{out / FILE}: a folder, not a checkpoint file" in capsys.readouterr().err
    assert sorted(p.name for p in out.iterdir()) == [FILE]


def test_a_whole_last_row_without_its_newline_is_kept_apart(tmp_path, capsys):
    """A last row that lost only its newline is a row; the next row starts a line of its own."""
    out = tmp_path / "run"
    out.mkdir()
    (out / FILE).write_bytes(_line().rstrip(b"\n"))
    specs = EXPERIMENTS["merging"].specs(2, 0, "apartment")
    checkpoint = Checkpoint(out)
    assert len(checkpoint.load(specs)) == 1
    checkpoint.append(specs[1], run_trial(specs[1]))
    checkpoint.close()
    assert len(Checkpoint(out).load(specs)) == 2


def _rows(folder):
    with (folder / "trials.csv").open() as fh:
        return [{k: v for k, v in r.items() if k not in WALL} for r in csv.DictReader(fh)]


def _lines(path) -> int:
    return path.read_bytes().count(b"\n") if path.is_file() else 0


def _kill_after(argv: list[str], path, rows: int) -> None:
    """Start ``asppomdp`` with ``argv`` and SIGKILL it once ``path`` holds ``rows`` rows."""
    proc = subprocess.Popen([sys.executable, "-m", "asppomdp", *argv], stderr=subprocess.DEVNULL)
    try:
        deadline = time.monotonic() + 120
        while _lines(path) < rows and proc.poll() is None and time.monotonic() < deadline:
            time.sleep(0.005)
        assert proc.poll() is None, "the run ended before it was killed"
        os.kill(proc.pid, signal.SIGKILL)
    finally:
        proc.wait()


def test_a_run_killed_twice_and_resumed_equals_an_uninterrupted_run(tmp_path, capsys):
    """SIGKILL mid-run, a torn last line as a kill mid-write leaves, resume, SIGKILL again,
    resume: the rows equal an uninterrupted run's, trial for trial."""
    argv = ["experiment", "merging", "--trials", "10", "--jobs", "1", "--scenario", "apartment"]
    whole = tmp_path / "whole"
    assert main([*argv, "--out", str(whole), "--json"]) == 0
    capsys.readouterr()
    out = tmp_path / "killed"
    path = out / FILE
    _kill_after([*argv, "--out", str(out)], path, 4)
    first = _lines(path)
    with path.open("ab") as fh:
        fh.write(b'{"spec": {"experiment": "merging", "po')
    _kill_after([*argv, "--out", str(out), "--resume"], path, first + 4)
    assert b"}{" not in path.read_bytes()  # the torn line was cut, not glued to a row
    assert main([*argv, "--out", str(out), "--resume", "--json"]) == 0
    err = capsys.readouterr().err
    assert "trials already done" in err
    assert _rows(out) == _rows(whole)
    assert len(_rows(out)) == 40 and not path.exists()
