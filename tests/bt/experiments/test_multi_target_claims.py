"""The multi-target issue's claims, tested small: seeded trials of the multi-target
experiment's points (docs/EXPERIMENTS.md has the full run). A claim the measurements do not
support is marked xfail with the numbers, never loosened."""

from __future__ import annotations

from dataclasses import replace

import pytest

from bt.experiments import EXPERIMENTS
from bt.experiments.report import multi_target_pairs
from bt.experiments.trials import TIMINGS, run_trial

SEED0 = 2000


def _rows(n: int, trials: int) -> list[dict]:
    specs = EXPERIMENTS["multi-target"].specs(trials, SEED0)
    return [run_trial(s) for s in specs if s.point.partition("/")[0] == str(n)]


def test_at_one_target_both_searches_are_the_single_target_mission():
    """One target: the joint mission and the sequential search give the same rows, and
    those are a plain single-target trial's."""
    rows = _rows(1, 3)
    joint = [r for r in rows if r["point"] == "1/joint"]
    seq = [r for r in rows if r["point"] == "1/sequential"]
    plain_specs = EXPERIMENTS["multi-target"].specs(3, SEED0)[:3]
    assert [s.point for s in plain_specs] == ["1/joint"] * 3

    def kept(r: dict) -> dict:
        return {k: v for k, v in r.items() if k not in (*TIMINGS, "point", "mode")}

    assert [kept(r) for r in joint] == [kept(r) for r in seq]
    for spec, r in zip(plain_specs, joint, strict=True):
        plain = run_trial(replace(spec, experiment="plain"))  # no per-target columns
        ours = {k: v for k, v in kept(r).items() if not k.startswith("targets")}
        assert {**ours, "experiment": "plain"} == kept(plain)


FULL_RUN = "multi-target --trials 1000, seeds 0-999, docs/figures/runs/multi-target-1000.json"


@pytest.mark.slow
def test_three_targets_jointly_take_at_most_0_7_of_the_sequential_time():
    """At 3 targets the joint mission takes at most 0.7 of the sequential search's time
    (the full run: 0.68 [0.66, 0.70])."""
    p = multi_target_pairs(_rows(3, 6))["3"]
    assert p["time_ratio"] is not None and p["time_ratio"] <= 0.7, p


@pytest.mark.slow
@pytest.mark.xfail(
    reason=f"measured false ({FULL_RUN}): at 3 targets the share of targets right is 0.917 "
    "jointly against 0.926 in turn, -0.009 paired, and the 95% interval [-0.021, +0.004] "
    "reaches past -0.02 (200 trials: -0.007 [-0.038, +0.025])",
    strict=False,
)
def test_three_targets_jointly_are_right_as_often_within_0_02():
    """At 3 targets the paired interval of the share of targets right (joint - sequential)
    lies within +-0.02."""
    p = multi_target_pairs(_rows(3, 6))["3"]
    ci = p["success_diff_ci95"]
    assert ci is not None and -0.02 <= ci[0] and ci[1] <= 0.02, p
