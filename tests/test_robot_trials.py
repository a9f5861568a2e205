"""benchmarks/robot_trials.py: PyBullet trials of trees, alternated, with a digest of their rows."""

from __future__ import annotations

import json

import pytest

from tests.conftest import REPO, load_script


def _bench():
    return load_script("robot_trials", folder="benchmarks")


def test_bad_arguments_are_refused_with_status_2(tmp_path, capsys):
    assert _bench().main(["--tree", f"old={tmp_path}"]) == 2
    assert "--tree 'old=" in capsys.readouterr().err
    assert _bench().main(["--trials", "0"]) == 2
    assert "at least 1" in capsys.readouterr().err
    assert _bench().main(["--jobs", "0"]) == 2
    assert "--jobs" in capsys.readouterr().err
    assert _bench().main(["--parts", "--jobs", "2"]) == 2
    assert "--parts" in capsys.readouterr().err


@pytest.mark.slow
def test_the_same_tree_twice_runs_the_same_trials(capsys):
    """Two runs of one tree, in fresh processes, give the same rows and a speed-up near 1."""
    argv = ["--tree", f"a={REPO}", "--tree", f"b={REPO}", "--rounds", "1", "--trials", "1"]
    assert _bench().main(argv) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["trials"] == 1 and set(doc["trees"]) == {"a", "b"}
    assert doc["same_rows"] and len(doc["trees"]["a"]["rows_sha256"]) == 1
    assert doc["speedup_over_a"]["a"] == 1.0 and doc["speedup_over_a"]["b"] > 0


@pytest.fixture(scope="module")
def run_here():
    """The first two trials of seed 0, run in this process without --parts."""
    return _bench().measure(1, 0, limit=2)


@pytest.mark.slow
def test_without_leaves_keys_out_of_the_rows_digest(run_here):
    """--without: the same two trials' digest without the start's columns differs from the
    whole rows' digest (the keys are there to leave out)."""
    less = _bench().measure(1, 0, limit=2, without=("start_row", "start_col", "start_heading"))
    assert less["trials"] == 2 and less["rows_sha256"] != run_here["rows_sha256"]


@pytest.mark.slow
def test_trials_in_worker_processes_are_the_trials_run_here(run_here):
    """In two worker processes PyBullet's trials give the rows they give in this process, as
    ``experiment --jobs 2`` runs them: the truth does not depend on how it is run."""
    here = run_here
    pooled = _bench().measure(1, 0, limit=2, jobs=2)
    assert pooled["jobs"] == 2 and pooled["trials"] == here["trials"] == 2
    assert pooled["rows_sha256"] == here["rows_sha256"]


@pytest.mark.slow
def test_parts_say_where_a_trials_time_went_and_leave_the_code_as_it_was(run_here):
    """--parts: the physics steps, renders and template matches of a PyBullet trial, each
    called and timed, and the rest, adding up to the trials' time; the rows as without it, and
    nothing left wrapped afterwards."""
    import cv2

    import robot.bullet.backend as backend
    from robot.bullet.world import BulletWorld

    before = (BulletWorld.step, backend.render, cv2.matchTemplate)
    doc = _bench().measure(1, 0, limit=2, parts=True)
    assert (BulletWorld.step, backend.render, cv2.matchTemplate) == before
    parts = doc["parts"]
    assert set(parts) == {"physics", "render", "match", "rest"}
    assert all(parts[p]["calls"] > 0 and parts[p]["s"] > 0 for p in ("physics", "render", "match"))
    assert sum(p["s"] for p in parts.values()) == pytest.approx(doc["s_total"], abs=0.01)
    assert parts["rest"]["s"] > 0
    assert doc["rows_sha256"] == run_here["rows_sha256"]
