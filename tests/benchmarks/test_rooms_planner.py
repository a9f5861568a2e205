"""benchmarks/rooms_planner.py: times per replan and cost ratios, as JSON."""

from __future__ import annotations

import json

from tests.conftest import load_script


def test_a_small_run_prints_one_json_document(capsys):
    """One floor of six rooms: every replan timed, the plan never worse than the greedy order."""
    bench = load_script("rooms_planner", folder="benchmarks")
    assert bench.main(["--json", "--seeds", "1", "--rooms", "6"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["replans"] == 3 * 6 and doc["rooms"] == 6
    assert 0.0 < doc["median_ms"] <= doc["worst_ms"]
    assert 0.0 < doc["cost_ratio_min"] <= doc["cost_ratio_mean"] <= 1.0 + 1e-9
