"""The mission tree renders offline and matches its snapshot; the CLI renders every format."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest

from bt.cli.main import main
from bt.tree import build_tree, render

SNAPSHOT = Path(__file__).parent / "snapshots" / "tree_ascii.txt"


def test_ascii_tree_matches_snapshot():
    """The ascii rendering is the committed snapshot (regenerate it with `asppomdp tree`)."""
    assert render(build_tree(), "ascii").rstrip("\n") == SNAPSHOT.read_text().rstrip("\n")


def test_tree_names_follow_design():
    """Every stage DESIGN 8 names appears in the tree, in mission order."""
    text = render(build_tree(), "unicode")
    stages = [
        "Query KB",
        "Generate prior",
        "Merge prior",
        "Ask human",
        "Select VS action",
        "Navigate",
        "Process scene (SP-POMDP)",
        "Update beliefs, existence and KB",
        "Check termination",
    ]
    positions = [text.index(s) for s in stages]
    assert positions == sorted(positions)


def test_dot_format(capsys):
    """The dot rendering is a digraph naming the behaviours."""
    assert main(["tree", "--format", "dot"]) == 0
    out = capsys.readouterr().out
    assert out.lstrip().startswith("digraph") and "Navigate" in out


@pytest.mark.skipif(shutil.which("dot") is not None, reason="graphviz is installed here")
def test_svg_without_graphviz_is_a_clear_error(capsys):
    """Without graphviz, --format svg exits 2 with a message saying what to install."""
    assert main(["tree", "--format", "svg"]) == 2
    assert "graphviz" in capsys.readouterr().err


@pytest.mark.skipif(shutil.which("dot") is None, reason="graphviz is not installed")
def test_svg_with_graphviz(tmp_path):
    """With graphviz, --format svg writes an SVG document."""
    out = tmp_path / "tree.svg"
    assert main(["tree", "--format", "svg", "--out", str(out)]) == 0
    assert b"<svg" in out.read_bytes()


def test_tree_blackboard_shows_each_keys_writers_and_readers(capsys):
    """`tree --blackboard` lists every key with the behaviours that write and read it: the
    search step's action goes from "Select VS action" to the three that act on it."""
    from bt.cli.main import main

    assert main(["tree", "--blackboard", "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    keys = {e["key"]: e for e in doc["blackboard"]}
    assert keys["action"]["writers"] == ["Select VS action"]
    assert keys["action"]["readers"] == [
        "Navigate", "Process scene (SP-POMDP)", "Update beliefs, existence and KB",
    ]  # fmt: skip
    assert "Check termination" in keys["outcome"]["writers"]
    assert "Blackboard (key: written by -> read by)" in doc["text"]
    assert main(["tree", "--format", "dot", "--blackboard"]) == 0
    dot = capsys.readouterr().out
    assert "action" in dot and "Navigate" in dot
    assert main(["tree", "--format", "dot"]) == 0
    assert "time_units" not in capsys.readouterr().out  # keys only when asked
