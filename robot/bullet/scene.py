"""One camera view as the SP-POMDP sees it: regions, cell projection, operators, seen objects.

``region_of_cells`` projects cell centres, raised to ``object_height_m``, through the camera;
a cell counts as seen when it projects inside the image, lies within ``range_m`` and the
rendered depth at its pixel is not much nearer than the cell (a wall in between hides it).
Operators run on the rendered RGB and depth only, and answer for the map cells of their
region: ``colour`` and the instance-level ``features`` take the class-colour blobs of the whole
image that stand in the region's cells (a blob's centroid back-projected at its median depth,
and the region that cell projects into, as missions and calibration labels map cells to
regions), so an object near the camera, larger than a region, counts whole, and one off its
cell's centre answers for its cell's region, not for the next one its pixels spill into.
``features`` matches the instance model of ``target_name`` (when one is named) on the whole
image round each such blob; ``colour`` scores the largest. ``shape`` sees the region's padded
box.
Operators and the recogniser are depth-gated: pixels whose point lies beyond the camera's
``range_m`` (measured as ``region_of_cells`` measures cells, plus ``range_slack_cells``) are
blanked to a wall grey first, so an object the sensing model counts out of view cannot fire an
operator for a region whose cells are nearer.

``recognise`` names objects from the image, never the segmentation mask (ground truth, for
calibration labels only): the saturated pixels' blobs (black label rows bridged, at most
``max_recognise_blobs``, each of at least ``min_seen_px`` pixels); each blob's class is the
candidate class whose hue-saturation histogram it best intersects (at least
``min_class_overlap``); its instance is the best-matching candidate of that class by the
instance matcher, if its similarity reaches ``recognise_threshold`` and beats the runner-up by
``recognise_margin``. Its cell is the blob's pixel centroid back-projected at
its median depth. ``seen_objects`` reports the recognised non-targets with
``confidence(distance_m)``: missions pass the calibrated recogniser's precision at that
distance (``bt.runner.make_backend``); :func:`default_confidence` serves a scene built without
a sensing model (a fixed fall-off beyond 2 m).
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import cast

import cv2
import numpy as np
import numpy.typing as npt

from asppomdp.grid import Cell
from robot.backend import OperatorResult, SeenObject
from robot.bullet.camera import CameraConfig, CameraImage, project_points
from robot.floorplan import FloorPlan
from robot.vision.appearance import (
    HIST_BINS,
    HIST_RANGES,
    MIN_BLOB_PX,
    AppearanceModel,
    colour_hits,
    saturated_mask,
    to_hsv,
)
from robot.vision.instances import (
    Blob,
    InstanceModel,
    blobs_of,
    match_blob,
    match_blobs,
    similarity_score,
)
from robot.vision.operators import (
    OPERATOR_LEVELS,
    OperatorConfig,
    RegionView,
    apply_operator,
    colour_result,
)
from robot.vision.regions import padded_box, region_boxes, region_of_pixels

_KERNEL = np.ones((3, 3), np.uint8)


#: What a pixel beyond the camera's range is set to: unsaturated and not dark, so neither a
#: class's colour nor object-like (the walls' and floor's kind of grey).
BLANK_GREY = 150


def _camera_frame(
    u: npt.ArrayLike, v: npt.ArrayLike, depth: npt.ArrayLike, cam: CameraConfig
) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64], npt.NDArray[np.float64]]:
    """Pixel ``(u, v)`` at ``depth`` along the optical axis, back-projected: (forward, left,
    up) in the camera's frame, metres."""
    f = cam.focal_px
    d = np.asarray(depth, dtype=np.float64)
    left = (cam.width_px / 2 - np.asarray(u)) * d / f
    up = (cam.height_px / 2 - np.asarray(v)) * d / f
    return d, left, up


def beyond_range(image: CameraImage, slack_m: float = 0.0) -> npt.NDArray[np.bool_]:
    """Pixels whose rendered point lies farther than ``range_m + slack_m`` from the camera,
    measured on the floor plane as :meth:`BulletScene.region_of_cells` measures cells."""
    cam = image.config
    h, w = image.depth_m.shape
    v, u = np.arange(h)[:, None], np.arange(w)[None, :]
    depth, left, up = _camera_frame(u, v, image.depth_m, cam)
    rot = image.world_from_camera.rotation
    dx = rot[0, 0] * depth + rot[0, 1] * left + rot[0, 2] * up
    dy = rot[1, 0] * depth + rot[1, 1] * left + rot[1, 2] * up
    return np.hypot(dx, dy) > cam.range_m + slack_m


def default_confidence(distance_m: float) -> float:
    """Recogniser confidence without a calibrated model: 0.9 up to 2 m, then
    ``0.9 exp(-(d - 2) / 2)``."""
    return 0.9 * math.exp(-max(0.0, distance_m - 2.0) / 2.0)


@dataclass(frozen=True)
class Recognised:
    """One blob the recogniser named: the object, its cell, its distance and match score."""

    name: str
    cls: str
    cell: Cell
    distance_m: float
    score: float


@dataclass(frozen=True)
class SceneConfig:
    regions_shape: tuple[int, int] = (3, 3)
    object_height_m: float = 0.1
    region_pad_frac: float = 0.2
    occlusion_slack_cells: float = 0.75
    min_seen_px: int = MIN_BLOB_PX
    max_recognise_blobs: int = 6
    min_class_overlap: float = 0.15
    range_slack_cells: float = 0.5


@dataclass
class BulletScene:
    image: CameraImage
    floorplan: FloorPlan
    candidates: Sequence[tuple[str, str]]  # (name, cls) of the objects the KB knows
    hidden_names: frozenset[str]
    models: Callable[[str], AppearanceModel]
    config: SceneConfig = field(default_factory=SceneConfig)
    operator_config: OperatorConfig = field(default_factory=OperatorConfig)
    instance_models: Callable[[str, str], InstanceModel] | None = None
    confidence: Callable[[float], float] = default_confidence

    def __post_init__(self) -> None:
        h, w = self.image.rgb.shape[:2]
        self._boxes = region_boxes(h, w, self.config.regions_shape)
        self._views: dict[int, RegionView] = {}
        self._hsv: npt.NDArray[np.uint8] | None = None
        self._value: npt.NDArray[np.uint8] | None = None
        # class -> its colour blobs on the whole image, with the region each stands in
        self._class_blobs: dict[str, list[tuple[Blob, int]]] = {}

    @functools.cached_property
    def _rgb(self) -> npt.NDArray[np.uint8]:
        """What the operators and the recogniser see: pixels beyond the camera's range blanked
        (computed when one first looks: a scene may be decided without any operator)."""
        far = beyond_range(self.image, self.config.range_slack_cells * self.floorplan.cell_size_m)
        return np.where(far[..., None], np.uint8(BLANK_GREY), self.image.rgb)

    @property
    def regions_shape(self) -> tuple[int, int]:
        return self.config.regions_shape

    def region_box(self, region: int) -> tuple[int, int, int, int]:
        """The padded pixel box ``(row0, row1, col0, col1)`` operators see for ``region``."""
        h, w = self.image.rgb.shape[:2]
        return padded_box(self._boxes[region], h, w, self.config.region_pad_frac)

    def region_of_cells(self, cells: npt.NDArray[np.int64]) -> npt.NDArray[np.int64]:
        """Region index (row-major) of each ``(row, col)`` cell in the image, or -1 if unseen."""
        cells = np.atleast_2d(np.asarray(cells, dtype=np.int64))
        if cells.size == 0:
            return np.zeros(0, dtype=np.int64)
        xy = self.floorplan.cell_centers_xy(cells)
        pts = np.column_stack([xy, np.full(len(cells), self.config.object_height_m)])
        cam = self.image.config
        uv, depth = project_points(pts, self.image.world_from_camera, cam)
        h, w = self.image.rgb.shape[:2]
        region = region_of_pixels(uv, h, w, self.config.regions_shape)
        eye = self.image.world_from_camera.position
        in_range = np.linalg.norm(pts[:, :2] - eye[:2], axis=1) <= cam.range_m
        ok = (region >= 0) & (depth > cam.near_m) & in_range
        ui = np.clip(np.nan_to_num(uv[:, 0]).astype(np.int64), 0, w - 1)
        vi = np.clip(np.nan_to_num(uv[:, 1]).astype(np.int64), 0, h - 1)
        rendered = self.image.depth_m[vi, ui]
        visible = rendered >= depth - self.config.occlusion_slack_cells * self.floorplan.cell_size_m
        return np.where(ok & visible, region, -1)

    def _view(self, region: int) -> RegionView:
        if region not in self._views:
            r0, r1, c0, c1 = self.region_box(region)
            self._views[region] = RegionView.of(
                self._rgb[r0:r1, c0:c1], self.image.depth_m[r0:r1, c0:c1]
            )
        return self._views[region]

    def apply(
        self, operator: str, region: int, target_class: str, target_name: str | None = None
    ) -> OperatorResult:
        """Run ``operator`` for ``target_class`` on image region ``region``; an instance-level
        operator looks for ``target_name``'s own appearance (class-level when ``None``)."""
        n = self._boxes.shape[0]
        if not 0 <= region < n:
            raise ValueError(f"region {region} outside 0..{n - 1}")
        if (
            target_name is not None
            and self.instance_models is not None
            and OPERATOR_LEVELS.get(operator) == "instance"
        ):
            return self._match_instance(region, self.instance_models(target_name, target_class))
        if operator == "colour":
            return self._colour(region, target_class)
        return apply_operator(
            operator, self._view(region), self.models(target_class), self.operator_config
        )

    def _match_instance(self, region: int, model: InstanceModel) -> OperatorResult:
        """The instance operator on ``region``: the class-colour blobs of the whole image that
        stand in the region's cells, each matched on the whole image, so an object near the
        camera, larger than a region or cut by its edge, is matched whole. A blob stands where
        its centroid, back-projected at its median depth, falls on the map: in the region that
        cell projects into (:meth:`region_of_cells`, as missions and calibration labels map
        cells to regions), or in none."""
        mine = self._blobs_in(region, model.cls)
        score = match_blobs(self._whole_value(), mine, model, self.operator_config.instance)
        return OperatorResult(score >= 0.5, score)

    def _colour(self, region: int, cls: str) -> OperatorResult:
        """Colour on ``region``: the largest class-colour blob standing in the region's cells
        (as :meth:`_match_instance` places blobs), scored as the crop operator scores it."""
        mine = self._blobs_in(region, cls)
        if not mine:
            return OperatorResult(False, 0.0)
        return colour_result(max(b.area_px for b in mine), self.operator_config)

    def _blobs_in(self, region: int, cls: str) -> list[Blob]:
        """``cls``'s colour blobs on the whole image that stand in ``region``'s cells: pixels
        colour counts (:class:`OperatorConfig`'s back-projection and foreground), in blobs of at
        least its ``min_blob_px``, label rows bridged."""
        if cls not in self._class_blobs:
            ocfg = self.operator_config
            hit = colour_hits(
                self._whole_hsv(), self.models(cls).hist, ocfg.backprojection_min, ocfg.foreground
            )
            blobs = blobs_of(
                hit, self.image.depth_m, ocfg.min_blob_px, self.config.max_recognise_blobs
            )
            self._class_blobs[cls] = [(b, self._region_of_blob(b)) for b in blobs]
        return [b for b, r in self._class_blobs[cls] if r == region]

    def _region_of_blob(self, blob: Blob) -> int:
        cell = self._cell_of(*blob.centroid_uv, blob.depth_m)
        if cell is None:
            return -1
        return int(self.region_of_cells(np.array([cell]))[0])

    def _whole_hsv(self) -> npt.NDArray[np.uint8]:
        if self._hsv is None:
            self._hsv = to_hsv(self._rgb)
        return self._hsv

    def _whole_value(self) -> npt.NDArray[np.uint8]:
        """The HSV value channel, contiguous: the level the instance templates hold."""
        if self._value is None:
            self._value = np.ascontiguousarray(self._whole_hsv()[..., 2])
        return self._value

    def _cell_of(self, u: float, v: float, depth_m: float) -> Cell | None:
        """The map cell of pixel ``(u, v)`` at ``depth_m`` along the optical axis."""
        pt = np.array([_camera_frame(u, v, depth_m, self.image.config)], dtype=np.float64)
        x, y, _ = self.image.world_from_camera.apply(pt)[0]
        rows, cols = self.floorplan.shape
        s = self.floorplan.cell_size_m
        if not (0 <= x < cols * s and 0 <= y < rows * s):
            return None
        return self.floorplan.xy_to_cell(float(x), float(y))

    def recognise(self) -> list[Recognised]:
        """Every blob of the image named as one of ``candidates`` (RGB and depth only)."""
        if self.instance_models is None or not self.candidates:
            return []
        cfg = self.config
        hsv = self._whole_hsv()
        sat = saturated_mask(hsv, self.operator_config.foreground).astype(np.uint8)
        # cv2's stubs type every result as MatLike; an opening keeps its input's dtype (uint8)
        sat = cast(npt.NDArray[np.uint8], cv2.morphologyEx(sat, cv2.MORPH_OPEN, _KERNEL))
        blobs = blobs_of(sat, self.image.depth_m, cfg.min_seen_px, cfg.max_recognise_blobs)
        if not blobs:
            return []
        by_class: dict[str, list[str]] = {}
        for name, cls in self.candidates:
            by_class.setdefault(cls, []).append(name)
        hists = {}
        for cls in by_class:
            hist = self.models(cls).hist
            hists[cls] = hist / max(float(hist.sum()), 1e-9)
        value = self._whole_value()
        icfg = self.operator_config.instance
        out = []
        for blob in blobs:
            x, y, w, h = blob.box
            # cv2's stubs type every result as MatLike; calcHist's bins are float32
            bh = cast(
                npt.NDArray[np.float32],
                cv2.calcHist(
                    [hsv[y : y + h, x : x + w]],
                    [0, 1],
                    sat[y : y + h, x : x + w],
                    list(HIST_BINS),
                    HIST_RANGES,
                ),
            )
            bh /= max(float(bh.sum()), 1e-9)
            overlap = {c: float(np.minimum(bh, hc).sum()) for c, hc in hists.items()}
            cls = max(overlap, key=lambda c: overlap[c])
            if overlap[cls] < cfg.min_class_overlap:
                continue
            scores = {
                n: match_blob(value, blob, self.instance_models(n, cls), icfg)
                for n in by_class[cls]
            }
            ranked = sorted(scores, key=lambda n: -scores[n])
            name = ranked[0]
            score = similarity_score(scores[name], icfg, icfg.recognise_threshold)
            runner_up = scores[ranked[1]] if len(ranked) > 1 else -1.0
            cell = self._cell_of(*blob.centroid_uv, blob.depth_m)
            if score < 0.5 or scores[name] - runner_up < icfg.recognise_margin or cell is None:
                continue
            out.append(Recognised(name, cls, cell, blob.depth_m, score))
        return out

    def seen_objects(self) -> list[SeenObject]:
        """Recognised non-target objects, by name, with ``confidence(distance_m)``."""
        best: dict[str, Recognised] = {}
        for r in self.recognise():
            if r.name in self.hidden_names:
                continue
            if r.name not in best or r.score > best[r.name].score:
                best[r.name] = r
        return sorted(
            (
                SeenObject(r.name, r.cls, r.cell, float(self.confidence(r.distance_m)))
                for r in best.values()
            ),
            key=lambda o: o.name,
        )
