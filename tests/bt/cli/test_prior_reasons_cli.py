"""``asppomdp prior --reasons``: each room's weight is the prior's, with its reasons."""

from __future__ import annotations

import json

import pytest

from bt.cli.main import main


def test_prior_reasons_json(capsys: pytest.CaptureFixture[str]) -> None:
    """The apartment's living room rests on its two known objects; the others on none."""
    assert main(["prior", "apartment", "--reasons", "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    rows = {r["room"]: r for r in doc["reasons"]}
    assert [r["weight"] for r in doc["reasons"]] == pytest.approx(doc["p_exists_room"])
    assert {x["source"]["fact"] for x in rows["living"]["reasons"]} == {
        "holds(in(speaker1,living),1)",
        "holds(in(tv1,living),1)",
    }
    assert rows["kitchen"]["reasons"] == [] and rows["bedroom"]["reasons"] == []
    assert main(["prior", "apartment", "--reasons"]) == 0
    assert "tv1 is known to be in living (initial, step 1" in capsys.readouterr().out
