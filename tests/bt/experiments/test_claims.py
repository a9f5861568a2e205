"""Each experiment's claim, tested small: seeded trials of the points the claim compares, at a
count the suite can afford (DESIGN 10; docs/EXPERIMENTS.md has the full runs). A claim that the
measurements do not support is marked xfail with the numbers, never loosened."""

from __future__ import annotations

import statistics

import pytest

from bt.experiments import EXPERIMENTS
from bt.experiments.report import _error
from bt.experiments.trials import run_trial

SEED0 = 1000


def _points(name: str, trials: int, labels: tuple[str, ...]) -> dict[str, list[dict]]:
    specs = [s for s in EXPERIMENTS[name].specs(trials, SEED0) if s.point in labels]
    rows: dict[str, list[dict]] = {label: [] for label in labels}
    for spec in specs:
        rows[spec.point].append(run_trial(spec))
    return rows


def _success(rows: list[dict]) -> float:
    return sum(bool(r["success"]) for r in rows) / len(rows)


def _time(rows: list[dict]) -> float:
    return statistics.fmean(float(r["time_units"]) for r in rows)


@pytest.mark.slow
@pytest.mark.xfail(
    reason="measured false at the paper's 5000 trials (seeds 0-4999, the sensing model with the "
    "target's visibility, docs/figures/runs/h1-combined-5000.json): accuracy 0.978 [0.974, "
    "0.982] with full knowledge against 0.984 [0.980, 0.987] with none, -0.0054 [-0.0105, "
    "-0.0003] paired by seed (97 trials only none got right, 70 only full), while the time "
    "falls 24.6 -> 16.1 units (-8.5 [-9.0, -8.0]); the extra failures are early claims away "
    "from any sibling (29 against 10), where knowing every sibling's room leaves the SP no "
    "sibling to explain a colour hit by (docs/EXPERIMENTS.md, H1). 24 trials a point cannot "
    "see a difference this size, so this test may pass",
    strict=False,
)
def test_h1_more_knowledge_gives_at_least_the_accuracy_in_less_time():
    rows = _points("h1-combined", 24, ("0.0", "1.0"))
    none, full = rows["0.0"], rows["1.0"]
    assert _success(full) >= _success(none), (_success(full), _success(none))
    assert _time(full) < _time(none), (_time(full), _time(none))


@pytest.mark.slow
def test_h3_existence_tracking_ends_absent_target_trials_earlier_than_the_baseline():
    """The baseline (no existence tracking) can only claim absence at the time limit."""
    rows = _points("h3-absent", 16, ("paper/absent", "off/absent"))
    tracked, baseline = rows["paper/absent"], rows["off/absent"]
    assert _time(tracked) < _time(baseline), (_time(tracked), _time(baseline))


@pytest.mark.slow
def test_merging_bayesian_is_at_least_as_good_as_each_baseline_at_five_cells():
    labels = ("bayesian", "none", "trust", "dirichlet")
    rows = _points("merging", 16, labels)
    share = {k: sum(_error(r) <= 5 for r in v) / len(v) for k, v in rows.items()}
    for baseline in labels[1:]:
        assert share["bayesian"] >= share[baseline], share


@pytest.mark.slow
@pytest.mark.xfail(
    reason="measured false: 24 trials a point (seeds 1000-1023, the paper's asking rule, the "
    "sensing model with resemblance) took 21.6 units at threshold 0.0, 14.5 at 0.9 and 13.1 at "
    "1.0 (never asking is fastest); at the paper's 5000 trials on the model with the target's "
    "visibility (seeds 0-4999, docs/figures/runs/h2-human-5000.json) 22.6 [22.1, 23.1], 18.5 "
    "[18.1, 18.9] and 18.6 [18.2, 19.0]: asking at every chance costs 4.09 units [3.85, 4.33] "
    "over 0.9 (paired by seed), never asking 0.13 [-0.26, 0.52], not a cost at 95% (878e34b: "
    "3.95 and 0.21 [-0.13, 0.55]): answers save little against a question's 2 units "
    "(docs/EXPERIMENTS.md, H2 and its regimes); with the 320x240 camera's model the claim held "
    "at 5000 trials (40.2, 31.2, 34.1)",
    strict=False,
)
def test_h2_both_extremes_of_the_threshold_cost_time():
    """Asking at every step a human is near (threshold 0) and never asking (1) both take longer
    than asking once the belief is fairly concentrated (0.9, where the 200-trial run has its
    optimum: docs/EXPERIMENTS.md)."""
    rows = _points("h2-human", 24, ("0.0", "0.9", "1.0"))
    times = {k: _time(v) for k, v in rows.items()}
    assert times["0.0"] > times["0.9"] and times["1.0"] > times["0.9"], times
