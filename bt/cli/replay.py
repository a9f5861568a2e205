"""``asppomdp replay TRACE [--tick N] [--format text|py_trees_js]``: the tree and blackboard as
they were at a tick, of a trace or of a ``.btlog`` (statuses only: a ``.btlog`` holds no
blackboard; its ticks are its timestamps, :mod:`bt.record.btlog`)."""

from __future__ import annotations

import argparse

from bt.cli._common import add_json_flag, print_json


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("replay", help="show the tree as it was at a tick of a trace")
    p.add_argument("trace", help="trace (`asppomdp run --trace`) or .btlog (`run --btlog`)")
    p.add_argument("--tick", type=int, help="tick to show (default: the last)")
    p.add_argument(
        "--format",
        choices=("text", "py_trees_js"),
        default="text",
        help="text (default), or the JSON the py_trees_js viewer renders",
    )
    add_json_flag(p)
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from bt.record.btlog import btlog_state_at, is_btlog
    from bt.record.trace import state_at

    if is_btlog(args.trace):
        state = btlog_state_at(args.trace, args.tick)
    else:
        state = state_at(args.trace, args.tick)
    if args.format == "py_trees_js":
        from bt.record.pytrees_js import snapshot
        from bt.tree import build_tree

        print_json(snapshot(state, build_tree()))
        return 0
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
