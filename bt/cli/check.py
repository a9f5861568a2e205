"""``asppomdp check FILE_OR_DIR... [--sim NAME] [--jobs J] [--json] [--junit FILE] [--record]``.

Runs the ``[[expect]]`` tables of scenario files (``bt/check``) and prints a table: each
expectation, pass or fail, what was measured against each bound, and the run folder. Exit status
0 when every expectation passes, 1 when any fails, 2 on bad input (before anything runs or is
written). ``--record`` writes what the runs measured back into the files as expectations.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

from bt.cli._common import add_json_flag, print_json, unwritable


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "check",
        help="run the scenario files' [[expect]] tables (exit 0 all pass, 1 any fails)",
        description="Run every [[expect]] table of the scenario files given (folders: every "
        "*.toml under them that holds one) and report each against its bounds.",
    )
    p.add_argument("paths", nargs="+", metavar="FILE_OR_DIR", help="scenario files or folders")
    p.add_argument(
        "--sim",
        choices=("grid", "bullet"),
        help="only the expectations of this simulator (the others are reported as skipped)",
    )
    p.add_argument("--jobs", type=int, default=1, help="worker processes (default 1)")
    p.add_argument("--junit", metavar="FILE", help="also write JUnit XML (one case per table)")
    p.add_argument(
        "--out", metavar="DIR", help="folder of the run folders (default runs/check-<timestamp>/)"
    )
    p.add_argument("--no-artifacts", action="store_true", help="write no run folders")
    p.add_argument(
        "--record",
        action="store_true",
        help="write the measured outcomes into the files as the expectations' new bounds",
    )
    p.add_argument(
        "--margin",
        type=float,
        metavar="FRACTION",
        help="with --record: loosen the recorded bounds by this fraction (default 0.2)",
    )
    p.add_argument(
        "--seeds",
        metavar="SEEDS",
        help="with --record: also add an expectation over these seeds (100-119 or 1,2,3)",
    )
    p.add_argument("--target", help="with --record --seeds: the new expectation's target")
    add_json_flag(p)
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from asppomdp.errors import AspPomdpError
    from bt.check import record, report
    from bt.check.runs import execute, plan

    if not args.record:
        for flag in ("margin", "seeds", "target"):
            if getattr(args, flag) is not None:
                raise AspPomdpError(f"--{flag}: only with --record")
    junit = Path(args.junit) if args.junit else None
    if junit is not None and (why := unwritable(junit)) is not None:
        raise AspPomdpError(f"--junit: {why}")
    out_dir = None
    if not args.no_artifacts:
        stamp = time.strftime("%Y%m%d-%H%M%S")
        out_dir = Path(args.out) if args.out else Path("runs") / f"check-{stamp}"
        if (why := unwritable(out_dir, "folder")) is not None:
            raise AspPomdpError(f"--out: {why}")
    if args.jobs < 1:
        raise AspPomdpError(f"--jobs: {args.jobs} is not a positive number of workers")
    progress = _progress_printer() if not args.json and sys.stderr.isatty() else None
    try:
        if args.record:
            recorded = record.record(
                args.paths,
                margin=0.2 if args.margin is None else args.margin,
                sim=args.sim,
                seeds=args.seeds,
                target=args.target,
                jobs=args.jobs,
                out_dir=out_dir,
                on_run=progress,
            )
            record.write(recorded)
            results = [r for rec in recorded for r in rec.results]
        else:
            results = execute(plan(args.paths, args.sim, out_dir), args.jobs, progress)
    finally:
        if progress is not None:
            sys.stderr.write("\n")
    if junit is not None:
        report.write_junit(results, junit)
    if args.json:
        doc = report.document(results)
        if args.record:
            doc["recorded"] = [str(rec.path) for rec in recorded]
        print_json(doc)
    else:
        print(report.table(results))
        if args.record:
            for rec in recorded:
                print(f"recorded {len(rec.results)} expectation(s) in {rec.path}")
    return 1 if any(r.status == "fail" for r in results) else 0


def _progress_printer():
    count = [0]

    def show(record) -> None:
        count[0] += 1
        sys.stderr.write(f"\rruns done: {count[0]} (last: seed {record.seed}, {record.outcome})")
        sys.stderr.flush()

    return show
