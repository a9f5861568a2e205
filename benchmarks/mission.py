"""Mission throughput: whole missions on the grid backend (in-process, after warm-up) and one
PyBullet mission, on the bundled office. Prints JSON; progress goes to stderr.

    python benchmarks/mission.py --json [--grid-trials 40] [--no-bullet]
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
import time

from bt.runner import RunOptions, build_run, run_mission
from robot.scenario.load import load_scenario


def _mission(scenario, **opts) -> tuple[dict, float]:
    t0 = time.perf_counter()
    doc = run_mission(build_run(scenario, RunOptions(**opts)))
    return doc, time.perf_counter() - t0


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--json", action="store_true")
    ap.add_argument("--grid-trials", type=int, default=40)
    ap.add_argument("--no-bullet", action="store_true")
    args = ap.parse_args()
    office = load_scenario("office")
    _mission(office, sim="grid", seed=0, target="*")  # warm-up: imports, compiled kernels, model caches
    walls, decisions, success = [], [], []
    for seed in range(args.grid_trials):
        doc, wall = _mission(office, sim="grid", seed=seed, target="*", human_presence_prob=0.0)
        walls.append(wall)
        decisions.append(doc["decisions"])
        success.append(doc["success"])
        print(f"[mission] grid {seed + 1}/{args.grid_trials}", file=sys.stderr)
    out: dict = {
        "grid": {
            "missions": args.grid_trials,
            "s_per_mission_median": round(statistics.median(walls), 4),
            "s_per_mission_mean": round(statistics.fmean(walls), 4),
            "missions_per_s": round(len(walls) / sum(walls), 3),
            "s_per_decision": round(sum(walls) / max(1, sum(decisions)), 5),
            "success": round(sum(success) / len(success), 4),
        }
    }
    if not args.no_bullet:
        doc, wall = _mission(office, sim="bullet")
        out["bullet"] = {
            "wall_s": round(wall, 3),
            "outcome": doc["outcome"],
            "error_cells": doc["error_cells"],
            "path_length_m": doc["path_length_m"],
            "ticks": doc["ticks"],
        }
    print(json.dumps(out, indent=2) if args.json else out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
