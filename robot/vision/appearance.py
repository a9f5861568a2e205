"""Per-class appearance models, fitted from labelled views of the class's object models.

A view is an RGB render, the object's mask (from segmentation) and the metric depth. The model
keeps what each operator matches against:

- ``hist``: a hue-saturation histogram of the object's saturated pixels (colour operator,
  back-projected), blurred by one bin and scaled to a peak of 255;
- ``shape_features``: one row per view of silhouette features (log Hu moment 1, log aspect
  ratio, extent, solidity) of the object's foreground pixels (shape operator, nearest neighbour);
- ``templates``: the object's BGR crop, the mask of its saturated (body-colour) pixels and its
  median depth per view (the class-level features fallback, rescaled to the observed depth and
  matched by normalised cross-correlation). Only pixels of the body colour count: the black
  cells of an instance label and the trim are left out, since labels differ between instances
  and a class model must not learn one.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import cast

import cv2
import numpy as np
import numpy.typing as npt

HIST_BINS = (36, 16)  # hue (OpenCV 0..180), saturation (0..256)
HIST_RANGES = [0, 180, 0, 256]
# The thresholds every colour test shares (the operators, the instance matcher and the scene's
# recogniser), for the 480x360 camera image: a pixel is of a class's colour when its histogram
# back-projects to at least BACKPROJECTION_MIN, and a blob counts from MIN_BLOB_PX pixels.
BACKPROJECTION_MIN = 40
MIN_BLOB_PX = 68


@dataclass(frozen=True)
class ForegroundConfig:
    """What counts as object-like: saturated colour or dark trim (walls and floor are neither)."""

    sat_min: int = 90
    val_min: int = 35
    dark_val_max: int = 75


@dataclass(frozen=True)
class View:
    rgb: npt.NDArray[np.uint8]
    mask: npt.NDArray[np.bool_]
    depth_m: npt.NDArray[np.float32]


@dataclass(frozen=True)
class Template:
    bgr: npt.NDArray[np.uint8]
    mask: npt.NDArray[np.uint8]
    depth_m: float


@dataclass(frozen=True)
class AppearanceModel:
    cls: str
    hist: npt.NDArray[np.float32]
    shape_features: npt.NDArray[np.float64]
    templates: tuple[Template, ...]


def to_hsv(rgb: npt.NDArray[np.uint8]) -> npt.NDArray[np.uint8]:
    # cv2's stubs type every result as MatLike, whatever its dtype; HSV of uint8 RGB is uint8
    return cast(npt.NDArray[np.uint8], cv2.cvtColor(np.ascontiguousarray(rgb), cv2.COLOR_RGB2HSV))


def saturated_mask(hsv: npt.NDArray[np.uint8], cfg: ForegroundConfig) -> npt.NDArray[np.bool_]:
    return (hsv[..., 1] >= cfg.sat_min) & (hsv[..., 2] >= cfg.val_min)


def foreground_mask(hsv: npt.NDArray[np.uint8], cfg: ForegroundConfig) -> npt.NDArray[np.bool_]:
    """Object-like pixels: saturated colour, or dark (trim, screens, lenses)."""
    return saturated_mask(hsv, cfg) | (hsv[..., 2] <= cfg.dark_val_max)


def colour_hits(
    hsv: npt.NDArray[np.uint8],
    hist: npt.NDArray[np.float32],
    backprojection_min: int,
    fg: ForegroundConfig,
) -> npt.NDArray[np.uint8]:
    """Pixels of a class's colour: ``hist`` back-projected to at least ``backprojection_min``
    on saturated pixels, opened by a 3x3 kernel (one-pixel specks go)."""
    prob = cv2.calcBackProject([hsv], [0, 1], hist, HIST_RANGES, 1)
    hit = ((prob >= backprojection_min) & saturated_mask(hsv, fg)).astype(np.uint8)
    # cv2's stubs type every result as MatLike; an opening keeps its input's dtype (uint8)
    return cast(
        npt.NDArray[np.uint8], cv2.morphologyEx(hit, cv2.MORPH_OPEN, np.ones((3, 3), np.uint8))
    )


def silhouette_features(mask: npt.NDArray[np.uint8]) -> npt.NDArray[np.float64]:
    """Log Hu moment 1, log aspect ratio (height / width), extent and solidity of a blob.

    The higher Hu moments are left out: their logs swing wildly on near-symmetric blobs.
    """
    m = cv2.moments(mask, binaryImage=True)
    hu1 = float(cv2.HuMoments(m).ravel()[0])
    pts = cv2.findNonZero(mask)
    _, _, w, h = cv2.boundingRect(pts)
    area = float(m["m00"])
    hull = float(cv2.contourArea(cv2.convexHull(pts))) + 1.0
    return np.array([-np.log10(abs(hu1) + 1e-12), np.log(h / w), area / (h * w), area / hull])


def fit_appearance(
    cls: str, views: Sequence[View], fg: ForegroundConfig | None = None
) -> AppearanceModel:
    """Fit the colour, shape and template models of ``cls`` from its labelled views."""
    fg = fg or ForegroundConfig()
    hist = np.zeros(HIST_BINS, dtype=np.float32)
    feats, templates = [], []
    for view in views:
        hsv = to_hsv(view.rgb)
        sat = (view.mask & saturated_mask(hsv, fg)).astype(np.uint8)
        hist += cv2.calcHist([hsv], [0, 1], sat, list(HIST_BINS), HIST_RANGES)
        sil = (view.mask & foreground_mask(hsv, fg)).astype(np.uint8)
        if sil.sum() < 20:
            continue
        feats.append(silhouette_features(sil))
        ys, xs = np.nonzero(sil)
        r0, r1, c0, c1 = ys.min(), ys.max() + 1, xs.min(), xs.max() + 1
        # cv2's stubs type every result as MatLike; BGR of uint8 RGB is uint8
        bgr = cast(
            npt.NDArray[np.uint8],
            cv2.cvtColor(np.ascontiguousarray(view.rgb[r0:r1, c0:c1]), cv2.COLOR_RGB2BGR),
        )
        depth = float(np.median(view.depth_m[sil.astype(bool)]))
        body = (view.mask & saturated_mask(hsv, fg)).astype(np.uint8)[r0:r1, c0:c1]
        templates.append(Template(bgr, body * 255, depth))
    if not templates:
        raise ValueError(f"no usable view of class {cls!r}")
    # cv2's stubs type every result as MatLike; a blur keeps its input's dtype (float32)
    hist = cast(npt.NDArray[np.float32], cv2.GaussianBlur(hist, (3, 3), 0))
    hist *= 255.0 / max(float(hist.max()), 1e-9)
    return AppearanceModel(cls, hist, np.array(feats), tuple(templates))
