"""How well the sensing model predicts a backend's operators on missions' own looks.

Calibration fits the operators' rates on views drawn at random (and missions' looks at
siblings); a mission's looks are the policy's, from where the robot stopped, at the cells its
belief favours. :class:`FitRecorder` labels every region an operator was applied to in a look
as the grid backend labels it (:func:`robot.grid.label_regions`: by cell projection, from the
robot's pose after the look) and records the operator's answer beside the rate the grid would
have sampled it with (:meth:`robot.grid.GridSensing.rate`; on the target, with the share of it
seen from the robot's own pose when the model has a visibility section). On the grid the two
agree by construction, up to chance; on PyBullet they say whether the grid predicts what
PyBullet's perception does where the policy looks.

On the target each record also holds what the view shows of it from the robot's pose (the
share seen and the label's obliqueness, :mod:`robot.occlusion`), the objects whose boxes hide
part of it, and on PyBullet the camera's attitude (height, pitch, roll) as the robot stood.

:func:`collect_look_fit` runs an experiment's own trials with the recorder, and
:func:`summarise` turns the records into observed against expected positives per operator and
region state (and per distance bin of the model, per bin of the share and of the obliqueness),
with the z-score of the difference under independent Bernoulli answers. :func:`replay_looks`
renders a trial's looks at its target again with the robot stood there by hand, to tell what
the view holds from how the driven robot stood.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable, Iterable, Sequence
from dataclasses import replace
from typing import Any

import numpy as np

from bt.calibration.fit.model import OBLIQUE_EDGES_DEG, VISIBLE_FRACTION_EDGES
from bt.mission import Mission
from pomdp.sensing import bin_at
from robot.floorplan import range_bearing
from robot.grid import GridSensing, label_regions
from robot.occlusion import Camera, facing_side, object_boxes, occluders, target_view

STATES = ("target", "distractor", "other", "empty")


class FitRecorder:
    """A mission hook: per look, each applied operator's answer and the grid's rate for it."""

    def __init__(self, mission: Mission, sensing: GridSensing, trial: dict[str, Any]) -> None:
        self.sensing = sensing
        vis = mission.sensing.visibility
        world = mission.world
        self._shares = vis is not None and mission.target.present  # the model's own terms
        # every object's box where PyBullet stands it: the model's extents, else the default
        self._boxes = object_boxes(
            world.objects, world.floorplan, vis.box if vis is not None else lambda _c, _v: None
        )
        self._camera = mission.sensing.camera
        self.trial = trial
        self.operators = [o.name for o in mission.sp_config.operators]
        self.records: list[dict[str, Any]] = []
        self.looks = 0

    def after_look(self, mission: Mission) -> None:
        self.looks += 1
        run = mission.scene
        if run is None:
            return
        target = mission.target
        world = mission.world
        objects = list(world.objects)
        cells = np.array([o.cell for o in objects], dtype=np.int64).reshape(-1, 2)
        region = run.scene.region_of_cells(cells)
        pose = mission.backend.robot_pose()
        plan = world.floorplan
        dist, bearing = range_bearing((pose.x, pose.y), pose.yaw, plan.cell_centers_xy(cells))
        seen = run.region >= 0
        states, siblings = label_regions(
            [(o.name, o.cls) for o in objects],
            [int(r) for r in region],
            dist,
            np.abs(bearing),
            run.region[seen],
            run.distance_m[seen],
            run.bearing_deg[seen],
            target.name,
            target.cls,
            mission.sp_config.n_regions,
        )
        cam = Camera.of(pose.x, pose.y, pose.yaw, self._camera)
        in_front = occluders(cam, self._boxes, target.name)
        true_bearing = None
        if target.name in self._boxes:  # from where the target truly stands, its quadrant
            box = self._boxes[target.name]
            _, b = range_bearing((pose.x, pose.y), pose.yaw, [(box.x, box.y)])
            true_bearing = round(float(b[0]), 3)
        # what the view shows of the target, from the robot's own pose
        visible = target_view(cam, self._boxes, target.name) if self._shares else None
        attitude = _camera_attitude(mission.backend)
        for (k, r), z in sorted(run.sp.applied.items()):
            op = self.operators[k]
            state, d, th = states[r]
            p = self.sensing.rate(op, state, d, th, siblings[r], target.name, visible)
            on_target = state == "target"
            shown = visible if on_target else None
            self.records.append({
                **self.trial,
                "look": self.looks - 1,
                "pose": [round(pose.x, 4), round(pose.y, 4), round(pose.yaw, 5)],
                "operator": op,
                "region": r,
                "state": state,
                "distance_m": round(d, 4),
                "bearing_deg": round(th, 3),
                "siblings": [s[0] for s in siblings[r]],
                "detected": bool(z),
                "p_model": round(p, 6),
                "occluders": in_front if on_target else [],
                "target_bearing_deg": true_bearing if on_target else None,
                "visible_fraction": None if shown is None else round(shown.share, 4),
                "oblique_deg": None if shown is None else round(shown.oblique_deg, 3),
                **attitude,
            })  # fmt: skip


def _camera_attitude(backend: Any) -> dict[str, float | None]:
    """The camera's height, pitch and roll at the look (``camera_*`` keys) on PyBullet, whose
    robot drove there; None on the grid, whose camera has no attitude of its own."""
    robot = getattr(backend, "robot", None)
    if robot is None or not hasattr(robot, "world_from_camera"):
        return {"camera_height_m": None, "camera_pitch_deg": None, "camera_roll_deg": None}
    from bt.calibration.rigs.views import camera_attitude

    return {f"camera_{k}": v for k, v in camera_attitude(robot.world_from_camera()).items()}


def _trial(task: tuple[Any, str]) -> dict[str, Any]:
    """One trial with the recorder (a process pool's task): its records and outcome."""
    from bt.experiments.trials import run_options
    from bt.runner import build_run, grid_sensing, run_mission
    from robot.scenario.load import load_scenario

    spec, sim = task
    run = build_run(load_scenario(spec.scenario), run_options(replace(spec, sim=sim)))
    trial = {"point": spec.point, "seed": spec.seed, "target": run.world.target.name}
    rec = FitRecorder(run.mission, grid_sensing(run.world, run.mission.sensing), trial)
    run.mission.hooks = (*run.mission.hooks, rec)
    doc = run_mission(run)
    outcome = {**trial, "success": bool(doc["success"]), "decisions": doc["decisions"],
               "time_units": float(doc["time_units"]), "looks": rec.looks}  # fmt: skip
    return {"records": rec.records, "trial": outcome}


def replay_looks(
    task: tuple[Any, Sequence[dict[str, Any]]], attitude: bool = False
) -> list[dict[str, Any]]:
    """Re-render one trial's looks at its target with the robot stood by hand at each look's
    recorded pose (:class:`bt.calibration.rigs.views.CalibrationRig`, level on its wheels, as
    calibration stands it; with ``attitude``, tilted to the camera pitch the look recorded,
    where it did), and apply each operator the mission applied to the target's region there
    again (a process pool's task: the trial's spec and its look records).

    One row per such record: the record, the rig's answer and score (``rig_detected``,
    ``rig_score``), the region the rig's image puts the target's cell in
    (``rig_target_region``), the rig camera's attitude (``rig_camera_*``) and the side of the
    target that faces the camera (``target_side``, :func:`robot.occlusion.facing_side`).
    Where the two images put the target's cell in the same region and the answers still
    differ, the difference is the robot's (how it stood after driving there), not the
    view's."""
    from bt.calibration.rigs.views import CalibrationRig, camera_attitude
    from bt.experiments.trials import run_options
    from bt.runner import build_run
    from robot.scenario.load import load_scenario

    spec, rows = task
    world = build_run(load_scenario(spec.scenario), run_options(replace(spec, sim="grid"))).world
    target = world.target
    obj = next((o for o in world.objects if o.name == target.name), None)
    mine = [r for r in rows if r["state"] == "target"]
    if obj is None or not mine:
        return []
    out: list[dict[str, Any]] = []
    by_look = itertools.groupby(sorted(mine, key=lambda r: int(r["look"])), lambda r: r["look"])
    with CalibrationRig(world) as rig:
        ox, oy, oyaw = rig.object_pose(obj.name)
        for _look, group in by_look:
            looks = list(group)
            x, y, yaw = (float(v) for v in looks[0]["pose"])
            pitch = looks[0].get("camera_pitch_deg") if attitude else None  # None on the grid
            wfc = rig.place_pose(x, y, yaw, pitch)
            scene = rig.capture(target.name)
            region = int(scene.region_of_cells(np.array([obj.cell], dtype=np.int64))[0])
            seen = {f"rig_camera_{k}": v for k, v in camera_attitude(wfc).items()}
            seen["target_side"] = facing_side((x, y), (ox, oy), oyaw)
            for r in looks:
                res = scene.apply(r["operator"], int(r["region"]), obj.cls, target.name)
                out.append({**r, "rig_detected": bool(res.detected),
                            "rig_score": round(float(res.score), 4),
                            "rig_target_region": region, **seen})  # fmt: skip
    return out


def collect_look_fit(
    specs: Sequence[Any],
    sim: str,
    jobs: int = 1,
    on_result: Callable[[dict[str, Any]], None] = lambda _result: None,
) -> tuple[list[dict[str, Any]], list[dict[str, Any]]]:
    """Run ``specs`` (:class:`bt.experiments.trials.TrialSpec`) on ``sim`` with a
    :class:`FitRecorder` (``on_result`` called as each trial ends, e.g.
    :func:`bt.experiments.trials.progress_lines`); the look records and the trials' outcomes,
    in the specs' order."""
    from bt.experiments.trials import run_pool

    records: list[dict[str, Any]] = []
    trials: list[dict[str, Any]] = []
    for out in run_pool(_trial, [(s, sim) for s in specs], jobs, on_result):
        records.extend(out["records"])
        trials.append(out["trial"])
    return records, trials


def _cell(rows: Sequence[dict[str, Any]]) -> dict[str, Any]:
    n = len(rows)
    yes = sum(r["detected"] for r in rows)
    p = np.array([r["p_model"] for r in rows], dtype=float)
    expected = float(p.sum())
    var = float((p * (1.0 - p)).sum())
    return {
        "n": n,
        "observed": yes,
        "expected": round(expected, 2),
        "observed_rate": round(yes / n, 4) if n else None,
        "expected_rate": round(expected / n, 4) if n else None,
        "z": round((yes - expected) / math.sqrt(var), 2) if var > 0 else None,
    }


def summarise(
    records: Iterable[dict[str, Any]], distance_edges_m: Sequence[float] = ()
) -> dict[str, Any]:
    """Observed against expected positives per ``operator`` and region ``state``, and, with
    ``distance_edges_m`` (the model's bins, the last without an upper end), per distance bin
    of each; on the target, per bin of the share of it seen and of its label's obliqueness
    where the records hold them."""
    rows = list(records)
    out: dict[str, Any] = {}
    for op in sorted({r["operator"] for r in rows}):
        out[op] = {}
        for state in STATES:
            mine = [r for r in rows if r["operator"] == op and r["state"] == state]
            if not mine:
                continue
            cell = _cell(mine)
            if len(distance_edges_m) > 1:
                edges = list(distance_edges_m)
                labels = [f"{lo:g}-{hi:g}" for lo, hi in itertools.pairwise(edges[:-1])]
                labels.append(f"{edges[-2]:g}+")  # the model's last bin has no upper end
                bins: list[list[dict[str, Any]]] = [[] for _ in labels]
                for r in mine:
                    bins[bin_at(edges, r["distance_m"])].append(r)
                cell["by_distance"] = {lab: _cell(b) for lab, b in zip(labels, bins) if b}
            # on the target: by the model's bins of the share seen and of the obliqueness
            for key, at, name in (
                ("visible_fraction", VISIBLE_FRACTION_EDGES, "by_visible"),
                ("oblique_deg", OBLIQUE_EDGES_DEG, "by_oblique"),
            ):
                if groups := binned(mine, key, at):
                    cell[name] = {lab: _cell(b) for lab, b in groups.items()}
            out[op][state] = cell
    return out


def binned(
    rows: Sequence[dict[str, Any]], key: str, edges: Sequence[float]
) -> dict[str, list[dict[str, Any]]]:
    """The ``rows`` that hold ``key``, by its bin of ``edges`` (labelled ``lo-hi``; empty
    bins left out)."""
    by_bin: list[list[dict[str, Any]]] = [[] for _ in range(len(edges) - 1)]
    for r in rows:
        if r.get(key) is not None:
            by_bin[bin_at(edges, r[key])].append(r)
    return {f"{lo:g}-{hi:g}": b for (lo, hi), b in zip(itertools.pairwise(edges), by_bin) if b}


__all__ = ["STATES", "FitRecorder", "binned", "collect_look_fit", "replay_looks", "summarise"]
