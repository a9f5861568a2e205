"""benchmarks/mission_ab.py: trees' own mission benchmarks, alternated, as one JSON."""

from __future__ import annotations

import json

import pytest

from tests.conftest import REPO, load_script


def _bench():
    return load_script("mission_ab", folder="benchmarks")


def test_a_tree_that_is_not_a_checkout_is_refused_with_status_2(tmp_path, capsys):
    assert _bench().main(["--tree", f"old={tmp_path}"]) == 2
    assert "--tree 'old=" in capsys.readouterr().err
    assert _bench().main(["--tree", str(REPO)]) == 2  # no NAME=


@pytest.mark.slow
def test_the_same_tree_twice_gives_one_figure_each_and_their_ratio(capsys):
    assert (
        _bench().main(
            ["--tree", f"a={REPO}", "--tree", f"b={REPO}", "--rounds", "1", "--grid-trials", "2"]
        )
        == 0
    )
    doc = json.loads(capsys.readouterr().out)
    assert set(doc["trees"]) == {"a", "b"} and doc["rounds"] == 1
    for tree in doc["trees"].values():
        assert tree["missions_per_s_median"] > 0 and tree["success"][0] in (0.0, 0.5, 1.0)
    assert doc["trees"]["a"]["success"] == doc["trees"]["b"]["success"]  # same code, same seeds
    assert doc["ratio_to_a"]["a"] == 1.0 and doc["ratio_to_a"]["b"] > 0
