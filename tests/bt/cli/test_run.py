"""The run and replay commands: JSON contract, artifacts, errors with exit status 2."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

from bt.cli.main import main
from tests.conftest import REPO

DESIGN_KEYS = {
    "target", "outcome", "claimed_cell", "true_cell", "error_cells", "time_units",
    "path_length_m", "human_queries", "kb_revisions", "ticks", "wall_s",
}  # fmt: skip


def test_run_grid_json_and_artifacts(tmp_path, capsys):
    """`run --sim grid --json` prints the outcome and writes outcome, trace and plot."""
    out = tmp_path / "run"
    assert main(["run", "apartment", "--sim", "grid", "--json", "--out", str(out)]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert DESIGN_KEYS <= set(doc)
    assert doc["outcome"] in ("found", "absent", "timeout")
    assert json.loads((out / "outcome.json").read_text())["ticks"] == doc["ticks"]
    assert (out / "mission.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    trace = (out / "trace.jsonl").read_text().splitlines()
    assert len(trace) == doc["ticks"] + 1


def test_runs_started_in_the_same_second_get_folders_of_their_own(tmp_path, capsys, monkeypatch):
    """Without --out a run makes runs/<timestamp>-<scenario>/ itself; a second run in the same
    second makes ``-2`` instead of writing into the first one's folder."""
    import bt.cli.run as run_cmd

    monkeypatch.chdir(tmp_path)
    monkeypatch.setattr(run_cmd.time, "strftime", lambda fmt: "20261220-020658")
    argv = ["run", "office", "--sim", "grid", "--seed", "1", "--json"]
    assert main(argv) == 0 and main(argv) == 0
    first, second = (
        tmp_path / "runs" / "20261220-020658-office",
        tmp_path / "runs" / "20261220-020658-office-2",
    )
    assert sorted(p.name for p in (tmp_path / "runs").iterdir()) == [first.name, second.name]
    # each a whole run's (not two runs' lines interleaved), the same mission traced alike: the
    # second run reads and traces no blackboard key the first one left
    for folder in (first, second):
        assert json.loads((folder / "outcome.json").read_text())["seed"] == 1
    assert (first / "trace.jsonl").read_bytes() == (second / "trace.jsonl").read_bytes()
    assert run_cmd.fresh_run_dir(tmp_path / "runs", "x").name == "x"
    assert run_cmd.fresh_run_dir(tmp_path / "runs", "x").name == "x-2"


def test_replay_shows_tree_at_a_tick(tmp_path, capsys):
    """`replay TRACE --tick N` prints the tree with statuses and the blackboard at tick N."""
    out = tmp_path / "run"
    main(["run", "apartment", "--sim", "grid", "--json", "--out", str(out)])
    capsys.readouterr()
    assert main(["replay", str(out / "trace.jsonl"), "--tick", "2"]) == 0
    text = capsys.readouterr().out
    assert text.startswith("tick 2")
    assert "Mission" in text and "blackboard:" in text
    assert main(["replay", str(out / "trace.jsonl"), "--tick", "2", "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["tick"] == 2 and doc["statuses"]["Mission"] == "RUNNING"
    assert main(["replay", str(out / "trace.jsonl"), "--tick", "999999"]) == 2
    assert "outside the trace" in capsys.readouterr().err


@pytest.mark.parametrize(
    "argv, needle",
    [
        (["run", "no_such_world", "--sim", "grid"], "no such scenario"),
        (["run", "office", "--sim", "grid", "--knowledge", "2"], "--knowledge"),
        (["run", "office", "--sim", "grid", "--target", "ghost9"], "ghost9"),
        (["replay", "/nonexistent/trace.jsonl"], "cannot read trace"),
    ],
)
def test_bad_input_exits_2(argv, needle, capsys, tmp_path):
    """Bad input is refused with exit status 2 and a message naming what is wrong."""
    assert main([*argv, "--no-artifacts"] if argv[0] == "run" else argv) == 2
    assert needle in capsys.readouterr().err


@pytest.mark.slow
def test_default_run_is_a_bullet_office_mission(tmp_path):
    """`asppomdp run --json` (the README's main job) runs PyBullet on the office and exits 0."""
    done = subprocess.run(
        [sys.executable, "-m", "asppomdp", "run", "--json", "--out", str(tmp_path / "r")],
        capture_output=True,
        text=True,
        cwd=REPO,
        timeout=300,
        check=False,
    )
    assert done.returncode == 0, done.stderr
    doc = json.loads(done.stdout)
    assert doc["sim"] == "bullet" and doc["scenario"] == "office"
    assert DESIGN_KEYS <= set(doc)
    # the run folder (with its viewer and camera frames) stays small (DESIGN 9)
    folder = tmp_path / "r"
    assert {"outcome.json", "trace.jsonl", "mission.png", "viewer.html"} <= {
        p.name for p in folder.iterdir()
    }
    assert sum(p.stat().st_size for p in folder.rglob("*") if p.is_file()) < 5_000_000
