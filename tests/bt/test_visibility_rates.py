"""scripts/visibility_rates.py on calibration's shipped records: the operators' rates on the
target by rendered pixels and by the share seen (bt.calibration.pipeline.add_visibility)."""

from __future__ import annotations

import gzip
import json

from tests.conftest import REPO, load_script

RECORDS = REPO / "benchmarks" / "results" / "calibration" / "sensing_default.records.jsonl.gz"


def test_hidden_targets_are_matched_less_than_whole_ones(tmp_path, capsys):
    """On the first 300 views, the targets the geometry says are under half seen are matched
    by features far less often than whole ones, and rendered pixels track the share."""
    with gzip.open(RECORDS, "rt", encoding="utf-8") as fh:
        lines = [next(fh) for _ in range(301)]  # the meta line and 300 views
    records = tmp_path / "part.records.jsonl"
    records.write_text("".join(lines), encoding="utf-8")
    out = tmp_path / "rates.json"
    assert load_script("visibility_rates").main([str(records), "--out", str(out)]) == 0
    doc = json.loads(out.read_text())
    bins = {tuple(b["share"]): b for b in doc["by_share"]["bins"]}
    hidden = [b for (lo, hi), b in bins.items() if hi <= 0.5]
    whole = bins[(0.999, 1.0)]
    assert hidden and whole["views"] > 50
    hidden_rate = sum(b["features"]["rate"] * b["views"] for b in hidden) / sum(
        b["views"] for b in hidden
    )
    assert hidden_rate < 0.2 < 0.7 < whole["features"]["rate"]
    assert doc["by_share"]["pixels_correlation"] > 0.3
    assert set(doc["by_pixels"]) and "views of the target" in capsys.readouterr().out
    assert (
        load_script("visibility_rates").main([str(tmp_path / "missing.jsonl"), "--out", str(out)])
        == 2
    )
