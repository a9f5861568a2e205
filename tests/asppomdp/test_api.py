"""The Python entry point: a mission run from Python is the mission the command line runs."""

from __future__ import annotations

import json
import re

import pytest

from asppomdp.api import run_mission
from asppomdp.errors import AspPomdpError
from bt.cli.main import main
from tests.conftest import REPO

TIMINGS = ("wall_s", "planning_s_per_decision", "artifacts")


def _without_timings(doc: dict) -> dict:
    return {k: v for k, v in doc.items() if k not in TIMINGS}


def test_run_mission_gives_the_command_lines_outcome(capsys):
    """The same scenario, simulator, seed and target: the same outcome document, key for key."""
    ours = run_mission("office", sim="grid", seed=5, target="printer2")
    assert main(["run", "office", "--sim", "grid", "--seed", "5", "--target", "printer2",
                 "--json", "--no-artifacts"]) == 0  # fmt: skip
    theirs = json.loads(capsys.readouterr().out)
    assert _without_timings(ours) == _without_timings(theirs)
    assert ours["target"] == "printer2" and ours["artifacts"] == {}


def test_run_mission_writes_the_run_folder(tmp_path):
    """With ``out``, the folder ``asppomdp run --out`` writes: outcome, trace, plot, viewer."""
    doc = run_mission("office", sim="grid", seed=1, out=tmp_path / "run")
    names = {p.name for p in (tmp_path / "run").iterdir()}
    assert {"outcome.json", "trace.jsonl", "mission.png", "viewer.html"} <= names
    assert json.loads((tmp_path / "run" / "outcome.json").read_text())["ticks"] == doc["ticks"]


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"bogus": 1}, "unknown setting 'bogus'"),
        ({"sim": "gazebo"}, "sim 'gazebo' is not one of bullet, grid"),
        ({"target": "unicorn1"}, "unicorn1"),
    ],
)
def test_bad_arguments_raise_the_projects_error(kwargs, message):
    with pytest.raises(AspPomdpError, match=re.escape(message)):
        run_mission("office", **{"sim": "grid", **kwargs})


def test_the_readmes_python_example_runs(capsys):
    """The README's Python example, run as written (on the grid, so it takes a second)."""
    text = (REPO / "README.md").read_text(encoding="utf-8")
    blocks = [b for b in re.findall(r"```python\n(.*?)```", text, re.S) if "asppomdp.api" in b]
    assert len(blocks) == 1, "the README shows one Python example of asppomdp.api"
    exec(compile(blocks[0], "README.md", "exec"), {})
    assert capsys.readouterr().out.strip()
