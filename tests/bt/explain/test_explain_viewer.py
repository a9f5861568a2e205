"""The viewer with explanations: each tick's sentence, the prior's reasons of a room."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from bt.cli.main import main
from bt.record.browser import load_page
from bt.record.viewer import viewer_data
from tests.bt.record.pages import body_attrs, needs_chromium, text


@pytest.fixture(scope="module")
def explained_run(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("viewer") / "run"
    assert main(["run", "office", "--sim", "grid", "--seed", "3", "--out", str(out)]) == 0
    assert main(["explain", str(out), "--viewer", "--why", "ending"]) == 0
    return out


def test_explain_viewer_writes_the_sentences_into_the_page(explained_run: Path) -> None:
    """explain.json is written, and the page's data holds each tick's sentence and the
    prior's reasons of every room; a page without explain.json holds none."""
    doc = json.loads((explained_run / "explain.json").read_text())
    data, _ = viewer_data(explained_run / "trace.jsonl")
    assert data["explain"]["sentences"] == doc["sentences"]
    lab = next(r for r in data["explain"]["rooms"] if r["room"] == "lab")
    first_room = doc["prior"]["rooms"][0]
    assert first_room["room"] == "lab"
    assert lab["reasons"] == [x["text"] for x in first_room["reasons"]]
    (explained_run / "explain.json").rename(explained_run / "kept.json")
    try:
        assert "explain" not in viewer_data(explained_run / "trace.jsonl")[0]
    finally:
        (explained_run / "kept.json").rename(explained_run / "explain.json")


def test_a_broken_explanation_exits_2(explained_run: Path, tmp_path: Path) -> None:
    """An explain.json that is not one: `view` names it and exits 2."""
    run = tmp_path / "run"
    run.mkdir()
    for name in ("trace.jsonl", "outcome.json"):
        (run / name).write_bytes((explained_run / name).read_bytes())
    (run / "explain.json").write_text('{"prior": {"rooms": [{"room": 1}]}}')
    assert main(["view", str(run)]) == 2


@needs_chromium
def test_each_tick_shows_its_sentence_and_the_room_reasons(explained_run: Path) -> None:
    """At the first tick the page shows that tick's action sentence; at a tick that decided
    nothing, the last sentence before it; the KB panel lists the reasons of the room of
    highest weight (the lab)."""
    doc = json.loads((explained_run / "explain.json").read_text())
    first = doc["actions"][0]["tick"]
    load = load_page(explained_run / "viewer.html", f"tick={first}")
    assert body_attrs(load.dom)["data-errors"] == "0"
    assert text(load.dom, "explain-line") == doc["sentences"][str(first)]
    reasons = text(load.dom, "room-reasons")
    assert "printer2 is known to be in lab" in reasons
    later = load_page(explained_run / "viewer.html", f"tick={first + 1}")
    assert text(later.dom, "explain-line").startswith(f"(since tick {first}) ")
