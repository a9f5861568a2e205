"""The SP-POMDP's visual operators: each looks at one image region for one class.

All work on whole arrays (OpenCV and numpy), never pixel by pixel. Each returns an
:class:`~robot.backend.OperatorResult`: ``detected`` and a ``score`` in [0, 1] (``detected`` is
``score >= 0.5`` for every operator, so the score reads the same way across them).

- ``colour``: back-project the class's hue-saturation histogram; the score grows with the area
  of the largest connected blob of matching pixels (``score = area / (2 * min_blob_px)``).
- ``shape``: the silhouettes of foreground blobs (saturated or dark pixels) against the
  class's silhouette features (Hu moment, aspect ratio, extent, solidity), nearest neighbour;
  ``score = exp(-distance / shape_scale)``.
- ``features`` is *instance-level* (:data:`OPERATOR_LEVELS`): given an
  :class:`~robot.vision.instances.InstanceModel` it matches that object's own label-bearing
  templates round the class-colour blobs (:func:`robot.vision.instances.match_instance`), and
  scores 0 on blobs under ``min_instance_px`` wide, too small to resolve a label. Given a class
  :class:`AppearanceModel` (no instance named) it falls back to the class's view templates,
  rescaled by the ratio of their depth to the blob's depth, matched around each blob by masked
  normalised squared difference (colour and layout);
  with similarity ``1 - sqdiff``, ``score = (sim - floor) / (2 * (threshold - floor))`` clipped.

These functions see one region's crop. A mission's PyBullet scene runs ``colour`` and the
instance-level ``features`` on the whole image instead, over the class-colour blobs that stand
in the region's map cells (:class:`robot.bullet.scene.BulletScene`), with the same scores.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import cast

import cv2
import numpy as np
import numpy.typing as npt

from robot.backend import OperatorResult
from robot.vision.appearance import (
    BACKPROJECTION_MIN,
    MIN_BLOB_PX,
    AppearanceModel,
    ForegroundConfig,
    colour_hits,
    foreground_mask,
    silhouette_features,
    to_hsv,
)
from robot.vision.instances import InstanceConfig, InstanceModel, match_instance

OPERATORS = ("colour", "shape", "features")
# What each operator tells apart: "class" operators fire on any object of the class (siblings
# too); "instance" operators fire on the named object only.
OPERATOR_LEVELS = {"colour": "class", "shape": "class", "features": "instance"}
NOTHING = OperatorResult(False, 0.0)
_KERNEL = np.ones((3, 3), np.uint8)


@dataclass(frozen=True)
class OperatorConfig:
    """Thresholds shared by the operators (pixel counts are for the 480x360 camera image)."""

    foreground: ForegroundConfig = field(default_factory=ForegroundConfig)
    backprojection_min: int = BACKPROJECTION_MIN
    min_blob_px: int = MIN_BLOB_PX
    shape_scale: float = 0.35
    shape_feature_weights: tuple[float, ...] = (2.0, 1.5, 2.0, 2.0)
    similarity_floor: float = 0.6
    similarity_threshold: float = 0.8
    max_blobs: int = 3
    instance: InstanceConfig = field(default_factory=InstanceConfig)


@dataclass(frozen=True)
class RegionView:
    """The pixels an operator sees: a region's RGB and depth, and its HSV (computed once)."""

    rgb: npt.NDArray[np.uint8]
    depth_m: npt.NDArray[np.float32]
    hsv: npt.NDArray[np.uint8]

    @classmethod
    def of(cls, rgb: npt.NDArray[np.uint8], depth_m: npt.NDArray[np.float32]) -> RegionView:
        return cls(rgb, depth_m, to_hsv(rgb))


def _components(
    mask: npt.NDArray[np.uint8], min_px: int, limit: int
) -> tuple[npt.NDArray[np.int32], list[tuple[int, int, int, int, int, int]]]:
    n, labels, stats, _ = cv2.connectedComponentsWithStats(mask, connectivity=8)
    # cv2's stubs type every result as MatLike; labels are int32 (CV_32S, the default ltype)
    label_image = cast(npt.NDArray[np.int32], labels)
    if n <= 1:
        return label_image, []
    areas = stats[1:, cv2.CC_STAT_AREA]
    order = np.argsort(-areas)[:limit]
    out = []
    for i in order:
        if areas[i] >= min_px:
            x, y, w, h, area = (int(v) for v in stats[1 + i, :5])
            out.append((x, y, w, h, area, 1 + int(i)))
    return label_image, out


def _foreground(view: RegionView, cfg: OperatorConfig) -> npt.NDArray[np.uint8]:
    fg = foreground_mask(view.hsv, cfg.foreground).astype(np.uint8)
    # cv2's stubs type every result as MatLike; an opening keeps its input's dtype (uint8)
    return cast(npt.NDArray[np.uint8], cv2.morphologyEx(fg, cv2.MORPH_OPEN, _KERNEL))


def detect_colour(view: RegionView, model: AppearanceModel, cfg: OperatorConfig) -> OperatorResult:
    """Colour: histogram back-projection, largest matching blob."""
    hit = colour_hits(view.hsv, model.hist, cfg.backprojection_min, cfg.foreground)
    _, blobs = _components(hit, 1, 1)
    if not blobs:
        return NOTHING
    return colour_result(blobs[0][4], cfg)


def colour_result(area_px: int, cfg: OperatorConfig) -> OperatorResult:
    """Colour's answer for its largest matching blob: ``score = area / (2 * min_blob_px)``."""
    score = min(1.0, area_px / (2.0 * cfg.min_blob_px))
    return OperatorResult(score >= 0.5, score)


def detect_shape(view: RegionView, model: AppearanceModel, cfg: OperatorConfig) -> OperatorResult:
    """Shape: silhouette features of the foreground blobs, nearest class view."""
    labels, blobs = _components(_foreground(view, cfg), cfg.min_blob_px, cfg.max_blobs)
    if not blobs:
        return NOTHING
    w = np.asarray(cfg.shape_feature_weights)
    best = math.inf
    for x, y, bw, bh, _, label in blobs:
        sil = (labels[y : y + bh, x : x + bw] == label).astype(np.uint8)
        f = silhouette_features(sil)
        d = np.abs(model.shape_features - f) @ w
        best = min(best, float(d.min()))
    score = math.exp(-best / cfg.shape_scale) if math.isfinite(best) else 0.0
    return OperatorResult(score >= 0.5, score)


def detect_features(
    view: RegionView, model: AppearanceModel, cfg: OperatorConfig
) -> OperatorResult:
    """Features: depth-scaled template matching (masked, normalised) around each blob."""
    labels, blobs = _components(_foreground(view, cfg), cfg.min_blob_px, cfg.max_blobs)
    if not blobs:
        return NOTHING
    bgr = cv2.cvtColor(np.ascontiguousarray(view.rgb), cv2.COLOR_RGB2BGR)
    h_img, w_img = labels.shape
    best = -1.0
    for x, y, bw, bh, _, label in blobs:
        depth = float(
            np.median(view.depth_m[y : y + bh, x : x + bw][labels[y : y + bh, x : x + bw] == label])
        )
        for t in model.templates:
            k = t.depth_m / max(depth, 0.05)
            th, tw = round(t.bgr.shape[0] * k), round(t.bgr.shape[1] * k)
            if th < 6 or tw < 6 or th > h_img or tw > w_img:
                continue
            # Search a window around the blob, wide enough to slide the template over it.
            mr, mc = max(4, th // 3), max(4, tw // 3)
            r0, c0 = max(0, y - mr), max(0, x - mc)
            r1, c1 = min(h_img, max(y + bh + mr, r0 + th)), min(w_img, max(x + bw + mc, c0 + tw))
            win = bgr[r0:r1, c0:c1]
            if win.shape[0] < th or win.shape[1] < tw:
                continue
            tmpl = cv2.resize(t.bgr, (tw, th), interpolation=cv2.INTER_AREA)
            tmask = cv2.resize(t.mask, (tw, th), interpolation=cv2.INTER_NEAREST)
            res = cv2.matchTemplate(win, tmpl, cv2.TM_SQDIFF_NORMED, mask=tmask)
            res = np.nan_to_num(res, nan=1.0, posinf=1.0, neginf=1.0)
            best = max(best, 1.0 - float(res.min()))
    span = 2.0 * (cfg.similarity_threshold - cfg.similarity_floor)
    score = float(np.clip((best - cfg.similarity_floor) / span, 0.0, 1.0))
    return OperatorResult(score >= 0.5, score)


DETECTORS: dict[str, Callable[[RegionView, AppearanceModel, OperatorConfig], OperatorResult]] = {
    "colour": detect_colour,
    "shape": detect_shape,
    "features": detect_features,
}


def detect_instance(view: RegionView, model: InstanceModel, cfg: OperatorConfig) -> OperatorResult:
    """Features, instance-level: the named object's label templates round class blobs."""
    score = match_instance(view.rgb, view.depth_m, model, cfg.instance, hsv=view.hsv)
    return OperatorResult(score >= 0.5, score)


def apply_operator(
    operator: str,
    view: RegionView,
    model: AppearanceModel,
    cfg: OperatorConfig | None = None,
    instance: InstanceModel | None = None,
) -> OperatorResult:
    """Run ``operator`` (one of :data:`OPERATORS`) for ``model``'s class on ``view``; an
    instance-level operator uses ``instance`` when given (else the class-level fallback)."""
    try:
        detect = DETECTORS[operator]
    except KeyError:
        raise ValueError(f"unknown operator {operator!r}; expected one of {OPERATORS}") from None
    cfg = cfg or OperatorConfig()
    if instance is not None and OPERATOR_LEVELS[operator] == "instance":
        return detect_instance(view, instance, cfg)
    return detect(view, model, cfg)
