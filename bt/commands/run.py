"""``asppomdp run``: one mission on the grid or PyBullet backend (DESIGN 9)."""

from __future__ import annotations

import argparse
import contextlib
import sys
import time
from collections.abc import Sequence
from pathlib import Path
from typing import IO, get_args

from asppomdp.names import ExistenceName, MergeName, PolicyName
from bt.commands._common import add_json_flag, print_json


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("run", help="run one mission (default: the office on PyBullet)")
    p.add_argument("scenario", nargs="?", default="office", help="scenario file or bundled name")
    p.add_argument("--sim", choices=("bullet", "grid"), default="bullet")
    p.add_argument("--seed", type=int, help="RNG seed (default: the scenario's)")
    p.add_argument("--target", help="target object, or absent:<class> (default: the scenario's)")
    p.add_argument("--policy", choices=get_args(PolicyName))
    p.add_argument("--merge", choices=get_args(MergeName))
    p.add_argument("--existence", choices=get_args(ExistenceName))
    p.add_argument(
        "--knowledge", type=float, metavar="FRACTION", help="override knowledge.fraction"
    )
    p.add_argument("--time-limit", type=float, metavar="UNITS", help="override the time limit")
    p.add_argument("--trace", metavar="FILE", help="also write the trace here")
    p.add_argument("--kb", metavar="FILE", help="SQLite KB journal to start from and append to")
    p.add_argument("--out", metavar="DIR", help="artifact folder (default runs/<timestamp>/)")
    p.add_argument("--no-artifacts", action="store_true", help="write no artifact folder")
    p.add_argument("--gui", action="store_true", help="open the PyBullet window (needs a display)")
    add_json_flag(p)
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from asppomdp.errors import AspPomdpError
    from bt.runner import RunOptions, build_run, run_mission, write_artifacts
    from bt.viewer import write_viewer
    from robot.scenario import load_scenario

    if args.knowledge is not None and not 0.0 <= args.knowledge <= 1.0:
        raise AspPomdpError(f"--knowledge: {args.knowledge} is not in [0, 1]")
    scenario = load_scenario(args.scenario)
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
    trace_paths = []
    if out_dir is not None:
        trace_paths.append(out_dir / "trace.jsonl")
    if args.trace:
        trace_paths.append(Path(args.trace))
    streams = [open(p, "w", encoding="utf-8") for p in trace_paths]
    tee = _Tee(streams) if streams else None
    progress = None if args.json else _progress_printer()
    try:
        frames = out_dir / "frames" if out_dir is not None else None
        doc = run_mission(mission_run, trace=tee, progress=progress, frames_dir=frames)
    finally:
        for s in streams:
            s.close()
        if progress is not None:
            sys.stderr.write("\n")
    artifacts = {}
    if out_dir is not None:
        artifacts = write_artifacts(mission_run, doc, out_dir)
        artifacts["trace"] = str(out_dir / "trace.jsonl")
        artifacts["viewer"] = str(write_viewer(out_dir / "trace.jsonl", outcome=doc).path)
    if args.trace:
        artifacts["trace_copy"] = args.trace
    doc["artifacts"] = artifacts
    if args.json:
        print_json(doc)
    else:
        _print_summary(doc)
    return 0


class _Tee:
    def __init__(self, streams: Sequence[IO[str]]) -> None:
        self.streams = streams

    def write(self, text: str) -> int:
        for s in self.streams:
            s.write(text)
        return len(text)

    def flush(self) -> None:
        for s in self.streams:
            s.flush()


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
    for key in (
        "target",
        "outcome",
        "claimed_cell",
        "true_cell",
        "error_cells",
        "success",
        "time_units",
        "path_length_m",
        "human_queries",
        "kb_revisions",
        "ticks",
        "wall_s",
    ):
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
