"""Every cited reason of a prior is necessary, and no uncited told fact changes a weight.

Over 200 (scenario, seed, target) priors on the bundled scenarios and two generated ones, each
KB told more than its initial knowledge (a sighting that moves an object, a repeated sighting,
a human's answer, a known absence, a closed door), the test takes each told fact away itself
(retracting it from the KB after the reasons were computed, and telling it again) and recomputes the
prior from what that KB then holds.
"""

from __future__ import annotations

import numpy as np
import pytest
import tomllib

from bt.knowledge import build_kb, world_objects
from bt.streams import RandomStreams
from reasoning.facts import holds_accessible, holds_exists, holds_in
from reasoning.kb import KnowledgeBase, Report
from reasoning.priors import compute_prior
from reasoning.reasons import TOLERANCE, prior_reasons
from robot.scenario.generate import GenerateRequest, generate_scenario
from robot.scenario.load import Scenario, load_scenario, parse_scenario
from robot.world import World

STEP = 3
GENERATED = {
    "gen4": GenerateRequest(rooms=4, size=(14, 14), objects=24, seed=1),
    "gen6": GenerateRequest(rooms=6, size=(18, 18), objects=30, seed=2),
}
#: Priors a scenario (200 in all): fewer on the office, whose KB tells 24 facts before step 2.
SEEDS = {"office": 20, "apartment": 50, "wing": 50, "gen4": 40, "gen6": 40}


def scenario_of(name: str) -> Scenario:
    if name in GENERATED:
        return parse_scenario(
            tomllib.loads(generate_scenario(GENERATED[name])), f"<generated {name}>"
        )
    return load_scenario(name)


def extra_reports(world: World, seed: int) -> list[Report]:
    """Facts a mission could have told by step 3, drawn from ``seed``."""
    rng = np.random.default_rng(seed)
    rooms = list(world.floorplan.rooms)
    known = sorted(world.known)
    out = []
    if known:
        moved = known[int(rng.integers(len(known)))]
        room = rooms[int(rng.integers(len(rooms)))]
        out.append(Report(holds_in(moved, room, 2), "sensor", 0.9))
        again = known[int(rng.integers(len(known)))]
        if again != moved:  # seen where it was known: redundant with the initial fact
            out.append(Report(holds_in(again, world.object(again).room, 2), "sensor", 0.8))
    out.append(Report(holds_accessible(rooms[int(rng.integers(len(rooms)))], 2, negated=True),
                      "sensor", 1.0))  # fmt: skip
    t = world.target
    if rng.random() < 0.5:
        out.append(Report(holds_in(t.name, rooms[int(rng.integers(len(rooms)))], STEP),
                          "human", 0.7))  # fmt: skip
    absent_room = rooms[int(rng.integers(len(rooms)))]
    cls = t.cls if rng.random() < 0.5 else world.objects[int(rng.integers(len(world.objects)))].cls
    out.append(Report(holds_exists(cls, absent_room, STEP, negated=True), "sensor", 1.0))
    return out


def told_kb(scenario: Scenario, world: World, reports: list[Report]) -> KnowledgeBase:
    kb = build_kb(scenario, world, None)
    for step in (2, STEP):
        kb.tell(*[r for r in reports if str(r.atom).endswith(f",{step})")])
    kb.advance(STEP)
    return kb


def evidence(kb: KnowledgeBase, world: World) -> tuple[np.ndarray, np.ndarray]:
    """(α, β) of the prior of what ``kb`` holds at step 3, as the mission computes it."""
    t = world.target
    locations = kb.known_locations(STEP)
    human = (locations[t.name],) if t.name in locations else ()
    prior = compute_prior(
        t.name, t.cls, world.hierarchy, world.floorplan.rooms, locations, world_objects(world),
        absent=kb.known_absent(STEP), human_rooms=human,
    )  # fmt: skip
    return prior.alpha, prior.beta


@pytest.mark.parametrize("name", sorted(SEEDS))
def test_cited_reasons_are_necessary_and_the_rest_change_nothing(name: str) -> None:
    """One drawn target a seed: a fact is cited iff taking it away changes α_k or β_k."""
    scenario = scenario_of(name)
    checked = cited_total = 0
    for seed in range(SEEDS[name]):
        world = build_world_for(scenario, seed)
        reports = extra_reports(world, seed)
        kb = told_kb(scenario, world, reports)
        t = world.target
        prior, rows = prior_reasons(
            kb, t.name, t.cls, world.hierarchy, world.floorplan.rooms, world_objects(world), STEP
        )
        copy = kb  # the reasons' solves left it as it was: the test's own removals follow
        alpha, beta = evidence(copy, world)
        np.testing.assert_allclose(alpha, prior.alpha, atol=TOLERANCE)
        np.testing.assert_allclose(beta, prior.beta, atol=TOLERANCE)
        cited = {(r.room, reason.fact) for r in rows for reason in r.reasons}
        for fact in {f.atom: f for f in copy.facts}.values():
            reports_of = [f for f in copy.facts if f.atom == fact.atom]
            assert copy.retract(fact.atom)
            a2, b2 = evidence(copy, world)
            copy.tell(*[Report(f.atom, f.source, f.confidence) for f in reports_of])
            for k, room in enumerate(world.floorplan.rooms):
                changed = abs(a2[k] - alpha[k]) > TOLERANCE or abs(b2[k] - beta[k]) > TOLERANCE
                assert changed == ((room, str(fact.atom)) in cited), (name, seed, room, fact)
            checked += 1
        cited_total += len(cited)
        kb.close()
    assert checked > 40 and cited_total > 0


def build_world_for(scenario: Scenario, seed: int) -> World:
    from robot.scenario.worlds import build_world

    return build_world(scenario, RandomStreams.from_seed(seed).world, targets=["*"])
