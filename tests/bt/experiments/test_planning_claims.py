"""The planning issue's claims, tested small: seeded trials of the planning experiment's points
(docs/EXPERIMENTS.md has the full run). A claim the measurements do not support is marked xfail
with the numbers, never loosened."""

from __future__ import annotations

import pytest

from bt.experiments import EXPERIMENTS
from bt.experiments.report import planning_pairs
from bt.experiments.trials import run_trial

SEED0 = 1000
TRIALS = 2


def _pairs(groups: tuple[str, ...]) -> dict[str, dict]:
    specs = EXPERIMENTS["planning"].specs(TRIALS, SEED0)
    rows = [run_trial(s) for s in specs if s.point.rpartition("/")[0] in groups]
    return planning_pairs(rows)


FULL_RUN = "planning --trials 100, seeds 0-99, docs/figures/runs/planning-100.json"


@pytest.mark.slow
@pytest.mark.xfail(
    reason=f"measured false ({FULL_RUN}): on 30 rooms with no knowledge planned missions are "
    "right in 98 trials against 92 but take 0.84 of the time (-42.9 [-85.8, -0.1] units a "
    "trial, 90 both solved); with absent targets right in 93 against 92 in 1.11 of the time "
    "(+69.5 [54.2, 84.8], 86 both solved), driving 1.40x as far",
    strict=False,
)
def test_planned_missions_on_30_rooms_are_right_as_often_in_at_most_0_7_of_the_time():
    """With no knowledge and with absent targets on 30 rooms, planned missions are right at
    least as often as flat ones, in at most 0.7 of the time (trials both solved)."""
    pairs = _pairs(("30-rooms/no-knowledge", "30-rooms/absent"))
    for group, p in pairs.items():
        assert p["success"][1] >= p["success"][0], (group, p)
        assert p["time_ratio"] is not None and p["time_ratio"] <= 0.7, (group, p)


@pytest.mark.slow
@pytest.mark.xfail(
    reason=f"measured false ({FULL_RUN}): with the scenario's knowledge on 30 rooms planned "
    "missions take 1.27 of the time (+19.6 [0.6, 38.5] units a trial, 96 both solved) and "
    "are right in 96 trials against 100; two trials a point may not see it, so this may pass",
    strict=False,
)
def test_planned_missions_with_knowledge_on_30_rooms_are_no_slower():
    """With the scenario's knowledge on 30 rooms, planned missions take at most 1.05 of the
    flat ones' time (trials both solved)."""
    p = _pairs(("30-rooms/knowledge",))["30-rooms/knowledge"]
    assert p["success"][1] >= p["success"][0], p
    assert p["time_ratio"] is not None and p["time_ratio"] <= 1.05, p


@pytest.mark.xfail(
    reason=f"measured false ({FULL_RUN}): on the office planned missions are no worse with "
    "the scenario's knowledge (0.91 of the time, 95 right against 96) and without (0.80, 95 "
    "against 95), but with absent targets take 1.10 of the time (+4.3 [2.9, 5.6] units a "
    "trial), though right in 94 against 91",
    strict=False,
)
def test_planned_missions_on_the_office_are_no_worse_in_any_case():
    """On the office, planned missions are right at least as often as flat ones and no slower,
    in every case."""
    pairs = _pairs(("office/knowledge", "office/no-knowledge", "office/absent"))
    for group, p in pairs.items():
        assert p["success"][1] >= p["success"][0], (group, p)
        assert p["time_ratio"] is not None and p["time_ratio"] <= 1.0, (group, p)
