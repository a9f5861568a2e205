"""``asppomdp view RUN_DIR_OR_TRACE``: write a run's viewer page (DESIGN 9)."""

from __future__ import annotations

import argparse
import sys

from bt.cli._common import add_json_flag, print_json


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("view", help="write the viewer.html of a run folder or trace")
    p.add_argument("path", metavar="RUN_DIR_OR_TRACE", help="a run folder or a trace file")
    p.add_argument(
        "--out",
        metavar="FILE",
        help="where to write the page (default: viewer.html beside the run's trace.jsonl)",
    )
    add_json_flag(p)
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from bt.record.viewer import locate, write_viewer

    page = write_viewer(locate(args.path), args.out)
    for warning in page.warnings:
        print(f"asppomdp: warning: {warning}", file=sys.stderr)
    if args.json:
        print_json(
            {
                "viewer": str(page.path),
                "trace": str(page.trace),
                "ticks": page.ticks,
                "frames": page.frames,
                "warnings": page.warnings,
            }
        )
    else:
        print(page.path)
    return 0
