"""``asppomdp experiment NAME``: rerun one of the paper's experiments (DESIGN 10).

Writes ``trials.csv`` (one row per trial), ``summary.json`` and ``NAME.png`` into ``--out``
(default ``runs/experiments/NAME-<timestamp>/``), with a progress bar on stderr.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time
from pathlib import Path

from bt.commands._common import add_json_flag, print_json


def add_parser(sub: argparse._SubParsersAction) -> None:
    from bt.experiments import EXPERIMENTS

    p = sub.add_parser("experiment", help="rerun one of the paper's experiments")
    p.add_argument("name", choices=sorted(EXPERIMENTS), help="which experiment")
    p.add_argument("--trials", type=int, help="trials per point (default: 5000; 30 a target "
                   "for robot-baselines)")  # fmt: skip
    p.add_argument("--jobs", type=int, default=os.cpu_count() or 1, help="worker processes")
    p.add_argument("--executor", choices=("local", "ray"), default="local")
    p.add_argument("--seed", type=int, default=0, help="seed of the first trial")
    p.add_argument("--scenario", help="scenario file or bundled name (default: office)")
    p.add_argument("--targets", help="comma-separated target objects (robot-baselines)")
    p.add_argument("--out", metavar="DIR", help="result folder")
    add_json_flag(p)
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TimeRemainingColumn

    from asppomdp.errors import AspPomdpError
    from bt.experiments import EXPERIMENTS
    from bt.experiments.report import plot, summarise, write_csv
    from bt.experiments.trials import execute
    from robot.scenario import load_scenario

    exp = EXPERIMENTS[args.name]
    trials = exp.default_trials if args.trials is None else args.trials
    if trials < 1:
        raise AspPomdpError(f"--trials: {trials} is not a positive number of trials")
    if args.jobs < 1:
        raise AspPomdpError(f"--jobs: {args.jobs} is not a positive number of workers")
    scenario = args.scenario or exp.scenario
    load_scenario(scenario)  # refuse a bad scenario before anything runs
    targets = tuple(t.strip() for t in args.targets.split(",")) if args.targets else None
    specs = exp.specs(trials, args.seed, scenario if args.scenario else None, targets)
    stamp = time.strftime("%Y%m%d-%H%M%S")
    out = Path(args.out) if args.out else Path("runs") / "experiments" / f"{exp.name}-{stamp}"
    t0 = time.perf_counter()
    tty = sys.stderr.isatty()
    done = [0]
    step = max(1, len(specs) // 20)

    def log_line(_row: object) -> None:
        # without a terminal (a log file, CI) the bar is off: a plain line every 5%
        done[0] += 1
        if done[0] % step == 0 or done[0] == len(specs):
            elapsed = time.perf_counter() - t0
            print(f"{exp.name}: {done[0]}/{len(specs)} trials, {elapsed:.0f} s", file=sys.stderr,
                  flush=True)  # fmt: skip

    with Progress(
        "[progress.description]{task.description}",
        BarColumn(),
        MofNCompleteColumn(),
        TimeRemainingColumn(),
        transient=args.json,
        disable=not tty,
    ) as progress:
        task = progress.add_task(exp.name, total=len(specs))

        def advance(row: object) -> None:
            progress.advance(task)
            if not tty:
                log_line(row)

        rows = execute(specs, args.jobs, args.executor, advance)
    summary = summarise(exp, rows)
    summary.update(
        {
            "trials_per_point": trials,
            "seed0": args.seed,
            "scenario": scenario,
            "executor": args.executor,
            "jobs": args.jobs,
            "wall_s": round(time.perf_counter() - t0, 3),
        }
    )
    out.mkdir(parents=True, exist_ok=True)
    write_csv(out / "trials.csv", rows)
    png = plot(exp, rows, summary, out / f"{exp.name}.png")
    summary["files"] = {
        "csv": str(out / "trials.csv"),
        "summary": str(out / "summary.json"),
        "plot": str(png),
    }
    (out / "summary.json").write_text(json.dumps(summary, indent=2) + "\n")
    if args.json:
        print_json(summary)
    else:
        _print(summary)
    return 0


def _print(summary: dict) -> None:
    from rich.console import Console
    from rich.table import Table

    points = summary["points"]
    first = next(iter(points.values()))
    cols = ["top1", "top2"] if "top1" in first else ["success", "time_units_mean", "spl_mean"]
    table = Table(title=f"{summary['experiment']} (paper: {summary['paper']})")
    table.add_column("point")
    table.add_column("trials", justify="right")
    for c in cols:
        table.add_column(c, justify="right")
    for label, p in points.items():
        table.add_row(label, str(p["trials"]), *(f"{p[c]:.3f}" if p[c] is not None else "-"
                                                  for c in cols))  # fmt: skip
    console = Console()
    console.print(table)
    for key in ("time_ratio_vs_ours", "share_error_le_5", "share_done_within_75"):
        if key in summary:
            console.print(f"{key}: {summary[key]}")
    for name, path in summary["files"].items():
        console.print(f"{name}: {path}")
