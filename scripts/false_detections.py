"""False detections on absent targets, the grid against PyBullet, on the same trials.

    python scripts/false_detections.py [--sim grid|bullet] [--seeds 0-39] [--point exact/absent]
                                       [--jobs 1]

Runs the ``h3-absent`` trials of one point (default ``exact/absent``: the target named but not
in the world, Bayes over cells and absence) on one backend and counts, per trial, the looks
whose scene said "detected": every one is false, as the target is not there. Prints JSON: per
trial the outcome, looks, false detections and the mean change in the log-odds of absence over
the looks that said "not here", and what each false detection's region held (a sibling, by
name, other objects, or nothing; by cell projection, as calibration labels regions); and the
totals. Whether false detections are spread over many trials or gathered in a few (a sibling
that looks like the target from every side) is what decides whether a run of them ends in a
claim; docs/EXPERIMENTS.md compares the two backends.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import math
import sys
from collections import Counter
from typing import Any

import numpy as np

from asppomdp.errors import ScenarioError
from bt.experiments import EXPERIMENTS
from bt.experiments.trials import progress_lines, run_options, run_pool
from bt.mission import Mission
from bt.runner import build_run, run_mission
from robot.scenario.expect import parse_seeds
from robot.scenario.load import load_scenario


def _log_odds(p: float) -> float:
    p = min(max(p, 1e-300), 1.0 - 1e-16)
    return math.log(p / (1.0 - p))


class LookLog:
    """A mission hook: per look, whether its scene said "detected", and p(absent) before and
    after its update (the one of the tick the look's update ran in: the prior is merged on
    the first tick, and only a look's update moves p(absent) in H3, whose KB is fixed)."""

    def __init__(self, mission: Mission, world: Any) -> None:
        self.mission = mission
        self.world = world
        self.declared: list[str] = []  # per false detection, what its region holds
        self.before = mission.p_absent
        self.looks: list[tuple[bool, float, float]] = []

    def before_tick(self, _tree: object) -> None:
        self.before = self.mission.p_absent

    def after_look(self, mission: Mission) -> None:
        assert mission.scene is not None
        detected = mission.scene.observation(mission.config.sharpen).detected
        self.looks.append((bool(detected), self.before, mission.p_absent))
        if detected:
            region, _ = mission.scene.sp.result()
            self.declared.append(self.truth(region))

    def truth(self, region: int | None) -> str:
        """What the declared region holds, labelled by cell projection as calibration labels
        regions: ``sibling:<name>`` (the nearest of the target's class), ``other`` or
        ``empty``."""
        world = self.world
        here = [
            o
            for o, r in zip(world.objects, self.scene_regions(world))
            if region is not None and int(r) == region
        ]
        cls = world.target.cls
        sibs = sorted(o.name for o in here if o.cls == cls)
        if sibs:
            return f"sibling:{sibs[0]}"
        return "other" if here else "empty"

    def scene_regions(self, world: Any) -> Any:
        assert self.mission.scene is not None
        cells = np.array([o.cell for o in world.objects], dtype=np.int64).reshape(-1, 2)
        return self.mission.scene.scene.region_of_cells(cells)


def trial(spec: Any) -> dict[str, Any]:
    """One trial of ``spec`` (on its own backend), with its looks counted."""
    run = build_run(load_scenario(spec.scenario), run_options(spec))
    log = LookLog(run.mission, run.world)
    run.mission.hooks = (*run.mission.hooks, log)
    run.tree.add_pre_tick_handler(log.before_tick)
    doc = run_mission(run)
    negatives = [_log_odds(b) - _log_odds(a) for det, a, b in log.looks if not det]
    return {
        "seed": spec.seed,
        "target": doc["target"],
        "outcome": doc["outcome"],
        "looks": len(log.looks),
        "false_detections": sum(det for det, _, _ in log.looks),
        "declared": log.declared,
        "absence_log_odds_per_negative": (
            round(sum(negatives) / len(negatives), 5) if negatives else None
        ),
    }


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sim", choices=("grid", "bullet"), default="grid")
    ap.add_argument("--seeds", default="0-39", help="first-last (default 0-39)")
    ap.add_argument("--point", default="exact/absent", help="an h3-absent point")
    ap.add_argument("--jobs", type=int, default=1, help="worker processes (default 1)")
    args = ap.parse_args(argv)
    try:
        seeds, _ = parse_seeds(args.seeds, "--seeds", "seeds")
    except ScenarioError as exc:
        print(exc, file=sys.stderr)
        return 2
    exp = EXPERIMENTS["h3-absent"]
    specs = [dataclasses.replace(s, sim=args.sim) for s in exp.specs(max(seeds) + 1, 0)
             if s.point == args.point and s.seed in seeds]  # fmt: skip
    if not specs:
        print(f"--point: no h3-absent point {args.point!r}", file=sys.stderr)
        return 2
    rows = run_pool(
        trial, specs, args.jobs, progress_lines(f"false-detections {args.sim}", len(specs))
    )
    looks = sum(r["looks"] for r in rows)
    false = sum(r["false_detections"] for r in rows)
    doc = {
        "sim": args.sim,
        "point": args.point,
        "trials": len(rows),
        "looks": looks,
        "false_detections": false,
        "per_look": round(false / max(1, looks), 5),
        "trials_with_false_detections": sum(r["false_detections"] > 0 for r in rows),
        "false_detections_per_trial": dict(
            sorted(Counter(r["false_detections"] for r in rows).items())
        ),
        "outcomes": dict(Counter(r["outcome"] for r in rows)),
        "declared_regions": dict(
            sorted(Counter(d.split(":")[0] for r in rows for d in r["declared"]).items())
        ),
        "rows": rows,
    }
    print(json.dumps(doc, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
