"""How much of an object a camera sees, from where the objects stand: frame edges and objects
in front.

The grid's labels place an object at its cell's centre; PyBullet renders it where it stands,
in a quadrant of the cell, with a box of its own size, behind whatever stands nearer. From one
viewpoint a target cut by the image's edge or hidden behind a nearer object stays so look
after look, and the operators' answers on it follow (``scripts/visibility_rates.py``).

:func:`visible_fraction` samples the front face of an object's box (as the camera faces it) on a
small grid of points and counts those inside the camera's field of view and not behind any
other box on the way: each sight line is tested against the other boxes with the slab method.
Boxes are axis-aligned in the map frame (the objects stand at multiples of 90°).

:func:`label_obliqueness` is the other thing a view decides: the angle between the sight line
to an object's centre and the normal of the nearest face of its box. Every model carries its
label round four sides of a tag centred on it (:mod:`robot.bullet.models`), so the label faces
the camera square at 0° and shows two foreshortened halves at 45°, where calibration's renders
match it by features far less often (``docs/EXPERIMENTS.md``, perception).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Protocol

import numpy as np
import numpy.typing as npt

from asppomdp.grid import Cell
from robot.floorplan import FloorPlan
from robot.world import PlacedObject, model_variant, object_yaw

FloatArray = npt.NDArray[np.float64]


@dataclass(frozen=True)
class Box:
    """An object's axis-aligned box on the floor: centre ``(x, y)``, half-extents and height."""

    x: float
    y: float
    half_x: float
    half_y: float
    height: float


class ImageCamera(Protocol):
    """What :meth:`Camera.of` reads of a camera's description."""

    @property
    def horizontal_fov_deg(self) -> float: ...
    @property
    def width_px(self) -> int: ...
    @property
    def height_px(self) -> int: ...
    @property
    def height_m(self) -> float: ...
    @property
    def pitch_deg(self) -> float: ...


@dataclass(frozen=True)
class Camera:
    """A camera at ``(x, y)``, ``height_m`` above the floor, facing ``yaw`` (rad), pitched
    ``pitch_deg`` down, with the image's horizontal and vertical fields of view."""

    x: float
    y: float
    yaw: float
    height_m: float = 0.486
    pitch_deg: float = 15.0
    horizontal_fov_deg: float = 60.0
    vertical_fov_deg: float = 46.8

    @classmethod
    def of(cls, x: float, y: float, yaw: float, camera: ImageCamera) -> Camera:
        """A camera described by ``camera`` (its image's size and field, its height and
        pitch: a sensing model's :class:`~pomdp.sensing.CameraModel` or a calibration's
        camera section) at ``(x, y)`` facing ``yaw``; the vertical field follows from the
        image's aspect (a pinhole)."""
        half = math.radians(camera.horizontal_fov_deg) / 2
        vfov = math.degrees(2 * math.atan(math.tan(half) * camera.height_px / camera.width_px))
        return cls(x, y, yaw, camera.height_m, camera.pitch_deg, camera.horizontal_fov_deg, vfov)

    @classmethod
    def facing_cell(
        cls, plan: FloorPlan, viewpoint: Cell, look_at: Cell, camera: ImageCamera
    ) -> Camera:
        """:meth:`of` on ``viewpoint``'s centre, facing ``look_at``'s (the grid's view)."""
        (vx, vy), (lx, ly) = plan.cell_center_xy(viewpoint), plan.cell_center_xy(look_at)
        return cls.of(vx, vy, math.atan2(ly - vy, lx - vx), camera)


def face_points(cam: Camera, box: Box, n_u: int = 7, n_v: int = 5) -> FloatArray:
    """``n_u x n_v`` points across the box's silhouette as the camera sees it: a vertical
    rectangle through the box's centre, square to the sight line, as wide as the box's extent
    across it and as tall as the box (slightly inset from its edges)."""
    dx, dy = box.x - cam.x, box.y - cam.y
    d = math.hypot(dx, dy) or 1e-9
    ux, uy = -dy / d, dx / d  # across the sight line
    width = abs(ux) * 2 * box.half_x + abs(uy) * 2 * box.half_y
    s = (np.arange(n_u) + 0.5) / n_u - 0.5
    z = (np.arange(n_v) + 0.5) / n_v * box.height
    ss, zz = np.meshgrid(s * width, z)
    return np.column_stack([box.x + ss.ravel() * ux, box.y + ss.ravel() * uy, zz.ravel()]).astype(
        np.float64
    )


def in_field_of_view(cam: Camera, points: FloatArray) -> npt.NDArray[np.bool_]:
    """Whether each ``(x, y, z)`` point projects inside the image."""
    dx, dy = points[:, 0] - cam.x, points[:, 1] - cam.y
    fwd = dx * math.cos(cam.yaw) + dy * math.sin(cam.yaw)
    side = -dx * math.sin(cam.yaw) + dy * math.cos(cam.yaw)
    up = points[:, 2] - cam.height_m
    azim = np.degrees(np.arctan2(side, fwd))
    elev = np.degrees(np.arctan2(up, np.hypot(fwd, side))) + cam.pitch_deg
    return (
        (fwd > 0)
        & (np.abs(azim) <= cam.horizontal_fov_deg / 2)
        & (np.abs(elev) <= cam.vertical_fov_deg / 2)
    )


def blocked(cam: Camera, points: FloatArray, boxes: list[Box]) -> npt.NDArray[np.bool_]:
    """Whether each point's sight line from the camera passes through one of ``boxes`` before
    reaching it (the slab test on segment parameters in (0, 1))."""
    return np.asarray(_hits(cam, points, boxes).any(axis=1))


def _hits(cam: Camera, points: FloatArray, boxes: Sequence[Box]) -> npt.NDArray[np.bool_]:
    """``(n points, m boxes)``: whether each point's sight line passes through each box."""
    if not boxes:
        return np.zeros((len(points), 0), dtype=bool)
    eye = np.array([cam.x, cam.y, cam.height_m])
    ray = points - eye  # (n, 3)
    lo = np.array([[b.x - b.half_x, b.y - b.half_y, 0.0] for b in boxes])  # (m, 3)
    hi = np.array([[b.x + b.half_x, b.y + b.half_y, b.height] for b in boxes])
    with np.errstate(divide="ignore", invalid="ignore"):
        inv = 1.0 / ray[:, None, :]  # (n, 1, 3)
        t1 = (lo[None, :, :] - eye) * inv
        t2 = (hi[None, :, :] - eye) * inv
    # a zero component of the ray: inside the slab means no constraint, outside means a miss
    zero = ray[:, None, :] == 0.0
    inside = (eye >= lo[None, :, :]) & (eye <= hi[None, :, :])
    t_near = np.where(zero, np.where(inside, -np.inf, np.inf), np.minimum(t1, t2))
    t_far = np.where(zero, np.where(inside, np.inf, -np.inf), np.maximum(t1, t2))
    enter = t_near.max(axis=2)
    leave = t_far.min(axis=2)
    return np.asarray((enter <= leave) & (leave > 1e-6) & (enter < 1.0 - 1e-6))


def visible_fraction(cam: Camera, target: Box, others: list[Box]) -> float:
    """The share of ``target``'s silhouette points the camera sees: inside the image and not
    behind another box."""
    pts = face_points(cam, target)
    ok = in_field_of_view(cam, pts)
    if ok.any():
        ok[ok] = ~blocked(cam, pts[ok], others)
    return float(ok.mean())


DEFAULT_BOX_M = (0.22, 0.22, 0.3)  # a class without a model's extents: the largest footprint


def object_boxes(
    objects: Sequence[PlacedObject],
    plan: FloorPlan,
    extents: Callable[[str, int], tuple[float, float, float] | None],
) -> dict[str, Box]:
    """Each object's box where PyBullet stands it: its cell quadrant, the extents of its
    model variant (``extents(cls, variant)``, :data:`DEFAULT_BOX_M` when None), turned by its
    yaw (:func:`robot.world.model_variant`, :func:`robot.world.object_yaw`)."""
    out = {}
    for o in objects:
        ex, ey, ez = extents(o.cls, model_variant(o.name)) or DEFAULT_BOX_M
        if round(object_yaw(o.name) / (math.pi / 2)) % 2:
            ex, ey = ey, ex
        x, y = plan.cell_center_xy(o.cell)
        dx, dy = o.offset_xy(plan.cell_size_m)
        out[o.name] = Box(x + dx, y + dy, ex / 2, ey / 2, ez)
    return out


def target_fraction(cam: Camera, boxes: Mapping[str, Box], target: str) -> float | None:
    """:func:`visible_fraction` of ``target`` among ``boxes`` (None if it has no box)."""
    if target not in boxes:
        return None
    return visible_fraction(cam, boxes[target], [b for n, b in boxes.items() if n != target])


def occluders(cam: Camera, boxes: Mapping[str, Box], target: str) -> list[str]:
    """The names of the boxes that hide at least one of ``target``'s silhouette points inside
    the image from the camera (sorted; none for a target without a box)."""
    if target not in boxes:
        return []
    pts = face_points(cam, boxes[target])
    pts = pts[in_field_of_view(cam, pts)]
    names = [n for n in boxes if n != target]
    hit = np.asarray(_hits(cam, pts, [boxes[n] for n in names]).any(axis=0))
    return sorted(n for n, h in zip(names, hit) if h)


def label_obliqueness(cam: Camera, box: Box) -> float:
    """Degrees in [0, 45] between the sight line from the camera to ``box``'s centre and the
    normal of the box's nearest face (its faces are axis-aligned): 0 square to a face, 45
    onto a corner."""
    a = math.degrees(math.atan2(box.y - cam.y, box.x - cam.x)) % 90.0
    return min(a, 90.0 - a)


def facing_side(eye: tuple[float, float], at: tuple[float, float], yaw: float) -> int:
    """Which of an object's four sides faces a camera at ``eye``: the object stands at ``at``
    turned ``yaw`` (rad); 0 is the side its own +x axis points out of, then 1, 2, 3
    counter-clockwise. The models are not alike all round (a laptop's screen seen from
    behind is a slab, from the side an edge), so what a view shows of one depends on it."""
    a = math.degrees(math.atan2(eye[1] - at[1], eye[0] - at[0]) - yaw)
    return int(((a + 45.0) % 360.0) // 90.0)


@dataclass(frozen=True)
class TargetView:
    """What a view shows of the target: the share of its silhouette seen
    (:func:`visible_fraction`) and the obliqueness of its label (:func:`label_obliqueness`)."""

    share: float
    oblique_deg: float


def target_view(cam: Camera, boxes: Mapping[str, Box], target: str) -> TargetView | None:
    """:class:`TargetView` of ``target`` among ``boxes`` (None if it has no box)."""
    share = target_fraction(cam, boxes, target)
    if share is None:
        return None
    return TargetView(share, label_obliqueness(cam, boxes[target]))


__all__ = [
    "DEFAULT_BOX_M",
    "Box",
    "Camera",
    "ImageCamera",
    "TargetView",
    "blocked",
    "face_points",
    "facing_side",
    "in_field_of_view",
    "label_obliqueness",
    "object_boxes",
    "occluders",
    "target_fraction",
    "target_view",
    "visible_fraction",
]
