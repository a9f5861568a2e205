"""The viewer draws the room plan of a ``--planner asp`` run."""

from __future__ import annotations

from pathlib import Path

import pytest

from bt.cli.main import main
from bt.record.browser import load_page
from bt.record.trace import load_trace
from tests.bt.record.pages import body_attrs, needs_chromium, text


@pytest.fixture(scope="module")
def planned_run(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The office on the grid with the ASP room planner (seed 9)."""
    out = tmp_path_factory.mktemp("viewer-plan") / "run"
    argv = ["run", "office", "--sim", "grid", "--seed", "9", "--planner", "asp", "--json"]
    assert main([*argv, "--out", str(out)]) == 0
    return out


def test_trace_records_each_plan(planned_run):
    """Each plan is an event of the trace, with its rooms, expected cost and reason."""
    plans = [
        e
        for t in load_trace(planned_run / "trace.jsonl").ticks
        for e in t.get("viewer", {}).get("events", [])
        if e["event"] == "plan"
    ]
    assert plans and plans[0]["reason"] == "start"
    assert all(p["current"] == p["rooms"][0] and p["expected_cost"] > 0 for p in plans)


@needs_chromium
def test_page_draws_the_plan(planned_run, capsys):
    """The map numbers the planned rooms and outlines the current one; the log says why each
    plan was made; the page logs no error."""
    last = load_trace(planned_run / "trace.jsonl").ticks[-1]["tick"]
    end = load_page(planned_run / "viewer.html", f"tick={last}").dom
    assert body_attrs(end).get("data-ready") == "1"
    assert "room plan: " in text(end, "map-caption")
    assert "(searching " in text(end, "map-caption")
    assert "planned the rooms (start)" in text(end, "kb-log")
    assert text(end, "errors") == "" and body_attrs(end)["data-errors"] == "0"
