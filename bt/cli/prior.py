"""``asppomdp prior SCENARIO --target OBJ [--reasons]``: the ASP prior of one target (DESIGN 9);
with ``--reasons``, each room's weight and the told facts necessary for it
(:func:`reasoning.reasons.prior_reasons`)."""

from __future__ import annotations

import argparse
from typing import Any

from bt.cli._common import add_json_flag, print_json


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("prior", help="the prior over rooms the KB gives a target")
    p.add_argument("scenario", nargs="?", default="office", help="scenario file or bundled name")
    p.add_argument("--target", help="target object, or absent:<class> (default: the scenario's)")
    p.add_argument("--seed", type=int, help="RNG seed of the world (default: the scenario's)")
    p.add_argument("--kb", metavar="FILE", help="SQLite KB journal to read (and extend)")
    p.add_argument(
        "--reasons", action="store_true", help="each room's weight and its necessary reasons"
    )
    add_json_flag(p)
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from bt.knowledge import world_prior
    from bt.streams import RandomStreams
    from robot.scenario.load import load_scenario
    from robot.scenario.worlds import build_world

    scenario = load_scenario(args.scenario)
    seed = scenario.seed if args.seed is None else args.seed
    targets = [args.target] if args.target else None
    world = build_world(scenario, RandomStreams.from_seed(seed).world, targets=targets)
    facts, prior = world_prior(scenario, world, args.kb)
    t = world.target
    doc = {"target": t.name, "step": facts.step, **prior.as_json()}
    rows = _reasons(scenario, world, args.kb, facts.step) if args.reasons else None
    if rows is not None:
        doc["reasons"] = [row.to_json() for row in rows]
    if args.json:
        print_json(doc)
        return 0
    print(f"prior for {t.name} ({t.cls}) at KB step {facts.step}:")
    print(f"  {'room':<12} {'alpha':>8} {'dirichlet':>10} {'p(E_k|B)':>9}")
    for k, room in enumerate(prior.rooms):
        print(
            f"  {room:<12} {prior.alpha[k]:8.3f} {prior.dirichlet[k]:10.3f} "
            f"{prior.p_exists_room[k]:9.3f}"
        )
    print(f"  p(absent) = {prior.p_absent:.3f}")
    for row in rows or []:
        print(f"  {row.room}: p(E|B) = {row.weight:.3f}, {len(row.reasons)} necessary reason(s)")
        for reason in row.reasons:
            print(f"    - {reason.text}")
    return 0


def _reasons(scenario: Any, world: Any, journal: str | None, step: int) -> list[Any]:
    from bt.knowledge import build_kb, world_objects
    from reasoning.reasons import prior_reasons

    kb = build_kb(scenario, world, journal)
    try:
        t, rooms = world.target, world.floorplan.rooms
        objects = world_objects(world)
        return prior_reasons(kb, t.name, t.cls, world.hierarchy, rooms, objects, step)[1]
    finally:
        kb.close()
