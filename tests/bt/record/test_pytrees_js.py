"""`asppomdp replay TRACE --tick N --format py_trees_js`: the JSON py_trees_js renders."""

from __future__ import annotations

import json

from bt.cli.main import main
from bt.record.trace import read_trace


def test_the_snapshot_is_the_tree_at_the_tick_as_py_trees_js_reads_it(tmp_path, capsys):
    """Behaviours keyed by id with status, name, colour, children and data; the visited path
    is the tick's visited nodes; the blackboard holds each key's access and value."""
    trace = tmp_path / "trace.jsonl"
    argv = ["run", "office", "--sim", "grid", "--seed", "3", "--no-artifacts", "--json"]
    assert main([*argv, "--trace", str(trace)]) == 0
    capsys.readouterr()
    assert main(["replay", str(trace), "--tick", "5", "--format", "py_trees_js"]) == 0
    doc = json.loads(capsys.readouterr().out)
    nodes, ticks = read_trace(trace)
    tick = next(t for t in ticks if t["tick"] == 5)
    behaviours = doc["behaviours"]
    assert list(behaviours) == [str(n["id"]) for n in nodes]
    for n in nodes:
        b = behaviours[str(n["id"])]
        assert (b["id"], b["name"]) == (str(n["id"]), n["name"])
        assert b["status"] == tick["statuses"].get(str(n["id"]), "INVALID")
        kids = [str(c["id"]) for c in nodes if c["parent"] == n["id"]]
        assert b.get("children", []) == kids
        assert b["colour"].startswith("#") and "Type" in b["data"]
    assert doc["visited_path"] == sorted(tick["statuses"], key=int)
    assert behaviours["0"]["colour"] == "#FFA500"  # the mission, a sequence
    navigate = next(b for b in behaviours.values() if b["name"] == "Navigate")
    assert doc["blackboard"]["behaviours"][navigate["id"]]["/action"] == "r"
    assert "/action (r)" in navigate["data"]["Blackboard"]
    assert "/belief" in doc["blackboard"]["data"]
