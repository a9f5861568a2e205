"""Calibration from missions' own looks: where the instance operator meets a target's siblings.

Calibration's views stand the camera on a viewpoint cell's centre, facing a cell's centre. A
mission's robot drives there on its wheels, stops where it stops and looks at the cell its
belief favours, which after a first mistake is the sibling's own, from nearer and more squarely
each time. How often the instance operator takes a resembling sibling for the target is a
matter of such views: the label's score sits near the operator's threshold, so the views
decide (docs/EXPERIMENTS.md, "The grid against PyBullet").

:func:`collect_mission_looks` runs PyBullet missions (the bundled scenario, every other one an
absent target's search, which meets siblings most) and records, after every look, each image
region that holds siblings of the target and not the target, where the SP applied the
instance operator: the region's siblings (name and distance, by cell projection, as
calibration labels regions) and the operator's answer. The records take calibration's region
format (case ``mission``), so :func:`bt.calibration.fit.model.fit_resemblance` counts them with the
calibration views' exposures; nothing else is fitted on them.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any

import numpy as np

from bt.calibration.fit.model import MISSION_CASE
from bt.mission import Mission
from robot.floorplan import range_bearing

Progress = Callable[[int, int], None]


class LookRecorder:
    """A mission hook: per look, the instance operator's answers on sibling regions."""

    def __init__(self, mission: Mission, seed: int) -> None:
        self.seed = seed
        ops = mission.sp_config.operators
        self.instance = [(i, o.name) for i, o in enumerate(ops) if o.level == "instance"]
        self.records: list[dict[str, Any]] = []
        self.looks = 0

    def after_look(self, mission: Mission) -> None:
        self.looks += 1
        scene = mission.scene
        if scene is None or not self.instance:
            return
        k, op = self.instance[0]
        target = mission.target
        world = mission.world
        sibs = world.siblings(target.name, target.cls)
        if not sibs:
            return
        cells = np.array([o.cell for o in sibs], dtype=np.int64)
        region = scene.scene.region_of_cells(cells)
        pose = mission.backend.robot_pose()
        plan = world.floorplan
        dist, bearing = range_bearing((pose.x, pose.y), pose.yaw, plan.cell_centers_xy(cells))
        own = -1
        if target.present:
            here = next(o.cell for o in world.objects if o.name == target.name)
            own = int(scene.scene.region_of_cells(np.array([here]))[0])
        regions, cell_rows = [], []
        for r in sorted({int(x) for x in region if x >= 0} - {own}):
            z = scene.sp.applied.get((k, r))
            if z is None:
                continue
            mine = np.flatnonzero(region == r)
            regions.append({
                "region": r,
                "state": "distractor",
                "distance_m": round(float(dist[mine].min()), 4),
                "siblings": [[sibs[i].name, round(float(dist[i]), 4)] for i in mine],
                "ops": {op: bool(z)},
            })  # fmt: skip
            for i in mine:
                c = sibs[i].cell
                cell_rows.append(
                    [int(c[0]), int(c[1]), len(regions) - 1, round(float(dist[i]), 4),
                     round(float(bearing[i]), 4)]
                )  # fmt: skip
        if regions:
            self.records.append({
                "world": -1,
                "seed": self.seed,
                "case": MISSION_CASE,
                "look": self.looks - 1,
                "target": target.name,
                "target_class": target.cls,
                "target_region": -1,
                "regions": regions,
                "cells": cell_rows,
            })  # fmt: skip


def _mission(task: tuple[str, int, str]) -> list[dict[str, Any]]:
    """One PyBullet mission's sibling looks (a process pool's task)."""
    from bt.runner import RunOptions, build_run, run_mission
    from robot.scenario.load import load_scenario

    scenario, seed, target = task
    run = build_run(load_scenario(scenario), RunOptions(sim="bullet", seed=seed, target=target))
    rec = LookRecorder(run.mission, seed)
    run.mission.hooks = (*run.mission.hooks, rec)
    run_mission(run)
    return rec.records


def collect_mission_looks(
    seeds: Sequence[int],
    scenario: str = "office",
    jobs: int = 1,
    progress: Progress | None = None,
) -> list[dict[str, Any]]:
    """The sibling looks of one PyBullet mission a seed (:class:`LookRecorder`), in seed
    order: an absent target of a class drawn by the world for even seeds, a present one for
    odd ones."""
    from bt.experiments.trials import run_pool

    tasks = [(scenario, s, "absent:*" if s % 2 == 0 else "*") for s in seeds]
    done = [0]

    def tick(_result: object) -> None:
        done[0] += 1
        if progress is not None:
            progress(done[0], len(tasks))

    out: list[dict[str, Any]] = []
    for records in run_pool(_mission, tasks, jobs, tick):
        out.extend(records)
    return out


__all__ = ["LookRecorder", "collect_mission_looks"]
