"""``asppomdp replay TRACE [--tick N]``: the tree and blackboard as they were at a tick."""

from __future__ import annotations

import argparse

from bt.cli._common import add_json_flag, print_json


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("replay", help="show the tree as it was at a tick of a trace")
    p.add_argument("trace", help="trace file written by `asppomdp run --trace`")
    p.add_argument("--tick", type=int, help="tick to show (default: the last)")
    add_json_flag(p)
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from bt.record.trace import state_at

    state = state_at(args.trace, args.tick)
    if args.json:
        print_json(
            {
                "tick": state.tick,
                "statuses": {n["name"]: state.statuses.get(n["id"]) for n in state.nodes},
                "blackboard": state.blackboard,
            }
        )
        return 0
    print(f"tick {state.tick}")
    print(state.render())
    print("blackboard:")
    for line in state.blackboard_lines():
        print(line)
    return 0
