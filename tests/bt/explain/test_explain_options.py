"""``explain`` re-runs a mission with the options its outcome records: runs made with
``--knowledge`` or ``--time-limit`` are explained too (runs from a KB journal:
test_explain_journal.py)."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest

from bt.cli.main import main


def _run(out: Path, *argv: str) -> dict:
    assert main(["run", "office", "--sim", "grid", "--seed", "4", *argv, "--out", str(out)]) == 0
    return json.loads((out / "outcome.json").read_text())


@pytest.fixture(scope="module")
def timed_out(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A run with no knowledge and a time limit too short to decide: it times out."""
    out = tmp_path_factory.mktemp("options") / "run"
    doc = _run(out, "--knowledge", "0", "--time-limit", "4")
    assert doc["outcome"] == "timeout"
    assert doc["options"]["knowledge_fraction"] == 0.0
    assert doc["options"]["time_limit_units"] == 4.0
    return out


def test_a_run_with_knowledge_and_a_time_limit_is_explained(timed_out, capsys):
    """The timeout's ending says what remained: the best cell's belief, p(absent), the limit."""
    capsys.readouterr()
    assert main(["explain", str(timed_out), "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    outcome = json.loads((timed_out / "outcome.json").read_text())
    ending = doc["ending"]
    assert ending["outcome"] == "timeout" and ending["time_limit_units"] == 4.0
    assert ending["belief_max"] == outcome["belief_max"]
    assert ending["p_absent"] == outcome["p_absent"]
    assert ending["text"].startswith(f"Timed out at {outcome['time_units']:.2f} time units")
    assert len(doc["actions"]) == outcome["decisions"]


def test_without_its_options_such_a_run_is_not_reproduced(timed_out, tmp_path, capsys):
    """The check above can fail: the same folder with the options record taken out is
    re-run with the scenario's knowledge and limit, which do not reproduce it."""
    copy = tmp_path / "run"
    shutil.copytree(timed_out, copy)
    doc = json.loads((copy / "outcome.json").read_text())
    del doc["options"]
    (copy / "outcome.json").write_text(json.dumps(doc))
    assert main(["explain", str(copy)]) == 2
    assert "does not reproduce the run" in capsys.readouterr().err


@pytest.mark.parametrize(
    ("key", "value", "message"),
    [
        ("seed", "x", "options: seed = 'x' is not a value of that option"),
        ("start", [1], "options: start = [1] is not a value of that option"),
        ("warp", 9, "options: unknown key 'warp'"),
    ],
)
def test_bad_options_exit_2(timed_out, tmp_path, capsys, key, value, message):
    copy = tmp_path / "run"
    shutil.copytree(timed_out, copy)
    doc = json.loads((copy / "outcome.json").read_text())
    doc["options"][key] = value
    (copy / "outcome.json").write_text(json.dumps(doc))
    before = (copy / "outcome.json").read_bytes()
    assert main(["explain", str(copy)]) == 2
    err = capsys.readouterr().err
    assert message in err and "Traceback" not in err
    assert (copy / "outcome.json").read_bytes() == before
