"""Calibration recorder (DESIGN 7): render views like a mission's and record what the operators
say about every image region, with the ground truth beside it.

:func:`record_views` builds a mission's :class:`robot.bullet.backend.BulletBackend` on a
:class:`~robot.world.World` (floor plan, doors, every object, the robot's URDF, so the camera is
the mission's ``camera_link``), and for each :class:`ViewSpec` stands the robot on the viewpoint
cell's centre facing the look-at cell's centre and takes the backend's own ``capture()`` (the
view's target, only, hidden from the recogniser's report), then runs every operator of
:data:`robot.vision.operators.OPERATORS` once on every region for the target's class and name.

*A calibration rig, not a mission:* the robot's base is put at each viewpoint with
``resetBasePositionAndOrientation`` (at the height it settled to on its wheels once). Missions
never do this; they drive and turn under physics. The camera pose is the same either way, and
teleporting keeps a view's cost to one render.

Labels come from world truth by **cell projection**, as missions map cells to regions
(``scene.region_of_cells`` of each object's cell): a region's state is ``target`` if the
target's cell projects there, else ``distractor`` if a same-class non-target object's cell does,
else ``other`` if any other object's cell does, else ``empty``. The segmentation mask is used
for labels only (which objects are visible, which object a recognised blob is).

Distances and bearings are measured from the camera's foot point on the floor and its heading
(bearing positive counter-clockwise, i.e. to the image's left), to cell centres, in metres and
degrees. Records hold plain JSON types; wall-clock timings sit under ``"timing"`` so a fit that
drops that key is a pure function of the seed. This module never imports ``pomdp`` or ``bt``:
``bt.calibration.pipeline`` draws the views from the VS action set and fits the model.
"""

from __future__ import annotations

import dataclasses
import math
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import numpy.typing as npt
import pybullet as p

from asppomdp.grid import Cell
from asppomdp.sensing_schema import REGION_STATES
from robot.bullet.backend import BulletBackend
from robot.bullet.camera import CameraConfig, Transform
from robot.bullet.scene import BulletScene
from robot.floorplan import range_bearing
from robot.vision.operators import OPERATORS
from robot.world import PlacedObject, World

VISIBLE_MIN_PX = 20  # mask pixels for an object to count as visible (a label)
_DIGITS = 4


@dataclass(frozen=True, eq=False)
class ViewSpec:
    """One calibration view: stand on ``viewpoint`` facing ``look_at``, searching for object
    ``target`` (a name; a made-up one stands for an absent target) of ``target_class``;
    ``state_cells`` are the ``(n, 2)`` cells the VS-POMDP searches."""

    viewpoint: Cell
    look_at: Cell
    target: str
    target_class: str
    state_cells: npt.NDArray[np.int64] = field(
        default_factory=lambda: np.zeros((0, 2), dtype=np.int64)
    )


def _r(x: float) -> float:
    return round(float(x), _DIGITS)


def _mean_or_none(x: npt.NDArray[np.float64]) -> float | None:
    return _r(float(x.mean())) if x.size else None


def foot_and_heading(world_from_camera: Transform) -> tuple[npt.NDArray[np.float64], float]:
    """The camera's foot point on the floor ``(x, y)`` and its heading (rad, REP 103)."""
    fwd = world_from_camera.rotation[:, 0]
    return world_from_camera.position[:2].copy(), math.atan2(float(fwd[1]), float(fwd[0]))


class CalibrationRig:
    """A mission's backend (:class:`~robot.bullet.backend.BulletBackend`, ``DIRECT``) whose
    robot is put at each viewpoint by hand: the office, robot, camera and scene are the
    mission's own, only the way the camera gets there differs."""

    def __init__(self, world: World, camera: CameraConfig | None = None) -> None:
        self.world = world
        self.floorplan = world.floorplan
        self.backend = BulletBackend(world, camera=camera)
        self.camera = self.backend.camera
        self.sim = self.backend.sim
        self.robot = self.backend.robot
        pos, _ = self.sim.client.getBasePositionAndOrientation(self.robot.body)
        self._base_z = float(pos[2])  # the height it settled to on its wheels

    def place_camera(self, viewpoint: Cell, look_at: Cell) -> Transform:
        """Stand the robot on ``viewpoint``'s centre facing ``look_at``'s (rig only: a reset)."""
        x, y = self.floorplan.cell_center_xy(viewpoint)
        tx, ty = self.floorplan.cell_center_xy(look_at)
        yaw = math.atan2(ty - y, tx - x) if math.hypot(tx - x, ty - y) > 1e-9 else 0.0
        return self.place_pose(x, y, yaw)

    def place_pose(
        self, x: float, y: float, yaw: float, pitch_deg: float | None = None
    ) -> Transform:
        """Stand the robot at ``(x, y)`` facing ``yaw`` (rad), level on its wheels (rig only:
        a reset), e.g. where a mission's robot stood for a look; with ``pitch_deg``, tilted
        nose up or down until its camera pitches that much down, as a look's recorded
        attitude says the driven robot's did (it rocks on its casters as it stops)."""
        c = self.sim.client
        tilt = 0.0
        for _ in range(4):
            c.resetBasePositionAndOrientation(
                self.robot.body, [x, y, self._base_z], p.getQuaternionFromEuler([0.0, tilt, yaw])
            )
            if pitch_deg is None:
                break
            error = pitch_deg - camera_attitude(self.robot.world_from_camera())["pitch_deg"]
            if abs(error) < 1e-3:
                break
            tilt += math.radians(error)  # the base's pitch adds to the camera's mount
        c.resetBaseVelocity(self.robot.body, [0.0, 0.0, 0.0], [0.0, 0.0, 0.0])
        return self.robot.world_from_camera()

    def object_pose(self, name: str) -> tuple[float, float, float]:
        """Where PyBullet stands object ``name``: ``(x, y, yaw)`` (m, m, rad)."""
        body = next(b for b, o in self.sim.body_object.items() if o.name == name)
        pos, orn = self.sim.client.getBasePositionAndOrientation(body)
        return float(pos[0]), float(pos[1]), float(p.getEulerFromQuaternion(orn)[2])

    def capture(self, target: str) -> BulletScene:
        """The mission's ``BulletBackend.capture()`` from where the camera stands, with
        ``target`` (only) hidden from the recogniser's report."""
        return dataclasses.replace(self.backend.capture(), hidden_names=frozenset({target}))

    def close(self) -> None:
        self.backend.close()

    def __enter__(self) -> CalibrationRig:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def camera_attitude(world_from_camera: Transform) -> dict[str, float]:
    """The camera's height (m), pitch (deg, down) and roll (deg) in the world: what a robot
    that drove to its pose may hold otherwise than one stood there by hand."""
    r = world_from_camera.rotation
    pitch = -math.degrees(math.asin(float(np.clip(r[2, 0], -1.0, 1.0))))
    roll = math.degrees(math.atan2(float(r[2, 1]), float(r[2, 2])))
    return {
        "height_m": _r(world_from_camera.position[2]),
        "pitch_deg": _r(pitch),
        "roll_deg": _r(roll),
    }


def _label_regions(
    n_regions: int,
    obj_region: npt.NDArray[np.int64],
    obj_dist: npt.NDArray[np.float64],
    objects: Sequence[PlacedObject],
    target: str,
    target_class: str,
) -> tuple[list[str], list[float | None]]:
    """Each region's state and the distance to the nearest object of that state (or None)."""
    is_target = np.array([o.name == target for o in objects], dtype=bool)
    same = np.array([o.cls == target_class for o in objects], dtype=bool) & ~is_target
    states: list[str] = []
    dists: list[float | None] = []
    for r in range(n_regions):
        here = obj_region == r
        # target, distractor, other, in that order of precedence; else empty
        for state, kind in zip(REGION_STATES, (is_target, same, ~is_target), strict=False):
            sel = here & kind
            if sel.any():
                states.append(state)
                dists.append(_r(obj_dist[sel].min()))
                break
        else:
            states.append(REGION_STATES[-1])
            dists.append(None)
    return states, dists


def _field(blob: Any, name: str, index: int, default: Any = None) -> Any:
    if hasattr(blob, name):
        return getattr(blob, name)
    if isinstance(blob, (tuple, list)) and len(blob) > index:
        return blob[index]
    return default


def _blob_body(blob: Any, body: npt.NDArray[np.int32]) -> int | None:
    """The body whose mask pixels cover a blob, if the blob says where it is in the image
    (a boolean ``mask`` of the image's shape or a ``box`` ``(row0, row1, col0, col1)``)."""
    mask = getattr(blob, "mask", None)
    if mask is not None and np.shape(mask) == body.shape:
        ids = body[np.asarray(mask, dtype=bool)]
    else:
        box = getattr(blob, "box", None)
        if box is None:
            return None
        r0, r1, c0, c1 = (int(v) for v in box)
        ids = body[r0:r1, c0:c1].ravel()
    ids = ids[ids >= 0]
    if ids.size == 0:
        return None
    return int(np.bincount(ids).argmax())


def _blob_truth(
    blob: Any,
    scene: BulletScene,
    rig: CalibrationRig,
    px_by_name: dict[str, int],
    name: str,
    cell: Any,
) -> str | None:
    """The true name of the object a recognised blob is (segmentation mask: labels only).

    The object whose pixels cover the blob when the blob says where it is; otherwise, among
    the objects with mask pixels standing within one cell of the reported cell, the reported
    name if it is one of them, else the nearest same-class one (a sibling confusion), else the
    nearest; ``None`` when no object in view stands there."""
    covering = _blob_body(blob, scene.image.body)
    if covering is not None:
        obj = rig.sim.body_object.get(covering)
        return None if obj is None else obj.name
    in_view = [o for o in rig.world.objects if px_by_name.get(o.name, 0) > 0]
    if cell is not None:
        r, c = int(cell[0]), int(cell[1])
        in_view = [o for o in in_view if max(abs(o.cell[0] - r), abs(o.cell[1] - c)) <= 1]
        in_view.sort(key=lambda o: (abs(o.cell[0] - r) + abs(o.cell[1] - c), o.name))
    if any(o.name == name for o in in_view):
        return name
    cls = next((o.cls for o in rig.world.objects if o.name == name), None)
    same = [o for o in in_view if o.cls == cls]
    pick = same or in_view
    return pick[0].name if pick else None


def _recognised(
    scene: BulletScene,
    rig: CalibrationRig,
    px_by_name: dict[str, int],
    foot: npt.NDArray[np.float64],
    heading: float,
) -> tuple[str, list[dict[str, Any]]]:
    """What the scene's recogniser reports, each entry labelled with the true name of the
    object it is (``truth``, from the mask) and whether the report is ``correct``.

    ``recognise()`` (per blob: name, cls, cell, distance_m, score) when the scene has it, else
    ``seen_objects()`` (name, cls, cell, confidence; its names come from the mask, so they are
    always correct: the record then says so in ``"recogniser"``)."""
    recognise = getattr(scene, "recognise", None)
    source = "recognise" if callable(recognise) else "seen_objects"
    blobs = recognise() if callable(recognise) else scene.seen_objects()
    out = []
    for blob in blobs:
        name = str(_field(blob, "name", 0))
        cls = str(_field(blob, "cls", 1))
        cell = _field(blob, "cell", 2)
        dist = _field(blob, "distance_m", 3)
        score = _field(blob, "score", 4, _field(blob, "confidence", 3))
        if dist is None or source == "seen_objects":
            dist = None
            if cell is not None:
                d, _ = range_bearing(foot, heading, rig.floorplan.cell_centers_xy([cell]))
                dist = float(d[0])
        truth = _blob_truth(blob, scene, rig, px_by_name, name, cell)
        out.append(
            {
                "reported": name,
                "cls": cls,
                "distance_m": None if dist is None else _r(dist),
                "score": None if score is None else _r(score),
                "correct": truth == name,
                "truth": truth,
            }
        )
    return source, out


def record_view(
    rig: CalibrationRig, view: ViewSpec, index: int = 0, world_seed: int | None = None
) -> dict[str, Any]:
    """Render one view and record every operator on every region with the truth beside it."""
    world, plan = rig.world, rig.floorplan
    t0 = time.perf_counter()
    wfc = rig.place_camera(view.viewpoint, view.look_at)
    scene = rig.capture(view.target)
    t1 = time.perf_counter()
    foot, heading = foot_and_heading(wfc)
    n_regions = int(np.prod(scene.regions_shape))

    objects = list(world.objects)
    obj_cells = np.array([o.cell for o in objects], dtype=np.int64).reshape(-1, 2)
    obj_region = scene.region_of_cells(obj_cells) if objects else np.zeros(0, np.int64)
    obj_dist, _ = range_bearing(foot, heading, plan.cell_centers_xy(obj_cells))

    target_obj = next((o for o in objects if o.name == view.target), None)
    target_region, t_dist, t_bear = -1, None, None
    if target_obj is not None:
        target_region = int(scene.region_of_cells(np.array([target_obj.cell]))[0])
        if target_region >= 0:
            d, bb = range_bearing(foot, heading, plan.cell_centers_xy([target_obj.cell]))
            t_dist, t_bear = _r(d[0]), _r(bb[0])

    cells = np.asarray(view.state_cells, dtype=np.int64).reshape(-1, 2)
    cell_region = scene.region_of_cells(cells) if len(cells) else np.zeros(0, np.int64)
    cell_dist, cell_bear = range_bearing(foot, heading, plan.cell_centers_xy(cells))

    states, dists = _label_regions(
        n_regions, obj_region, obj_dist, objects, view.target, view.target_class
    )
    siblings = [
        i for i, o in enumerate(objects) if o.cls == view.target_class and o.name != view.target
    ]
    regions = []
    t_ops = time.perf_counter()
    for r in range(n_regions):
        in_r = cell_region == r
        ops: dict[str, bool] = {}
        scores: dict[str, float] = {}
        for op in OPERATORS:
            res = scene.apply(op, r, view.target_class, view.target)
            ops[op] = bool(res.detected)
            scores[op] = _r(res.score)
        mean_cells = _mean_or_none(cell_dist[in_r])
        regions.append(
            {
                "state": states[r],
                "distance_m": dists[r] if states[r] != "empty" else mean_cells,
                "n_cells": int(in_r.sum()),
                "cells_distance_m": mean_cells,
                # the target's siblings standing in the region: what the instance operator
                # may mistake for the target (bt.calibration.fit.model.fit_resemblance)
                "siblings": [
                    [objects[i].name, _r(obj_dist[i])] for i in siblings if obj_region[i] == r
                ],
                "ops": ops,
                "scores": scores,
            }
        )
    t2 = time.perf_counter()

    body = scene.image.body
    counts = np.bincount(body[body >= 0].ravel()) if (body >= 0).any() else np.zeros(0, int)
    px_by_name: dict[str, int] = {}
    for body_id in np.flatnonzero(counts):
        obj = rig.sim.body_object.get(int(body_id))
        if obj is not None:
            px_by_name[obj.name] = int(counts[body_id])
    min_px = VISIBLE_MIN_PX
    visible = []
    for o, d in zip(objects, obj_dist):
        n = px_by_name.get(o.name, 0)
        if o.name != view.target and n >= min_px:
            visible.append({"name": o.name, "cls": o.cls, "distance_m": _r(d), "px": n})
    recogniser, recognised = _recognised(scene, rig, px_by_name, foot, heading)
    # As seen_objects() does: a report of the target's own name is not told to the KB.
    recognised = [r for r in recognised if r["reported"] != view.target]
    t3 = time.perf_counter()

    seen = np.flatnonzero(cell_region >= 0)
    return {
        "world_seed": int(world.seed if world_seed is None else world_seed),
        "view": int(index),
        "viewpoint": [int(v) for v in view.viewpoint],
        "look_at": [int(v) for v in view.look_at],
        "target": view.target,
        "target_class": view.target_class,
        "target_present": target_obj is not None,
        "target_region": target_region,
        "target_distance_m": t_dist,
        "target_bearing_deg": t_bear,
        "target_px": px_by_name.get(view.target, 0),
        "camera": camera_attitude(wfc),
        "regions": regions,
        "cells": [
            [int(cells[i, 0]), int(cells[i, 1]), int(cell_region[i]), _r(cell_dist[i]), _r(b)]
            for i, b in zip(seen, cell_bear[seen])
        ],
        "recogniser": recogniser,
        "recognised": recognised,
        "visible": visible,
        "timing": {
            "render_ms": round((t1 - t0) * 1e3, 3),
            "ops_ms": round((t2 - t_ops) * 1e3, 3),
            "recognise_ms": round((t3 - t2) * 1e3, 3),
        },
    }


def record_views(
    world: World,
    views: Sequence[ViewSpec],
    camera: CameraConfig | None = None,
    progress: Callable[[int, int], None] | None = None,
    *,
    world_seed: int | None = None,
) -> list[dict[str, Any]]:
    """One record per view of ``world`` (module docstring); ``progress(done, total)`` after
    each. ``world_seed`` is written into the records (default ``world.seed``)."""
    out = []
    with CalibrationRig(world, camera) as rig:
        for i, view in enumerate(views):
            out.append(record_view(rig, view, i, world_seed))
            if progress is not None:
                progress(i + 1, len(views))
    return out


def without_timing(record: dict[str, Any]) -> dict[str, Any]:
    """The record minus its wall-clock timings (what a deterministic fit may read)."""
    return {k: v for k, v in record.items() if k != "timing"}


__all__ = [
    "REGION_STATES",
    "CalibrationRig",
    "ViewSpec",
    "camera_attitude",
    "record_view",
    "record_views",
    "without_timing",
]
