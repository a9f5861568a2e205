"""``asppomdp run``: one mission on the grid or PyBullet backend (DESIGN 9)."""

from __future__ import annotations

import argparse
import contextlib
import sys
import time
from pathlib import Path
from typing import TYPE_CHECKING, get_args

from asppomdp.names import ExistenceName, MergeName, PlannerName, PolicyName
from bt.cli._common import add_json_flag, print_json

if TYPE_CHECKING:
    from robot.scenario.load import Scenario


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("run", help="run one mission (default: the office on PyBullet)")
    p.add_argument("scenario", nargs="?", default="office", help="scenario file or bundled name")
    p.add_argument("--sim", choices=("bullet", "grid"), default="bullet")
    p.add_argument("--seed", type=int, help="RNG seed (default: the scenario's)")
    p.add_argument(
        "--target",
        help="target object, or absent:<class>; A,B,... searches for several in one mission "
        "(default: the scenario's)",
    )
    p.add_argument("--start", metavar="ROW,COL[,HEADING]", help="start the robot at this cell, "
                   "heading in degrees counter-clockwise from east (0); the world is the one an "
                   "experiment's trial of the seed searches (a row's start_row, start_col, "
                   "start_heading rerun it)")  # fmt: skip
    p.add_argument("--policy", choices=get_args(PolicyName))
    p.add_argument("--merge", choices=get_args(MergeName))
    p.add_argument("--existence", choices=get_args(ExistenceName))
    p.add_argument(
        "--planner",
        choices=get_args(PlannerName),
        default="none",
        help="none: the flat VS-POMDP (default); asp: an ASP plan of the rooms, searched in turn",
    )
    p.add_argument(
        "--knowledge", type=float, metavar="FRACTION", help="override knowledge.fraction"
    )
    p.add_argument("--time-limit", type=float, metavar="UNITS", help="override the time limit")
    p.add_argument("--trace", metavar="FILE", help="also write the trace here")
    p.add_argument(
        "--btlog", metavar="FILE", help="also write Groot2's replay log (FileLogger2's .btlog)"
    )
    p.add_argument(
        "--groot",
        nargs="?",
        type=int,
        const=1667,
        metavar="PORT",
        help="serve the tree live to Groot2 on PORT and PORT+1 (default 1667; the groot extra)",
    )
    p.add_argument("--kb", metavar="FILE", help="SQLite KB journal to start from and append to")
    p.add_argument("--out", metavar="DIR", help="artifact folder (default runs/<timestamp>/)")
    p.add_argument("--no-artifacts", action="store_true", help="write no artifact folder")
    p.add_argument("--gui", action="store_true", help="open the PyBullet window (needs a display)")
    add_json_flag(p)
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from asppomdp.errors import AspPomdpError
    from bt.runner import RunOptions, build_run, run_to_folder
    from robot.scenario.load import load_scenario

    if args.knowledge is not None and not 0.0 <= args.knowledge <= 1.0:
        raise AspPomdpError(f"--knowledge: {args.knowledge} is not in [0, 1]")
    if args.groot is not None:
        from bt.record.groot import require_behaviortreepy

        if not 1 <= args.groot <= 65534:
            raise AspPomdpError(f"--groot: port {args.groot} is not in 1..65534")
        require_behaviortreepy()
    scenario = load_scenario(args.scenario)
    start, heading = _start(args.start, scenario) if args.start else (None, 0.0)
    opts = RunOptions(
        sim=args.sim,
        seed=args.seed,
        target=args.target,
        policy=args.policy,
        merge=args.merge,
        existence=args.existence,
        knowledge_fraction=args.knowledge,
        kb_path=args.kb,
        gui=args.gui,
        time_limit_units=args.time_limit,
        start=start,
        start_heading_deg=heading,
        planner=args.planner,
    )
    mission_run = build_run(scenario, opts)
    out_dir = None
    if not args.no_artifacts:
        if args.out:
            out_dir = Path(args.out)
            out_dir.mkdir(parents=True, exist_ok=True)
        else:
            out_dir = fresh_run_dir(
                Path("runs"), f"{time.strftime('%Y%m%d-%H%M%S')}-{scenario.name}"
            )
    progress = None if args.json else _progress_printer()
    try:
        doc = run_to_folder(
            mission_run,
            out_dir,
            trace_copy=Path(args.trace) if args.trace else None,
            progress=progress,
            btlog=Path(args.btlog) if args.btlog else None,
            groot_port=args.groot,
        )
    finally:
        if progress is not None:
            sys.stderr.write("\n")
    if args.json:
        print_json(doc)
    else:
        _print_summary(doc)
    return 0


def _start(text: str, scenario: Scenario) -> tuple[tuple[int, int], float]:
    """``--start ROW,COL[,HEADING]``: the cell and heading (degrees), or an error saying why."""
    import math

    from asppomdp.errors import AspPomdpError
    from robot.scenario.worlds import start_error

    parts = [p.strip() for p in text.split(",")]
    if len(parts) not in (2, 3):
        raise AspPomdpError(f"--start: {text!r} is not ROW,COL or ROW,COL,HEADING")
    try:
        row, col = int(parts[0]), int(parts[1])
    except ValueError:
        raise AspPomdpError(f"--start: {text!r}: ROW and COL must be whole numbers") from None
    heading = 0.0
    if len(parts) == 3:
        try:
            heading = float(parts[2])
        except ValueError:
            raise AspPomdpError(f"--start: {text!r}: HEADING must be a number of degrees") from None
        if not math.isfinite(heading):
            raise AspPomdpError(f"--start: {text!r}: HEADING must be a finite number of degrees")
    why = start_error(scenario, (row, col))
    if why is not None:
        raise AspPomdpError(f"--start: {why} in {scenario.source}")
    return (row, col), heading


def _progress_printer():
    last = [0.0]

    def show(mission, ticks: int) -> None:
        now = time.monotonic()
        if now - last[0] < 0.5 and mission.outcome is None:
            return
        last[0] = now
        belief = mission.search.belief
        sys.stderr.write(
            f"\rtick {ticks:5d}  actions {mission.steps:3d}  time {mission.time_units:6.1f}  "
            f"belief max {float(belief.max()) if belief.size else 0:.2f}  "
            f"p(absent) {mission.p_absent:.2f}"
        )
        sys.stderr.flush()

    return show


def _print_summary(doc: dict) -> None:
    from rich.console import Console
    from rich.table import Table

    table = Table(title=f"{doc['scenario']} ({doc['sim']}, seed {doc['seed']})", show_header=False)
    keys: tuple[str, ...] = (
        "target", "outcome", "claimed_cell", "true_cell", "error_cells", "success",
        "time_units", "path_length_m", "human_queries", "kb_revisions", "ticks", "wall_s",
    )  # fmt: skip
    if len(doc["targets"]) > 1:  # a row a target: its outcome, time, claim, truth and error
        for t in doc["targets"]:
            cells = f"claimed {t['claimed_cell']}, true {t['true_cell']}, error {t['error_cells']}"
            table.add_row(t["target"], f"{t['outcome']} at {t['time_units']:.1f}; {cells}")
        keys = tuple(
            k for k in keys if k not in ("target", "claimed_cell", "true_cell", "error_cells")
        )
    for key in keys:
        table.add_row(key, str(doc[key]))
    console = Console()
    console.print(table)
    for name, path in doc.get("artifacts", {}).items():
        console.print(f"{name}: {path}")


def fresh_run_dir(parent: Path, name: str) -> Path:
    """A new folder ``parent/name`` made by this run alone: when another run made it first
    (two runs started in the same second), ``name-2``, ``name-3``, ..."""
    parent.mkdir(parents=True, exist_ok=True)
    path, k = parent / name, 1
    while True:
        with contextlib.suppress(FileExistsError):
            path.mkdir()
            return path
        k += 1
        path = parent / f"{name}-{k}"
