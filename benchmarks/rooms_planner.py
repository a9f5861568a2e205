"""Room planner benchmark: ground-and-solve time per replan on 30-room floors, as JSON.

The planner: docs/ARCHITECTURE.md, "Planning over rooms".

Floors: ``asppomdp scenario generate --rooms 30 --size 60x60 --objects 40 --seed S`` for
``--seeds`` seeds (default 0..4), the robot at the scenario's start. Each floor is planned as a
mission replans it: the plan, then the robot at the centre of the first room of the plan, that
room dropped and the rest replanned, until one room is left (30 replans a floor). Three beliefs
for the one target: ``uniform`` (no knowledge), ``peaked`` (a Dirichlet(0.3) draw, the
scenario's knowledge), ``absent`` (one tenth of the mass in the rooms).

Per replan: ``ms`` the time of :func:`reasoning.rooms.plan_rooms` (grounding and solving, its
bound :func:`reasoning.rooms.conflict_budget` of ``--conflicts`` at 30 rooms), and its expected
cost over the greedy order's (the order the solver tries first, the baseline in the same
process): ``cost_ratio`` <= 1. The bound is on the solver's work, so each replan is planned
``--repeat`` times (default 3) and its least time kept, the others being the same work slowed by
whatever else the machine runs; ``same_plans`` says whether every repeat gave the same plan.
Reported: median and worst ``ms`` over every replan, the mean and least ``cost_ratio``, and the
share of replans proved optimal. Target (the ASP-planning issue): worst ``ms`` <= 100.
Usage: ``python benchmarks/rooms_planner.py --json``.
"""

from __future__ import annotations

import argparse
import json
import math
import statistics
import sys
import time

import numpy as np
import tomllib

from bt.rooms import FloorRooms, rooms_problem
from reasoning.rooms import (
    CONFLICTS,
    conflict_budget,
    expected_cost,
    greedy_order,
    plan_rooms,
)
from robot.scenario.generate import GenerateRequest, generate_scenario
from robot.scenario.load import parse_scenario

BELIEFS = ("uniform", "peaked", "absent")


def _mass(kind: str, rooms: tuple[str, ...], rng: np.random.Generator) -> dict[str, float]:
    n = len(rooms)
    if kind == "uniform":
        p = np.full(n, 1.0 / n)
    elif kind == "peaked":
        p = rng.dirichlet(np.full(n, 0.3))
    else:
        p = np.full(n, 0.1 / n)
    return dict(zip(rooms, (float(x) for x in p), strict=True))


def run_floor(
    seed: int, rooms: int, conflicts: int, neighbours: int = 5, repeat: int = 1
) -> list[dict[str, float]]:
    """Every replan of every belief on the seed's floor, each planned ``repeat`` times."""
    req = GenerateRequest(rooms, (60, 60), 40, seed=seed)
    scenario = parse_scenario(tomllib.loads(generate_scenario(req)), f"generated seed {seed}")
    floor = FloorRooms(scenario.floorplan)
    rng = np.random.default_rng(seed)
    out = []
    for kind in BELIEFS:
        mass = _mass(kind, scenario.floorplan.rooms, rng)
        left = list(scenario.floorplan.rooms)
        start = scenario.robot_start
        while left:
            problem = rooms_problem(floor, start, left, {"target": mass})
            plans, ms, cpu_ms = [], math.inf, math.inf
            for _ in range(repeat):  # the same work each time: the least time is its cost
                t0, c0 = time.perf_counter(), time.process_time()
                plans.append(plan_rooms(problem, conflict_budget(len(left), conflicts), neighbours))
                ms = min(ms, (time.perf_counter() - t0) * 1e3)
                cpu_ms = min(cpu_ms, (time.process_time() - c0) * 1e3)
            plan = plans[0]
            greedy = expected_cost(problem, greedy_order(problem))
            out.append(
                {
                    "ms": ms,
                    "cpu_ms": cpu_ms,
                    "rooms": len(left),
                    "cost_ratio": plan.expected_cost / greedy if greedy > 0 else 1.0,
                    "optimal": float(plan.optimal),
                    "same": float(all(p == plan for p in plans)),
                }
            )
            first = plan.order[0]
            left.remove(first)
            start = floor.centres[first]
    return out


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--json", action="store_true", help="print one JSON document")
    parser.add_argument("--seeds", type=int, default=5, help="floors (seeds 0..N-1)")
    parser.add_argument("--rooms", type=int, default=30, help="rooms a floor")
    parser.add_argument(
        "--conflicts", type=int, default=CONFLICTS, help="the planner's bound on solver conflicts"
    )
    parser.add_argument("--neighbours", type=int, default=5, help="rooms driven to from each")
    parser.add_argument("--repeat", type=int, default=3, help="plans of each replan, least time")
    args = parser.parse_args(argv)
    run_floor(0, min(args.rooms, 5), args.conflicts)  # warm up imports and clingo
    rows = [
        r
        for s in range(args.seeds)
        for r in run_floor(s, args.rooms, args.conflicts, args.neighbours, args.repeat)
    ]
    full = [r for r in rows if r["rooms"] == args.rooms]
    ms = [r["ms"] for r in rows]
    doc = {
        "floors": args.seeds,
        "rooms": args.rooms,
        "conflicts": args.conflicts,
        "neighbours": args.neighbours,
        "repeat": args.repeat,
        "replans": len(rows),
        "median_ms": round(statistics.median(ms), 2),
        "worst_ms": round(max(ms), 2),
        "median_cpu_ms": round(statistics.median(r["cpu_ms"] for r in rows), 2),
        "worst_cpu_ms": round(max(r["cpu_ms"] for r in rows), 2),
        "median_ms_full_floor": round(statistics.median(r["ms"] for r in full), 2),
        "worst_ms_full_floor": round(max(r["ms"] for r in full), 2),
        "cost_ratio_mean": round(statistics.fmean(r["cost_ratio"] for r in rows), 4),
        "cost_ratio_min": round(min(r["cost_ratio"] for r in rows), 4),
        "cost_ratio_full_floor_mean": round(statistics.fmean(r["cost_ratio"] for r in full), 4),
        "optimal_share": round(statistics.fmean(r["optimal"] for r in rows), 3),
        "same_plans": all(r["same"] for r in rows),
        "target_worst_ms": 100.0,
    }
    print(json.dumps(doc, indent=None if args.json else 2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
