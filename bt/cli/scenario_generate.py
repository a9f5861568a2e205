"""``asppomdp scenario generate``: write a random valid floor-plan scenario (DESIGN 9).

The logic lives in :mod:`robot.scenario.generate`; this module parses the options, writes the file
(or prints the TOML on stdout) and reports. Every check runs before anything is written.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from bt.cli._common import add_json_flag, print_json, unwritable

#: the longest side ``--size`` takes, in cells
MAX_SIDE = 500


def add_generate_parser(verbs: argparse._SubParsersAction) -> None:
    g = verbs.add_parser(
        "generate",
        help="write a random valid scenario: rooms off hallways, doors, classes, [generate]",
    )
    g.add_argument("--rooms", type=int, required=True, metavar="N", help="rooms (1-52)")
    g.add_argument("--size", required=True, metavar="ROWSxCOLS", help="map size, e.g. 41x56")
    g.add_argument("--objects", type=int, required=True, metavar="M", help="objects (>= 1)")
    g.add_argument(
        "--classes",
        type=int,
        metavar="K",
        help="primary classes (default: one per ten objects, at least 10, at most 43)",
    )
    g.add_argument("--seed", type=int, default=0, metavar="S", help="RNG seed (default 0)")
    g.add_argument("--out", metavar="FILE", help="write here (default: print on stdout)")
    add_json_flag(g)
    g.set_defaults(func=run_generate)


def run_generate(args: argparse.Namespace) -> int:
    from asppomdp.errors import AspPomdpError
    from robot.scenario.generate import (
        GenerateRequest,
        default_classes,
        generate_scenario,
        parse_size,
        time_limit_units,
    )

    size = parse_size(args.size)
    if max(size) > MAX_SIDE:
        raise AspPomdpError(
            f"--size: {args.size}: at most {MAX_SIDE} rows and {MAX_SIDE} columns (a floor's "
            "time to draw grows with its area; a 400x400 one takes seconds)"
        )
    if args.out and (why := unwritable(Path(args.out))) is not None:
        raise AspPomdpError(f"--out: {why}")  # before the drawing, which takes a while
    req = GenerateRequest(
        rooms=args.rooms,
        size=size,
        objects=args.objects,
        classes=args.classes,
        seed=args.seed,
    )
    text = generate_scenario(req)
    if args.out:
        out = Path(args.out)
        try:
            out.parent.mkdir(parents=True, exist_ok=True)
            out.write_text(text, encoding="utf-8")
        except OSError as exc:
            raise AspPomdpError(f"--out: cannot write {out}: {exc.strerror or exc}") from None
    classes = default_classes(req.objects) if req.classes is None else req.classes
    summary = {
        "file": args.out,
        "seed": req.seed,
        "grid": list(req.size),
        "rooms": req.rooms,
        "objects": req.objects,
        "classes": classes,
        "time_limit": time_limit_units(req.size),
    }
    if args.json:
        print_json(summary if args.out else {**summary, "toml": text})
    elif args.out:
        print(
            f"{args.out}: {req.size[0]}x{req.size[1]} grid, {req.rooms} rooms, "
            f"{req.objects} objects in {classes} classes, time limit {summary['time_limit']:g}"
        )
    else:
        sys.stdout.write(text)
    return 0
