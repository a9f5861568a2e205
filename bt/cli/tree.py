"""``asppomdp tree``: render the mission's behaviour tree offline."""

from __future__ import annotations

import argparse
import sys

from bt.cli._common import add_json_flag, print_json


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("tree", help="render the mission's behaviour tree")
    p.add_argument(
        "--format",
        choices=("ascii", "unicode", "dot", "svg", "btcpp"),
        default="unicode",
        help="btcpp: BehaviorTree.CPP v4 XML, for BT.CPP and Groot2",
    )
    p.add_argument("--out", help="write to this file instead of stdout")
    p.add_argument(
        "--planner",
        choices=("none", "asp"),
        default="none",
        help='the tree of `run --planner` (asp: with "Plan rooms")',
    )
    p.add_argument(
        "--blackboard",
        action="store_true",
        help="also show the blackboard keys with the behaviours that write and read them",
    )
    add_json_flag(p)
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from bt.record.trace import tree_nodes
    from bt.tree import blackboard_keys, build_tree, render

    root = build_tree(args.planner)
    if args.format == "btcpp":
        from bt.record.btcpp import tree_xml

        text: str | bytes = tree_xml(root)  # ports carry the blackboard keys already
    else:
        text = render(root, args.format, blackboard=args.blackboard)
    if args.json:
        doc = {"format": args.format, "nodes": tree_nodes(root)}
        if args.blackboard:
            doc["blackboard"] = blackboard_keys(root)
        doc["text"] = text.decode() if isinstance(text, bytes) else text
        print_json(doc)
        return 0
    if args.out:
        mode = "wb" if isinstance(text, bytes) else "w"
        with open(args.out, mode) as fh:
            fh.write(text)
        return 0
    if isinstance(text, bytes):
        sys.stdout.buffer.write(text)
    else:
        sys.stdout.write(text if text.endswith("\n") else text + "\n")
    return 0
