"""Grid against PyBullet on the same (seed, target) pairs: does the grid's sensor tell the truth?

Runs ``asppomdp run --seed S --target '*'`` on the bundled office for each seed, once on each
backend (the same seed draws the same world, target and start on both), and reports side by side
the success (localized within one cell), the mean time units, and how many claims named a
same-class sibling's cell instead of the target's, with the per-seed outcomes. PyBullet missions
run in worker processes (``--jobs``). Prints JSON; progress goes to stderr.

``--target '*2'`` (or ``A,B``) gives each mission several targets: each backend's count of
targets right (``targets_right``) and their difference are reported too.

    python benchmarks/backends.py --json [--seeds 100-119] [--jobs 2] [--scenario office]
        [--target '*2']
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from typing import Any

from bt.runner import RunOptions, build_run, run_mission
from robot.scenario.expect import parse_seed_text
from robot.scenario.load import load_scenario


def _claimed_sibling(run_doc: dict[str, Any], world: Any) -> bool:
    """A wrong claim within one cell of a same-class object that is not the target."""
    claim = run_doc["claimed_cell"]
    if run_doc["success"] or claim is None or run_doc["outcome"] != "found":
        return False
    t = world.target
    return any(
        o.cls == t.cls and o.name != t.name and max(abs(o.cell[0] - claim[0]),
                                                    abs(o.cell[1] - claim[1])) <= 1
        for o in world.objects
    )  # fmt: skip


def one(args: tuple[str, str, int, str]) -> dict[str, Any]:
    scenario_name, sim, seed, target = args
    scenario = load_scenario(scenario_name)
    t0 = time.perf_counter()
    run = build_run(scenario, RunOptions(sim=sim, seed=seed, target=target))
    doc = run_mission(run)
    return {
        "seed": seed,
        "target": ",".join(t["target"] for t in doc["targets"]),
        "targets_right": sum(t["success"] for t in doc["targets"]),
        "outcome": doc["outcome"],
        "success": doc["success"],
        "error_cells": doc["error_cells"],
        "time_units": doc["time_units"],
        "operator_units": doc["operator_units"],
        "claimed_sibling": _claimed_sibling(doc, run.world),
        "wall_s": round(time.perf_counter() - t0, 3),
    }


def summary(rows: list[dict[str, Any]]) -> dict[str, Any]:
    return {
        "missions": len(rows),
        "success": sum(r["success"] for r in rows),
        "success_rate": round(sum(r["success"] for r in rows) / max(1, len(rows)), 4),
        "targets_right": sum(r["targets_right"] for r in rows),
        "mean_time_units": round(statistics.fmean(r["time_units"] for r in rows), 3),
        "claimed_sibling": sum(r["claimed_sibling"] for r in rows),
        "median_wall_s": round(statistics.median(r["wall_s"] for r in rows), 3),
    }


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--json", action="store_true")
    ap.add_argument("--seeds", default="100-119")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--scenario", default="office")
    ap.add_argument("--target", default="*", help="as run --target: '*', '*2', 'A,B', ...")
    args = ap.parse_args()
    seeds = list(parse_seed_text(args.seeds))
    out: dict[str, Any] = {"scenario": args.scenario, "seeds": args.seeds, "target": args.target}
    per: dict[str, list[dict[str, Any]]] = {}
    for sim in ("grid", "bullet"):
        tasks = [(args.scenario, sim, s, args.target) for s in seeds]
        rows = []
        with ProcessPoolExecutor(max_workers=max(1, args.jobs)) as pool:
            for i, row in enumerate(pool.map(one, tasks), 1):
                rows.append(row)
                print(f"[backends] {sim} {i}/{len(tasks)} seed {row['seed']} {row['target']}: "
                      f"{row['outcome']} err={row['error_cells']}", file=sys.stderr)  # fmt: skip
        per[sim] = rows
        out[sim] = summary(rows)
    out["success_difference"] = out["bullet"]["success"] - out["grid"]["success"]
    out["targets_right_difference"] = out["bullet"]["targets_right"] - out["grid"]["targets_right"]
    out["same_targets"] = all(
        a["target"] == b["target"] for a, b in zip(per["grid"], per["bullet"])
    )
    out["runs"] = [
        {"seed": g["seed"], "target": g["target"], "grid": {k: g[k] for k in (
            "outcome", "error_cells", "time_units", "claimed_sibling", "targets_right")},
         "bullet": {k: b[k] for k in ("outcome", "error_cells", "time_units", "claimed_sibling",
                                      "targets_right")}}
        for g, b in zip(per["grid"], per["bullet"])
    ]  # fmt: skip
    print(json.dumps(out, indent=2) if args.json else out)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
