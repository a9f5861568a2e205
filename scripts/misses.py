"""What an experiment's failed trials claimed: each rebuilt from its seed and its claim read.

    python scripts/misses.py TRIALS EXPERIMENT [--points 0.0,1.0] [--jobs 2] [--json]

``TRIALS`` is a run's ``trials.csv`` (or ``.csv.gz``, or its folder) and ``EXPERIMENT`` the
experiment that made it (``asppomdp experiment EXPERIMENT``). The trial specs are made again by
the experiment's definition (the rows' seeds and points pick them), each failed trial of the
chosen points is run again on the grid (the outcomes replay exactly: a trial whose rerun ends
otherwise than its row stops the script, exit status 1) and its end sorted into one of:

- ``timeout``: no claim by the time limit (the outcome names the best cell then; not a claim);
- ``ended absent``: the target was there, the search claimed it absent;
- ``next to a sibling``: a cell within one cell (Chebyshev) of one of the target's same-class
  siblings;
- ``target's room``: another wrong cell in the target's room;
- ``another room``: a wrong cell in a room the target is not in;
- ``claimed a cell``: a cell, with the target absent.

Prints, per point, the count of each; for the claims, their mean time in units (a claim far
from the target made early is a detection the sensor got wrong, not a search run out); of each
kind, how many targets stood outside their class's home room (the room most of their siblings
are in); and how many timeouts ended with the target's own cell the belief's best. ``--json``
prints the rows too. docs/EXPERIMENTS.md quotes it for H1's misses.
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
from collections import Counter, defaultdict
from dataclasses import replace
from pathlib import Path
from typing import Any

from bt.experiments import EXPERIMENTS
from bt.experiments.report import read_trials, trial_key
from bt.experiments.trials import TrialSpec, progress_lines, run_pool, run_spec
from robot.world import World

KINDS = (
    "timeout",
    "ended absent",
    "next to a sibling",
    "target's room",
    "another room",
    "claimed a cell",
)


def kind_of(world: World, outcome: str, claimed: tuple[int, int] | None) -> str:
    """Which of :data:`KINDS` a failed trial's end is, in ``world`` (its target's own)."""
    target = world.target
    if outcome == "timeout" or claimed is None:  # at the limit the best cell is named, not claimed
        return "ended absent" if outcome == "absent" and target.present else "timeout"
    if not target.present:
        return "claimed a cell"
    obj = world.object(target.name)
    siblings = world.siblings(obj.name, obj.cls)
    if any(max(abs(o.cell[0] - claimed[0]), abs(o.cell[1] - claimed[1])) <= 1 for o in siblings):
        return "next to a sibling"
    if world.floorplan.room_of(claimed) == obj.room:
        return "target's room"
    return "another room"


def rebuild(spec: TrialSpec) -> dict[str, Any]:
    """Run ``spec`` again on the grid and say how it ended (a process pool's task)."""
    run, doc = run_spec(replace(spec, sim="grid"))
    claimed = tuple(doc["claimed_cell"]) if doc["claimed_cell"] is not None else None
    return {
        "point": spec.point,
        "seed": spec.seed,
        "target": doc["target"],
        "outcome": doc["outcome"],
        "success": bool(doc["success"]),
        "time_units": round(float(doc["time_units"]), 3),
        "claimed_cell": list(claimed) if claimed is not None else None,
        "error_cells": doc["error_cells"],
        "kind": kind_of(run.world, str(doc["outcome"]), claimed),
        "away_from_home": away_from_home(run.world),
    }


def away_from_home(world: World) -> bool | None:
    """Whether the target stands outside its class's home room (the room holding most of its
    same-class siblings; None for an absent target or one without siblings)."""
    if not world.target.present:
        return None
    obj = world.object(world.target.name)
    rooms = Counter(o.room for o in world.siblings(obj.name, obj.cls))
    if not rooms:
        return None
    return obj.room != rooms.most_common(1)[0][0]


def summary(rows: list[dict[str, Any]]) -> dict[str, Any]:
    """Per point: the failures, the count of each kind, and the claims' mean time."""
    by_point: dict[str, list[dict[str, Any]]] = defaultdict(list)
    for r in rows:
        by_point[r["point"]].append(r)
    out: dict[str, Any] = {}
    for point, part in by_point.items():
        counts = Counter(r["kind"] for r in part)
        claims = [r["time_units"] for r in part if r["kind"] not in ("timeout", "ended absent")]
        out[point] = {
            "failed": len(part),
            "kinds": {k: counts[k] for k in KINDS if counts[k]},
            "claims_mean_time_units": round(statistics.fmean(claims), 1) if claims else None,
            "claims_within_10_units": sum(t <= 10 for t in claims),
            "away_from_home": {
                k: sum(bool(r["away_from_home"]) for r in part if r["kind"] == k)
                for k in KINDS
                if counts[k]
            },
            "timeouts_best_cell_the_target": sum(
                r["kind"] == "timeout" and r["error_cells"] == 0 for r in part
            ),
        }
    return out


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("trials", type=Path, help="a run's trials.csv(.gz) or its folder")
    ap.add_argument("experiment", choices=sorted(EXPERIMENTS))
    ap.add_argument("--points", help="comma-separated points (default: every point)")
    ap.add_argument("--jobs", type=int, default=1)
    ap.add_argument("--json", action="store_true", help="print the rows and summary as JSON")
    args = ap.parse_args(argv)
    path = args.trials / "trials.csv" if args.trials.is_dir() else args.trials
    if not path.is_file():
        print(f"{path}: no such file (a run's trials.csv?)", file=sys.stderr)
        return 2
    rows = read_trials(path)
    wanted = set(args.points.split(",")) if args.points else {str(r["point"]) for r in rows}
    failed = [r for r in rows if str(r["point"]) in wanted and not r["success"]]
    n = 1 + max((int(r["seed"]) for r in rows), default=-1)
    first = min((int(r["seed"]) for r in rows), default=0)
    defined = EXPERIMENTS[args.experiment].specs(n - first, first)
    # a spec names its target, or its draw ("*") that the row names: pair on point and seed then
    by_trial = {(s.point, str(s.seed), s.target): s for s in defined}
    by_seed = {(s.point, str(s.seed)): s for s in defined}
    tasks = []
    for r in failed:
        key = (str(r["point"]), *trial_key(r))
        spec = by_trial.get(key) or by_seed.get(key[:2])
        if spec is None:
            print(f"{path}: no trial {key} in {args.experiment}'s definition", file=sys.stderr)
            return 2
        tasks.append(spec)
    out = run_pool(rebuild, tasks, args.jobs, progress_lines("misses", len(tasks)))
    for r, o in zip(failed, out):
        if o["outcome"] != r["outcome"] or o["success"]:
            print(f"seed {r['seed']} at {r['point']}: ended {o['outcome']} on a rerun, "
                  f"{r['outcome']} in the run (not this code's run?)", file=sys.stderr)  # fmt: skip
            return 1
    doc = summary(out)
    if args.json:
        print(json.dumps({"trials": str(path), "summary": doc, "rows": out}, indent=1))
        return 0
    for point, s in sorted(doc.items()):
        kinds = ", ".join(f"{k} {v}" for k, v in s["kinds"].items())
        away = ", ".join(f"{k} {v}" for k, v in s["away_from_home"].items())
        print(f"{point}: {s['failed']} failed: {kinds}; claims' mean time "
              f"{s['claims_mean_time_units']} units, {s['claims_within_10_units']} within 10; "
              f"the target away from its class's home: {away}; timeouts whose best cell was "
              f"the target's: {s['timeouts_best_cell_the_target']}")  # fmt: skip
    return 0


if __name__ == "__main__":
    sys.exit(main())
