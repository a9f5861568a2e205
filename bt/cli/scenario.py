"""``asppomdp scenario validate FILE``: check a scenario without running anything; ``asppomdp
scenario generate``: write a random valid one (:mod:`bt.cli.scenario_generate`)."""

from __future__ import annotations

import argparse

from bt.cli._common import add_json_flag, print_json
from bt.cli.scenario_generate import add_generate_parser


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("scenario", help="work with scenario files")
    verbs = p.add_subparsers(dest="verb", metavar="VERB")
    verbs.required = True
    v = verbs.add_parser("validate", help="validate a scenario file (exit 2 if malformed)")
    v.add_argument("file", help="scenario TOML file, or the name of a bundled scenario")
    add_json_flag(v)
    v.set_defaults(func=run_validate)
    add_generate_parser(verbs)


def run_validate(args: argparse.Namespace) -> int:
    from bt.streams import RandomStreams
    from robot.scenario.load import load_scenario
    from robot.scenario.worlds import build_world

    scenario = load_scenario(args.file)
    # drawing the world also checks what only a draw can show (a room too full for its objects)
    world = build_world(scenario, RandomStreams.from_seed(scenario.seed).world)
    rows, cols = scenario.floorplan.shape
    rooms = list(scenario.floorplan.rooms)
    targets = [t.name for t in world.targets]
    summary = {
        "file": scenario.source,
        "valid": True,
        "name": scenario.name,
        "grid": [rows, cols],
        "rooms": rooms,
        "closed_doors": [d.room for d in scenario.floorplan.doors if not d.is_open],
        "objects": len(world.objects),
        "primary_classes": list(scenario.hierarchy.primary),
        "targets": targets,
        "known": len(world.known),
    }
    if args.json:
        print_json(summary)
    else:
        print(
            f"{scenario.source}: valid — {rows}x{cols} grid, {len(rooms)} rooms, "
            f"{len(world.objects)} objects, targets {', '.join(targets)}"
        )
    return 0
