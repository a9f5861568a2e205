"""``asppomdp calibrate``: fit the sensing models from PyBullet renders (DESIGN 7)."""

from __future__ import annotations

import argparse
from pathlib import Path

from bt.commands._common import add_json_flag, print_json


def add_parser(subparsers: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    p = subparsers.add_parser(
        "calibrate",
        help="fit the VS sensing model and the SP operator rates from renders; write JSON",
        description=(
            "Place objects at known distances and bearings in a PyBullet studio, render, run "
            "the vision operators, fit the VS detection model and each operator's true and "
            "false positive rates, and write a sensing-model JSON (and a PNG plot beside it). "
            "The same seed gives the same file."
        ),
    )
    p.add_argument("--out", type=Path, default=Path("sensing_calibrated.json"), metavar="FILE")
    p.add_argument("--seed", type=int, default=0, help="RNG seed (default 0)")
    p.add_argument("--samples", type=int, default=None, metavar="N", help="samples (default 1000)")
    p.add_argument("--no-plot", action="store_true", help="do not write the PNG plot")
    add_json_flag(p)
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from asppomdp.errors import AspPomdpError
    from robot.calibration import calibrate

    if args.samples is not None and args.samples < 10:
        raise AspPomdpError(f"--samples: need at least 10, got {args.samples}")
    doc = calibrate(args.out, seed=args.seed, samples=args.samples, plot=not args.no_plot)
    summary = {k: v for k, v in doc.items() if k != "samples"}
    summary["out"] = str(args.out)
    if args.json:
        print_json(summary)
    else:
        vs = doc["vs"]
        print(
            f"wrote {args.out}: p_max={vs['p_max']} mu={vs['mu_m']} m sigma={vs['sigma_m']} m "
            f"sigma_bearing={vs['sigma_bearing_deg']} deg fp={vs['false_positive']}"
        )
        for op, r in doc["sp"]["operators"].items():
            print(f"  {op}: tpr={r['tpr']} fpr={r['fpr']} cost={r['cost_units']}")
    return 0
