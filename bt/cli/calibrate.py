"""``asppomdp calibrate``: fit the sensing models from mission-like PyBullet views (DESIGN 7)."""

from __future__ import annotations

import argparse
import math
from pathlib import Path

from bt.cli._common import add_json_flag, print_json

MIN_SAMPLES = 10


def add_parser(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser(
        "calibrate",
        help="fit the VS sensing model and the SP operator rates from renders; write JSON",
        description=(
            "Render views like a mission's in offices drawn by the generator (clutter, "
            "same-class objects in view, other classes, the VS actions' distances and "
            "bearings, walls), run every vision operator on every image region, and fit the "
            "VS detection model and each operator's rates by region state. Writes a "
            "sensing-model JSON, a PNG beside it and the raw records (.records.jsonl) for "
            "refitting with --records. The same seed gives the same JSON file."
        ),
    )
    p.add_argument("--out", type=Path, default=Path("sensing_calibrated.json"), metavar="FILE")
    p.add_argument("--seed", type=int, default=None, help="RNG seed (default 0)")
    p.add_argument(
        "--samples",
        type=int,
        default=None,
        metavar="N",
        help="total views, split evenly over the worlds, rounded up (default 8 x 150)",
    )
    p.add_argument(
        "--worlds", type=int, default=None, metavar="N", help="generated worlds (default 8)"
    )
    p.add_argument(
        "--records",
        type=Path,
        default=None,
        metavar="FILE",
        help="refit from a saved .records.jsonl without rendering",
    )
    p.add_argument(
        "--jobs",
        type=int,
        default=1,
        metavar="N",
        help="worker processes for the studio's resemblance renders (default 1; same file)",
    )
    p.add_argument(
        "--no-resemblance",
        action="store_true",
        help="skip the studio's sibling resemblance (the model then has no resemblance "
        "section, and the grid backend's instance operator treats every sibling alike)",
    )
    p.add_argument(
        "--mission-looks",
        type=int,
        default=0,
        metavar="N",
        help="also run N PyBullet missions and fit the resemblance's scale on their own looks "
        "at siblings too (default 0; the shipped model: 40)",
    )
    p.add_argument(
        "--oblique",
        action="store_true",
        help="the visibility section also models how square the target's label faces the "
        "camera (off in the shipped model: docs/EXPERIMENTS.md, perception)",
    )
    p.add_argument("--no-plot", action="store_true", help="do not write the PNG plot")
    add_json_flag(p)
    p.set_defaults(func=run)


def views_per_world(samples: int | None, worlds: int, default: int) -> int:
    return default if samples is None else math.ceil(samples / worlds)


def check_args(args: argparse.Namespace) -> None:
    """Raise :class:`AspPomdpError` naming the option at fault."""
    from asppomdp.errors import AspPomdpError
    from bt.cli._common import unwritable

    why = unwritable(args.out)
    if why is not None:
        raise AspPomdpError(f"--out: {why}")
    if args.records is not None:
        for opt, value in (("--samples", args.samples), ("--worlds", args.worlds),
                           ("--seed", args.seed)):  # fmt: skip
            if value is not None:
                raise AspPomdpError(f"{opt}: not with --records (the records fix it)")
        if args.records.is_dir():
            raise AspPomdpError(f"--records: {args.records} is a folder; name a .records.jsonl")
        if not args.records.is_file():
            raise AspPomdpError(f"--records: no such file: {args.records}")
        return
    if args.mission_looks < 0:
        raise AspPomdpError(f"--mission-looks: need at least 0, got {args.mission_looks}")
    if args.jobs < 1:
        raise AspPomdpError(f"--jobs: need at least 1, got {args.jobs}")
    if args.worlds is not None and args.worlds < 2:
        raise AspPomdpError(f"--worlds: need at least 2 (one is held out), got {args.worlds}")
    if args.samples is not None and args.samples < MIN_SAMPLES:
        raise AspPomdpError(f"--samples: need at least {MIN_SAMPLES}, got {args.samples}")
    if args.samples is not None and args.worlds is not None and args.samples < args.worlds:
        raise AspPomdpError(
            f"--samples: need at least one view per world ({args.worlds}), got {args.samples}"
        )


def run(args: argparse.Namespace) -> int:
    from bt.calibration.pipeline import DEFAULT_VIEWS_PER_WORLD, DEFAULT_WORLDS, calibrate, refit

    check_args(args)
    if args.records is not None:
        doc = refit(args.records, args.out, plot=not args.no_plot, oblique=args.oblique)
    else:
        worlds = DEFAULT_WORLDS if args.worlds is None else args.worlds
        doc = calibrate(
            args.out,
            seed=0 if args.seed is None else args.seed,
            worlds=worlds,
            views_per_world=views_per_world(args.samples, worlds, DEFAULT_VIEWS_PER_WORLD),
            plot=not args.no_plot,
            quiet=False,
            jobs=args.jobs,
            resemblance=not args.no_resemblance,
            mission_looks=args.mission_looks,
            oblique=args.oblique,
        )
    summary = {k: v for k, v in doc.items() if k in ("version", "source", "camera", "vs", "sp")}
    summary["out"] = str(args.out)
    if args.json:
        print_json(summary)
        return 0
    vs = doc.get("vs", {})
    print(
        f"wrote {args.out}: p_max={vs.get('p_max')} mu={vs.get('mu_m')} m "
        f"sigma={vs.get('sigma_m')} m sigma_bearing={vs.get('sigma_bearing_deg')} deg "
        f"fp={vs.get('false_positive')}"
    )
    for op, r in doc.get("sp", {}).get("operators", {}).items():
        print(f"  {op}: tpr={r.get('tpr')} fpr={r.get('fpr')} cost={r.get('cost_units')}")
    return 0
