"""ASP-only room accuracy on generated offices matches DESIGN 4's figures (paper Fig. 4a)."""

from __future__ import annotations

import numpy as np
import pytest

from bt.knowledge import build_kb
from reasoning.priors import compute_prior
from robot.scenario.load import load_scenario
from robot.scenario.worlds import build_world


def _trial(scenario, seed: int, fraction: float):
    pick = np.random.default_rng(seed + 1_000_003)
    first = build_world(scenario, np.random.default_rng(seed), knowledge_fraction=fraction)
    target = first.objects[int(pick.integers(len(first.objects)))].name
    world = build_world(
        scenario, np.random.default_rng(seed), targets=[target], knowledge_fraction=fraction
    )
    return world, target


def _accuracy(fraction: float, n: int = 400) -> tuple[float, float]:
    scenario = load_scenario("office")
    top1 = top2 = 0
    for seed in range(n):
        world, target = _trial(scenario, seed, fraction)
        locations = {o: world.object(o).room for o in world.known}
        classes = {o.name: o.cls for o in world.objects}
        prior = compute_prior(
            target, world.target.cls, world.hierarchy, world.floorplan.rooms, locations, classes
        )
        order = np.argsort(-prior.dirichlet, kind="stable")
        k = world.floorplan.rooms.index(world.object(target).room)
        top1 += int(order[0] == k)
        top2 += int(k in order[:2])
    return top1 / n, top2 / n


@pytest.mark.parametrize(
    "fraction, top1_range, top2_min", [(1.0, (0.86, 0.96), 0.93), (0.5, (0.78, 0.90), 0.90)]
)
def test_asp_only_accuracy(fraction, top1_range, top2_min):
    """Top-1 ≈ 0.91 with full knowledge; ≈ 0.85 top-1 and ≈ 0.95 top-2 with half."""
    top1, top2 = _accuracy(fraction)
    assert top1_range[0] <= top1 <= top1_range[1]
    assert top2 >= top2_min


def test_kb_answer_set_carries_the_known_rooms():
    """Through clingo, the KB's holds(in(O,R),1) atoms are exactly the world's known rooms."""
    scenario = load_scenario("office")
    for seed in range(3):
        world, _ = _trial(scenario, seed, 0.5)
        kb = build_kb(scenario, world, None)
        expected = {o: world.object(o).room for o in world.known}
        assert kb.known_locations(1) == expected
        kb.close()
