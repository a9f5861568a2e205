"""Calibration (DESIGN 7, paper section 4): learn the sensing models from PyBullet renders.

Each sample puts one object of a random class, variant and yaw at a random distance ``d``
(metres, from the camera's foot point) and bearing ``θ`` (from the heading) in an empty studio,
renders, and runs the operators. An object is *in view* when its centre, 0.1 m up, projects
into the image (at any distance: samples reach beyond the camera's nominal range, so the fit
sees the fall-off); its *region* is the region it projects to.

- VS observation ``D`` of a sample: at least two of the three operators fire for the object's
  class on its region (the scene-level vote standing in for the SP-POMDP's terminal decision);
  out of view, any region voting counts. The VS model
  ``p(D|d,θ) = p_max·exp(-½((d−μ)/σ)²)·exp(-½(θ/σ_θ)²)`` is fitted to the in-view samples by
  maximum likelihood (Bernoulli, scipy L-BFGS-B); ``false_positive`` is the rate of ``D`` with
  the object out of view (outside the field of view, so no target in the image).
- SP operator rates: ``tpr`` = rate of firing on the object's region for its class; ``fpr`` =
  rate over negatives, pooled: the object's region asked about another class, and a region
  holding no object pixel asked about the object's class.
- ``cost_units``: a fixed per-operator cost model in VS time units (a look costs 1): colour
  histogram 0.05 < contour shape 0.10 < feature matching 0.20, the ordering of their cost on a
  real robot's full-resolution images. In the simulation all three take 0.2-0.3 ms a region
  (``benchmarks/bullet.py`` reports ``ops_ms``), far below any budget and too close and
  machine-dependent to set costs, so measured times are reported, not written here.

The same seed gives the same JSON file: renders are deterministic and no timing is written.
"""

from __future__ import annotations

import json
import math
import sys
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import numpy.typing as npt
from scipy.optimize import minimize

from asppomdp.errors import AspPomdpError
from robot.bullet.camera import CameraConfig, CameraImage, project_points
from robot.bullet.models import CLASS_STYLES, VARIANTS
from robot.bullet.studio import Studio, appearance_model
from robot.vision.operators import OPERATORS, RegionView, apply_operator
from robot.vision.regions import padded_box, region_boxes, region_of_pixels

OPERATOR_COST_UNITS = {"colour": 0.05, "shape": 0.10, "features": 0.20}
OBJECT_HEIGHT_M = 0.1
REGION_PAD_FRAC = 0.2


@dataclass(frozen=True)
class CalibrationConfig:
    samples: int = 1000
    min_distance_m: float = 0.6
    max_distance_m: float = 6.0
    max_bearing_deg: float = 45.0
    regions: tuple[int, int] = (3, 3)
    classes: tuple[str, ...] = tuple(CLASS_STYLES)
    votes_needed: int = 2


@dataclass(frozen=True)
class Sample:
    cls: str
    distance_m: float
    bearing_deg: float
    in_view: bool
    detected: bool
    operators: dict[str, bool]  # on the object's region, for its class (in view only)

    def to_json(self) -> dict[str, Any]:
        return {
            "cls": self.cls,
            "distance_m": round(self.distance_m, 4),
            "bearing_deg": round(self.bearing_deg, 3),
            "in_view": self.in_view,
            "detected": self.detected,
            "operators": self.operators,
        }


def vs_probability(
    params: npt.NDArray[np.float64], d: npt.NDArray[np.float64], theta_deg: npt.NDArray[np.float64]
) -> npt.NDArray[np.float64]:
    """The VS detection probability for ``params = (p_max, mu_m, sigma_m, sigma_bearing_deg)``."""
    p_max, mu, sigma, sigma_b = params
    return (
        p_max * np.exp(-0.5 * ((d - mu) / sigma) ** 2) * np.exp(-0.5 * (theta_deg / sigma_b) ** 2)
    )


def fit_vs_model(
    d: npt.NDArray[np.float64], theta_deg: npt.NDArray[np.float64], detected: npt.NDArray[np.bool_]
) -> dict[str, float]:
    """Maximum-likelihood fit of the VS model to in-view samples."""
    y = detected.astype(np.float64)

    def nll(params: npt.NDArray[np.float64]) -> float:
        p = np.clip(vs_probability(params, d, theta_deg), 1e-4, 1 - 1e-4)
        return float(-(y * np.log(p) + (1 - y) * np.log1p(-p)).sum())

    x0 = np.array([0.9, 1.5, 1.5, 25.0])
    bounds = [(0.01, 1.0), (0.0, 8.0), (0.2, 10.0), (2.0, 120.0)]
    res = minimize(nll, x0, method="L-BFGS-B", bounds=bounds)
    p_max, mu, sigma, sigma_b = (float(v) for v in res.x)
    return {
        "p_max": round(p_max, 4),
        "mu_m": round(mu, 4),
        "sigma_m": round(sigma, 4),
        "sigma_bearing_deg": round(sigma_b, 3),
        "neg_log_likelihood": round(float(res.fun), 3),
    }


def _view(img: CameraImage, box: npt.NDArray[np.int64]) -> RegionView:
    h, w = img.rgb.shape[:2]
    r0, r1, c0, c1 = padded_box(box, h, w, REGION_PAD_FRAC)
    return RegionView.of(img.rgb[r0:r1, c0:c1], img.depth_m[r0:r1, c0:c1])


def _touches(mask: npt.NDArray[np.bool_], box: npt.NDArray[np.int64]) -> bool:
    r0, r1, c0, c1 = padded_box(box, mask.shape[0], mask.shape[1], REGION_PAD_FRAC)
    return bool(mask[r0:r1, c0:c1].any())


def _fires(view: RegionView, cls: str) -> dict[str, bool]:
    model = appearance_model(cls)
    return {op: apply_operator(op, view, model).detected for op in OPERATORS}


def run_calibration(
    rng: np.random.Generator,
    config: CalibrationConfig | None = None,
    camera: CameraConfig | None = None,
    progress: Callable[[int, int], None] | None = None,
) -> tuple[list[Sample], dict[str, dict[str, list[bool]]]]:
    """Take ``config.samples`` samples; return them and each operator's positive/negative hits."""
    cfg = config or CalibrationConfig()
    cam = camera or CameraConfig()
    studio = Studio(cam)
    boxes = region_boxes(cam.height_px, cam.width_px, cfg.regions)
    hits: dict[str, dict[str, list[bool]]] = {op: {"pos": [], "neg": []} for op in OPERATORS}
    samples = []
    try:
        for i in range(cfg.samples):
            cls = cfg.classes[int(rng.integers(len(cfg.classes)))]
            variant = int(rng.integers(VARIANTS))
            d = float(rng.uniform(cfg.min_distance_m, cfg.max_distance_m))
            theta = float(rng.uniform(-cfg.max_bearing_deg, cfg.max_bearing_deg))
            yaw = float(rng.uniform(0, 2 * math.pi))
            other = cfg.classes[int(rng.integers(len(cfg.classes)))]
            body = studio.place(cls, variant, d, math.radians(theta), yaw)
            img = studio.render()
            studio.remove(body)
            x, y = studio.xy_at(d, math.radians(theta))
            uv, depth = project_points(
                np.array([[x, y, OBJECT_HEIGHT_M]]), img.world_from_camera, cam
            )
            region = int(region_of_pixels(uv, cam.height_px, cam.width_px, cfg.regions)[0])
            in_view = region >= 0 and depth[0] > cam.near_m
            if in_view:
                ops = _fires(_view(img, boxes[region]), cls)
                detected = sum(ops.values()) >= cfg.votes_needed
                for op, fired in ops.items():
                    hits[op]["pos"].append(fired)
                if other != cls:
                    for op, fired in _fires(_view(img, boxes[region]), other).items():
                        hits[op]["neg"].append(fired)
                mask = img.body == body
                empty = [r for r, b in enumerate(boxes) if not _touches(mask, b)]
                if empty:
                    r = empty[int(rng.integers(len(empty)))]
                    for op, fired in _fires(_view(img, boxes[r]), cls).items():
                        hits[op]["neg"].append(fired)
            else:
                ops = {}
                detected = any(
                    sum(_fires(_view(img, b), cls).values()) >= cfg.votes_needed for b in boxes
                )
            samples.append(Sample(cls, d, theta, bool(in_view), bool(detected), ops))
            if progress is not None:
                progress(i + 1, cfg.samples)
    finally:
        studio.close()
    return samples, hits


def build_model_document(
    samples: list[Sample],
    hits: dict[str, dict[str, list[bool]]],
    seed: int,
    config: CalibrationConfig,
    camera: CameraConfig,
) -> dict[str, Any]:
    """The sensing-model JSON (schema of ``pomdp.sensing.load_sensing_model``)."""
    inv = [s for s in samples if s.in_view]
    out = [s for s in samples if not s.in_view]
    if len(inv) < 4:
        raise AspPomdpError(f"calibration: only {len(inv)} samples in view; take more samples")
    d = np.array([s.distance_m for s in inv])
    th = np.array([s.bearing_deg for s in inv])
    det = np.array([s.detected for s in inv])
    fit = fit_vs_model(d, th, det)
    # A small floor keeps the rate usable in Bayes updates when no false positive was seen.
    fp = (sum(s.detected for s in out) + 0.5) / (len(out) + 1.0)
    operators = {}
    for op in OPERATORS:
        pos, neg = hits[op]["pos"], hits[op]["neg"]
        operators[op] = {
            "tpr": round((sum(pos) + 0.5) / (len(pos) + 1.0), 4),
            "fpr": round((sum(neg) + 0.5) / (len(neg) + 1.0), 4),
            "cost_units": OPERATOR_COST_UNITS[op],
        }
    edges = np.linspace(config.min_distance_m, config.max_distance_m, 10)
    idx = np.digitize(d, edges) - 1
    binned = [
        {
            "distance_m": round(float((edges[k] + edges[k + 1]) / 2), 3),
            "n": int((idx == k).sum()),
            "rate": round(float(det[idx == k].mean()), 4) if (idx == k).any() else None,
        }
        for k in range(len(edges) - 1)
    ]
    return {
        "version": 1,
        "source": f"calibrate seed={seed} samples={len(samples)}",
        "camera": {
            "horizontal_fov_deg": camera.horizontal_fov_deg,
            "range_m": camera.range_m,
            "width_px": camera.width_px,
            "height_px": camera.height_px,
        },
        "vs": {
            "p_max": fit["p_max"],
            "mu_m": fit["mu_m"],
            "sigma_m": fit["sigma_m"],
            "sigma_bearing_deg": fit["sigma_bearing_deg"],
            "false_positive": round(fp, 4),
        },
        "sp": {"regions": list(config.regions), "operators": operators},
        "samples": [s.to_json() for s in samples],
        "fit": {
            "method": "Bernoulli maximum likelihood, scipy L-BFGS-B",
            "neg_log_likelihood": fit["neg_log_likelihood"],
            "in_view_samples": len(inv),
            "out_of_view_samples": len(out),
            "votes_needed": config.votes_needed,
            "detection_by_distance": binned,
            "operator_counts": {
                op: {"positives": len(hits[op]["pos"]), "negatives": len(hits[op]["neg"])}
                for op in OPERATORS
            },
            "cost_model": "fixed per operator, VS time units (relative run time, see module doc)",
        },
    }


def write_plot(doc: dict[str, Any], path: Path) -> None:
    """PNG of the detection rate against distance: binned samples and the fitted model."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    vs = doc["vs"]
    params = np.array([vs["p_max"], vs["mu_m"], vs["sigma_m"], vs["sigma_bearing_deg"]])
    rng_m = doc["camera"]["range_m"]
    xs = np.linspace(0.0, rng_m, 200)
    fig, ax = plt.subplots(figsize=(6, 4))
    for theta in (0.0, 15.0, 25.0):
        ax.plot(xs, vs_probability(params, xs, np.full_like(xs, theta)), label=f"fit, θ={theta:g}°")
    bins = [b for b in doc["fit"]["detection_by_distance"] if b["rate"] is not None]
    ax.plot([b["distance_m"] for b in bins], [b["rate"] for b in bins], "ko", label="samples")
    ax.axhline(vs["false_positive"], color="grey", ls=":", label="false positive")
    ax.set_xlabel("distance (m)")
    ax.set_ylabel("p(D)")
    ax.set_ylim(0, 1)
    ax.set_title(doc["source"])
    ax.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=100, metadata={"Software": None})
    plt.close(fig)


def calibrate(
    out: Path,
    seed: int = 0,
    samples: int | None = None,
    plot: bool = True,
    quiet: bool = False,
) -> dict[str, Any]:
    """Run calibration with ``seed`` and write the JSON model to ``out`` (and a PNG beside)."""
    cfg = CalibrationConfig() if samples is None else CalibrationConfig(samples=samples)
    cam = CameraConfig()
    step = max(1, cfg.samples // 20)

    def progress(i: int, n: int) -> None:
        if not quiet and (i % step == 0 or i == n):
            print(f"calibrate: {i}/{n} samples", file=sys.stderr, flush=True)

    taken, hits = run_calibration(np.random.default_rng(seed), cfg, cam, progress)
    doc = build_model_document(taken, hits, seed, cfg, cam)
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(json.dumps(doc, indent=1) + "\n", encoding="utf-8")
    if plot:
        write_plot(doc, out.with_suffix(".png"))
    return doc
