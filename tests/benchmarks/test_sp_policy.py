"""benchmarks/sp_policy.py: the offline PBVI policy against the online SP lookahead, as JSON."""

from __future__ import annotations

import json

import numpy as np
import pytest

from pomdp.sp_pomdp import SceneProcessor, sp_tensors
from tests.conftest import REPO, load_script


@pytest.fixture
def bench(monkeypatch):
    # the script imports its sibling benchmarks/pbvi.py as `pbvi`, as run from its folder
    monkeypatch.syspath_prepend(str(REPO / "benchmarks"))
    return load_script("sp_policy", folder="benchmarks")


def test_a_tiny_run_prints_one_json_document(bench, capsys):
    """Two regions, three scenes, two rounds: every controller's figures, shares in [0, 1]."""
    assert bench.main(["--json", "--regions", "2", "--scenes", "3", "--rounds", "2"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["scenes"] == 3 and doc["rounds"] == 2 and set(doc["regions"]) == {"2"}
    two = doc["regions"]["2"]
    assert two["shape"] == [1, 2] and two["lookahead_decisions"] >= 3
    assert set(two["agreement"]) == {"pbvi", "pbvi_one_step"}
    for shares in two["agreement"].values():
        assert all(0.0 <= v <= 1.0 for v in shares.values())
    assert set(two["episodes"]) == {
        "lookahead", "pbvi", "pbvi_one_step", "pbvi_summary_world", "pbvi_one_step_summary_world"
    }  # fmt: skip
    assert two["episodes"]["lookahead"]["repeats"] == 0.0
    assert all(0.0 <= e["success"] <= 1.0 for e in two["episodes"].values())
    assert two["decision_us"]["lookahead"] > 0 and two["decision_us"]["pbvi_over_lookahead"] > 0


def test_bad_arguments_are_refused_with_status_2(bench, capsys):
    assert bench.main(["--scenes", "0"]) == 2
    assert "--scenes" in capsys.readouterr().err
    assert bench.main(["--regions", "0"]) == 2


def test_both_controllers_see_one_belief_until_a_pair_repeats(bench):
    """The benchmark's premise: on its problem the lookahead's exact belief is the summary
    model's Bayes update of the same answers, step by step."""
    cfg = bench.problem(4)
    T, Z, _R = sp_tensors(cfg)
    for scene in bench.scenes(cfg, 10, seed=1):
        sp = SceneProcessor(cfg, scene.prior)
        b = np.append(scene.prior, 0.0)
        while not (act := sp.next_action()).terminal:
            o = act.index // cfg.n_regions
            z = bool(scene.u[o, act.region] < bench.rate(cfg, o, act.region, scene.truth))
            sp.update(act, z)
            b = bench.belief_update(T, Z, b, act.index, 0 if z else 1)
            np.testing.assert_allclose(sp.belief, b, atol=1e-9)
