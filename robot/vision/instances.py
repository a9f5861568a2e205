"""Instance models: what one named object looks like, learned from its own studio views.

Siblings of a class share hue and silhouette; what tells them apart is the code pattern of
their labels (black and body-colour cells on the label tag every model carries on top). An
:class:`InstanceModel` keeps, per studio view (yaws x reference distances), the object's
brightness (HSV value) crop over the rows of its label tag, with the mask of its body-colour and
dark pixels there, and its median depth; plus the class's hue histogram, to find candidate blobs.

Matching (:func:`match_instance`): candidate blobs are the class-colour blobs of the image;
for each, the templates from the reference distance nearest the blob's depth, and from nearer
ones (another set of yaws), are rescaled to that depth and slid over a window round the blob
(masked ``TM_CCOEFF_NORMED`` on HSV value, which gives black cells the same contrast on every
hue, so body brightness cancels and the layout of the black label cells decides). A blob
narrower than ``min_instance_px`` pixels (the 0.15 m label tag face-on at 3.9 m for the camera's
416 px focal length, 480x360 at 60 degrees, 3 px a cell) is too small to resolve a label cell
and is not matched: the operator then scores 0 rather than guess.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field

import cv2
import numpy as np
import numpy.typing as npt

from robot.vision.appearance import (
    BACKPROJECTION_MIN,
    MIN_BLOB_PX,
    ForegroundConfig,
    View,
    colour_hits,
    foreground_mask,
    to_hsv,
)

_BRIDGE = np.ones((13, 7), np.uint8)  # joins a body split by a row of black label cells
# Black label cells render at value 0 whatever the light; dark grey trim stays above 25.
LABEL_BLACK_MAX = 15


@dataclass(frozen=True)
class InstanceConfig:
    """Matching thresholds (pixel counts for the 480x360 camera image)."""

    foreground: ForegroundConfig = field(default_factory=ForegroundConfig)
    backprojection_min: int = BACKPROJECTION_MIN
    min_blob_px: int = MIN_BLOB_PX
    min_instance_px: int = 16
    max_blobs: int = 3
    similarity_floor: float = 0.5
    similarity_threshold: float = 0.78
    # The recogniser picks the best of a class's candidates, so it can accept a lower
    # similarity than the operator, which answers "is it this one?" on its own.
    recognise_threshold: float = 0.55
    recognise_margin: float = 0.03


@dataclass(frozen=True)
class InstanceTemplate:
    grey: npt.NDArray[np.uint8]
    mask: npt.NDArray[np.uint8]
    depth_m: float


@dataclass(frozen=True)
class InstanceModel:
    name: str
    cls: str
    hist: npt.NDArray[np.float32]
    templates: tuple[InstanceTemplate, ...]
    distances_m: tuple[float, ...]


@dataclass(frozen=True)
class Blob:
    """A class-colour blob: bounding box ``(x, y, w, h)`` in its image, pixel count, depth and
    centroid ``(u, v)``."""

    box: tuple[int, int, int, int]
    area_px: int
    depth_m: float
    centroid_uv: tuple[float, float]


def _label_rows(m: npt.NDArray[np.bool_], hsv: npt.NDArray[np.uint8]) -> npt.NDArray[np.bool_]:
    """``m`` cut to the rows of the label tag: from half a tag face above its top black cell
    (the tag's top face) to a little below its bottom one. The body is the same on every
    sibling, so leaving it out of the template leaves only what tells them apart."""
    black = m & (hsv[..., 2] <= LABEL_BLACK_MAX)
    if black.sum() < 4:
        return m
    ys = np.nonzero(black.any(axis=1))[0]
    b0, b1 = int(ys.min()), int(ys.max()) + 1
    keep = np.zeros_like(m)
    keep[max(0, b0 - (b1 - b0) // 2) : b1 + max(2, (b1 - b0) // 6)] = True
    return m & keep


def fit_instance(
    name: str,
    cls: str,
    hist: npt.NDArray[np.float32],
    views: Sequence[View],
    distances_m: Sequence[float],
    fg: ForegroundConfig | None = None,
) -> InstanceModel:
    """Fit ``name``'s templates from its labelled studio views (the mask is studio ground
    truth, used for fitting only)."""
    fg = fg or ForegroundConfig()
    templates = []
    for view in views:
        hsv = to_hsv(view.rgb)
        m = _label_rows(view.mask & foreground_mask(hsv, fg), hsv)
        if m.sum() < 20:
            continue
        ys, xs = np.nonzero(m)
        r0, r1, c0, c1 = ys.min(), ys.max() + 1, xs.min(), xs.max() + 1
        grey = np.ascontiguousarray(hsv[r0:r1, c0:c1, 2])
        depth = float(np.median(view.depth_m[m]))
        templates.append(InstanceTemplate(grey, m[r0:r1, c0:c1].astype(np.uint8) * 255, depth))
    if not templates:
        raise ValueError(f"no usable view of object {name!r} ({cls})")
    return InstanceModel(name, cls, hist, tuple(templates), tuple(distances_m))


def class_blobs(
    hsv: npt.NDArray[np.uint8],
    depth_m: npt.NDArray[np.float32],
    hist: npt.NDArray[np.float32],
    cfg: InstanceConfig,
    limit: int | None = None,
) -> list[Blob]:
    """The largest blobs of pixels matching ``hist`` (back-projection), biggest first, at most
    ``limit`` (default ``cfg.max_blobs``)."""
    hit = colour_hits(hsv, hist, cfg.backprojection_min, cfg.foreground)
    return blobs_of(hit, depth_m, cfg.min_blob_px, cfg.max_blobs if limit is None else limit)


def blobs_of(
    hit: npt.NDArray[np.uint8], depth_m: npt.NDArray[np.float32], min_px: int, limit: int
) -> list[Blob]:
    """Blobs of ``hit`` after bridging label rows, biggest first, at most ``limit``."""
    joined = cv2.dilate(hit, _BRIDGE)
    n, labels, stats, _ = cv2.connectedComponentsWithStats(joined, connectivity=8)
    if n <= 1:
        return []
    own = hit.astype(bool)
    areas = np.bincount(labels[own], minlength=n)
    out = []
    for i in np.argsort(-areas[1:])[:limit] + 1:
        if areas[i] < min_px:
            break
        x, y, w, h = (int(v) for v in stats[i, :4])
        sub = (labels[y : y + h, x : x + w] == i) & own[y : y + h, x : x + w]
        d = float(np.median(depth_m[y : y + h, x : x + w][sub]))
        ys, xs = np.nonzero(sub)
        # The box of the blob's own pixels, not of the bridged (dilated) component.
        box = (
            x + int(xs.min()),
            y + int(ys.min()),
            int(xs.max() - xs.min()) + 1,
            int(ys.max() - ys.min()) + 1,
        )
        out.append(Blob(box, int(areas[i]), d, (float(xs.mean() + x), float(ys.mean() + y))))
    return out


def match_blob(
    grey: npt.NDArray[np.uint8], blob: Blob, model: InstanceModel, cfg: InstanceConfig
) -> float:
    """Best masked correlation of ``model``'s templates round ``blob`` in ``grey``, the image's
    HSV value channel (the level the templates hold); -1 when too small."""
    x, y, bw, bh = blob.box
    if bw < cfg.min_instance_px:
        return -1.0
    h_img, w_img = grey.shape
    ref = min(model.distances_m, key=lambda d: abs(d - blob.depth_m))
    best = -1.0
    for t in model.templates:
        # The nearest reference distance, and nearer ones (shrunk, not blurred by enlarging):
        # their yaws sit half a step from the nearest one's.
        if abs(t.depth_m - ref) > 0.3 and not (blob.depth_m / 1.8 <= t.depth_m <= ref):
            continue
        k = t.depth_m / max(blob.depth_m, 0.05)
        th, tw = round(t.grey.shape[0] * k), round(t.grey.shape[1] * k)
        if th < 6 or tw < 6 or th > h_img or tw > w_img:
            continue
        # Slide the template over every placement that covers the blob: trim (stands, posts,
        # antennas) makes a template taller or wider than the class-colour blob.
        mr, mc = max(3, th // 4) + max(0, th - bh), max(3, tw // 4) + max(0, tw - bw)
        r0, c0 = max(0, y - mr), max(0, x - mc)
        r1, c1 = min(h_img, y + bh + mr), min(w_img, x + bw + mc)
        win = grey[r0:r1, c0:c1]
        if win.shape[0] < th or win.shape[1] < tw:
            continue
        tmpl = cv2.resize(t.grey, (tw, th), interpolation=cv2.INTER_AREA)
        tmask = cv2.resize(t.mask, (tw, th), interpolation=cv2.INTER_NEAREST)
        res = cv2.matchTemplate(win, tmpl, cv2.TM_CCOEFF_NORMED, mask=tmask)
        # a placement the mask leaves flat scores NaN or an infinity, which count as -1; a
        # finite maximum of at least -1 is the maximum they give (the common case, without
        # replacing them in a copy)
        top = float(res.max())
        if not (math.isfinite(top) and top >= -1.0):
            top = float(np.nan_to_num(res, nan=-1.0, posinf=-1.0, neginf=-1.0).max())
        best = max(best, top)
    return best


def similarity_score(sim: float, cfg: InstanceConfig, threshold: float | None = None) -> float:
    """``(sim - floor) / (2 (threshold - floor))`` clipped to [0, 1]: 0.5 at the threshold."""
    thr = cfg.similarity_threshold if threshold is None else threshold
    span = 2.0 * (thr - cfg.similarity_floor)
    return float(np.clip((sim - cfg.similarity_floor) / span, 0.0, 1.0))


def match_instance(
    rgb: npt.NDArray[np.uint8],
    depth_m: npt.NDArray[np.float32],
    model: InstanceModel,
    cfg: InstanceConfig | None = None,
    hsv: npt.NDArray[np.uint8] | None = None,
) -> float:
    """Score in [0, 1] that ``model``'s instance is in the image ``rgb`` (0 if no class blob
    is large enough to resolve its label)."""
    cfg = cfg or InstanceConfig()
    hsv = to_hsv(rgb) if hsv is None else hsv
    blobs = class_blobs(hsv, depth_m, model.hist, cfg)
    return match_blobs(np.ascontiguousarray(hsv[..., 2]), blobs, model, cfg)


def match_blobs(
    grey: npt.NDArray[np.uint8], blobs: Sequence[Blob], model: InstanceModel, cfg: InstanceConfig
) -> float:
    """Score in [0, 1] of the best of ``blobs`` as ``model``'s instance (0 with no blob)."""
    if not blobs:
        return 0.0
    return similarity_score(max(match_blob(grey, b, model, cfg) for b in blobs), cfg)
