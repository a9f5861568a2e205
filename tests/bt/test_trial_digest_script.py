"""scripts/trial_digest.py: the same trials give the same digest, whatever they took."""

from __future__ import annotations

import json

from tests.conftest import load_script


def test_the_same_trials_give_the_same_digest_without_their_timings(tmp_path, capsys):
    m = load_script("trial_digest")
    args = ["--seeds", "1", "--experiments", "merging,h1-asp"]
    assert m.main([*args, "--out", str(tmp_path / "a.jsonl")]) == 0
    first = json.loads(capsys.readouterr().out)
    assert m.main([*args, "--out", str(tmp_path / "b.jsonl"), "--jobs", "2"]) == 0
    second = json.loads(capsys.readouterr().out)
    assert first == second and first["trials"] == 4 + 11
    rows = [json.loads(line) for line in (tmp_path / "a.jsonl").read_text().splitlines()]
    assert [r["experiment"] for r in rows] == ["merging"] * 4 + ["h1-asp"] * 11
    assert not any(k in r for r in rows for k in ("wall_s", "planning_s_per_decision"))
    assert rows[0]["outcome"] in ("found", "absent", "timeout")


def test_a_threshold_sweep_gives_the_digest_of_its_trials_run_alone(capsys):
    m = load_script("trial_digest")
    args = ["--seeds", "2", "--experiments", "h2-human"]
    assert m.main(args) == 0 and m.main([*args, "--alone"]) == 0
    grouped, alone = (json.loads(line) for line in capsys.readouterr().out.splitlines())
    assert grouped == alone and grouped["trials"] == 22


def test_an_unknown_experiment_is_refused_with_status_2(capsys):
    assert load_script("trial_digest").main(["--experiments", "merging,nope"]) == 2
    assert "unknown experiment 'nope'" in capsys.readouterr().err


def test_without_leaves_the_named_columns_out(tmp_path, capsys):
    """``--without`` drops keys from every row: the digest of rows without the start's columns
    differs from the full one, and the rows it keeps lack them."""
    m = load_script("trial_digest")
    args = ["--seeds", "1", "--experiments", "merging"]
    assert m.main(args) == 0
    full = json.loads(capsys.readouterr().out)
    out = tmp_path / "rows.jsonl"
    keys = "start_row,start_col,start_heading"
    assert m.main([*args, "--without", keys, "--out", str(out)]) == 0
    less = json.loads(capsys.readouterr().out)
    assert less["trials"] == full["trials"] and less["sha256"] != full["sha256"]
    rows = [json.loads(line) for line in out.read_text().splitlines()]
    assert not any(k in r for r in rows for k in keys.split(","))
    assert all("outcome" in r for r in rows)
