"""Fit the sensing model (DESIGN 7) from calibration records of mission-like views.

The records come from :mod:`bt.calibration.rigs.views` (rendered by PyBullet, labelled from the
world's
truth): per view, every operator's output on every image region, the region's *state* for the
view's target (``target``, ``distractor``, ``other``, ``empty``) and the distance of what it
holds, the target's region, distance and bearing, and the recogniser's names against the objects
in view. This module is pure: plain records in, a sensing-model document out.

What is fitted, and how:

- **Operator rates** by region state, distance bin (``distance_edges_m``) and bin of absolute
  bearing from the camera axis (``bearing_edges_deg``: objects near the image's edge are cut by
  it): the rate of positive outputs, shrunk with ``SHRINK`` pseudo-counts toward the state's
  rate at that distance, itself shrunk toward the state's pooled rate (sparse bins borrow from
  their neighbours' evidence), and kept off 0 and 1 by half a count of the state's views.
  ``tpr`` / ``fpr`` summarise
  them (target regions / every other region, as calibration met them).
- **The VS detection model of the whole SP pipeline**: each view's recorded outputs are replayed
  through :class:`pomdp.sp_pomdp.SceneProcessor` with the fitted rates, exactly as a mission runs
  it (each (operator, region) once; no re-rendering is needed since one image gives one answer).
  ``D`` is the SP declaring a region. ``p(D|d,θ) = p_max·exp(-½((d−μ)/σ)²)·exp(-½(θ/σ_θ)²)`` is
  fitted by Bernoulli maximum likelihood to the views with the target in the scene; ``ε`` is the
  rate of ``D`` in views without it (siblings in view included).
- **Resemblance** (:func:`fit_resemblance`): per ordered pair of siblings, the share of the
  other's studio views on which the target's instance matcher said "yes"
  (:mod:`bt.calibration.rigs.resemblance`'s records), and the ``scale`` that turns it into a mission
  view's rate: ``(k + 0.5) / (Σ x + 1)`` over the training regions, and the regions of
  missions' own looks (:mod:`bt.calibration.fit.mission_looks`), holding a sibling that resembles
  (``x`` =
  studio rate × the operator's rate on the target there, ``k`` the times it fired), the rate
  of a Poisson count with half a count's prior.
- **The recogniser**: per distance bin, the share of visible non-target objects named right
  (``correct``), named as another object (``confused``), and the precision of its names.
- **Held-out check**: the model fitted on some worlds predicts, on the others, the pipeline's
  detection rate per distance bin and each operator's positive rate; the document reports both
  with their errors.

Replays use a scene prior like a mission's: the target in the scene with probability
``SCENE_PRIOR_IN`` spread over regions by their number of state cells, and each region's clutter
prior from the frequency of its states in the training views.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
import numpy.typing as npt
from scipy.optimize import minimize

from asppomdp.sensing_schema import (
    REGION_STATES,
    CameraDoc,
    OperatorDoc,
    RatesDoc,
    RecogniserDoc,
    ResemblanceDoc,
    SensingDocument,
    SPDoc,
    VisibilityDoc,
    VSDoc,
)
from pomdp.sensing import RateTable, Resemblance, bin_at, bins_at, sp_sensing_from
from pomdp.sp_pomdp import SceneContext, SceneProcessor, SPConfig

DISTANCE_EDGES_M = (0.0, 1.0, 1.5, 2.0, 2.5, 3.0, 4.0)
BEARING_EDGES_DEG = (0.0, 10.0, 20.0, 180.0)
RECOGNISER_EDGES_M = (0.0, 1.0, 1.5, 2.0, 2.5, 3.0, 4.0)
SHRINK = 4.0
RESEMBLING_CASE = (
    "resembling"  # bt.calibration.pipeline's case of views drawn to meet a resembling sibling
)
MISSION_CASE = (
    "mission"  # bt.calibration.fit.mission_looks' records of missions' own looks at siblings
)
RESEMBLANCE_ONLY = (RESEMBLING_CASE, MISSION_CASE)
SCENE_PRIOR_IN = 0.5
OPERATOR_COST_UNITS = {"colour": 0.05, "shape": 0.10, "features": 0.20}
OPERATOR_LEVELS = {"colour": "class", "shape": "class", "features": "instance"}

Record = Mapping[str, Any]


def _region_bearings(rec: Record) -> list[float]:
    """Per region, the absolute bearing of what it holds: the target's own for its region,
    else the mean over the region's state cells (0 when none is recorded)."""
    n_r = len(rec["regions"])
    sums = np.zeros(n_r)
    counts = np.zeros(n_r)
    for cell in rec.get("cells", []):
        r = int(cell[2])
        if 0 <= r < n_r:
            sums[r] += abs(float(cell[4]))
            counts[r] += 1
    out = [float(sums[r] / counts[r]) if counts[r] else 0.0 for r in range(n_r)]
    t = int(rec.get("target_region", -1))
    if t >= 0 and rec.get("target_bearing_deg") is not None:
        out[t] = abs(float(rec["target_bearing_deg"]))
    return out


def _region_rows(records: Sequence[Record]) -> list[tuple[str, float, float, dict[str, bool]]]:
    """``(state, distance, |bearing|, ops)`` of every recorded region."""
    rows = []
    for rec in records:
        bearings = _region_bearings(rec)
        for reg, th in zip(rec["regions"], bearings):
            d = reg.get("distance_m")
            if d is None:
                d = reg.get("cells_distance_m")
            rows.append((reg["state"], float(d) if d is not None else math.nan, th, reg["ops"]))
    return rows


def operator_names(records: Sequence[Record]) -> list[str]:
    for rec in records:
        for reg in rec["regions"]:
            return list(reg["ops"])
    raise ValueError("calibration records hold no region")


def fit_rates(
    records: Sequence[Record],
    edges: Sequence[float] = DISTANCE_EDGES_M,
    bearing_edges: Sequence[float] = BEARING_EDGES_DEG,
) -> dict[str, dict[str, Any]]:
    """Per operator: rates by state, bearing bin and distance bin, counts, and the tpr / fpr
    summaries. Each (bearing, distance) cell is shrunk toward its state's rate at that distance
    (over all bearings), which is shrunk toward the state's pooled rate."""
    rows = _region_rows(records)
    n_d = len(edges) - 1
    n_b = len(bearing_edges) - 1
    out: dict[str, dict[str, Any]] = {}
    for op in operator_names(records):
        rates, counts = {}, {}
        pos_t = n_t = pos_o = n_o = 0
        for state in REGION_STATES:
            sel = [(d, th, ops[op]) for st, d, th, ops in rows if st == state and op in ops]
            n = np.zeros((n_b, n_d))
            k = np.zeros((n_b, n_d))
            if sel:
                bd = bins_at(edges, [d for d, _, _ in sel])
                bb = bins_at(bearing_edges, [th for _, th, _ in sel])
                np.add.at(n, (bb, bd), 1)
                np.add.at(k, (bb, bd), [float(z) for _, _, z in sel])
            pooled = (k.sum() + 0.5) / (n.sum() + 1.0)
            by_d = (k.sum(axis=0) + SHRINK * pooled) / (n.sum(axis=0) + SHRINK)
            r = (k + SHRINK * by_d[None, :]) / (n + SHRINK)
            # Half a count of the state's views keeps a rate off 0 and 1: a bin no view fell
            # in takes its state's evidence, not a bound of its own empty count.
            bound = 0.5 / (n.sum() + 1.0)
            r = np.clip(r, bound, 1.0 - bound)
            rates[state] = [[round(float(v), 4) for v in row] for row in r]
            counts[state] = [[int(v) for v in row] for row in n]
            if state == "target":
                pos_t, n_t = int(k.sum()), int(n.sum())
            else:
                pos_o += int(k.sum())
                n_o += int(n.sum())
        out[op] = {
            "tpr": round((pos_t + 0.5) / (n_t + 1.0), 4),
            "fpr": round((pos_o + 0.5) / (n_o + 1.0), 4),
            "cost_units": OPERATOR_COST_UNITS.get(op, 0.2),
            "level": OPERATOR_LEVELS.get(op, "class"),
            "rates": rates,
            "counts": counts,
        }
    return out


def studio_pairs(pair_records: Sequence[Record]) -> dict[str, dict[str, float]]:
    """``pairs[target][other]``: the share of ``other``'s studio views on which ``target``'s
    instance matcher said "yes" (4 decimals)."""
    pairs: dict[str, dict[str, float]] = {}
    for r in pair_records:
        n = sum(int(v) for v in r["views"])
        rate = sum(int(k) for k in r["positives"]) / n if n else 0.0
        pairs.setdefault(str(r["target"]), {})[str(r["other"])] = round(rate, 4)
    return pairs


VISIBLE_FRACTION_EDGES = (0.0, 0.25, 0.5, 0.75, 0.999, 1.0)
VISIBLE_KEY = (
    "target_visible_fraction"  # a record's share of the target in view (bt.calibration.pipeline)
)
OBLIQUE_EDGES_DEG = (0.0, 30.0, 35.0, 45.0)  # calibration's renders: features fall past 30°
OBLIQUE_KEY = (
    "target_oblique_deg"  # a record's obliqueness of the target's label (bt.calibration.pipeline)
)


def _shift_for(logits: npt.NDArray[np.float64], z: npt.NDArray[np.float64]) -> float:
    """The log-odds shift ``δ`` that makes ``σ(logit + δ)`` expect as many positives as were
    seen, with half a positive and half a negative at the mean logit besides (a finite shift
    when every answer agrees): the maximum-likelihood offset, found by bisection."""
    mean = float(logits.mean())

    def excess(delta: float) -> float:
        p = 1.0 / (1.0 + np.exp(-(logits + delta)))
        return float(z.sum() - p.sum()) + 0.5 - 1.0 / (1.0 + math.exp(-(mean + delta)))

    lo, hi = -20.0, 20.0
    for _ in range(80):
        mid = (lo + hi) / 2
        if excess(mid) > 0:
            lo = mid
        else:
            hi = mid
    return (lo + hi) / 2


def _target_views(
    records: Sequence[Record],
) -> list[tuple[float, float | None, float, float, Mapping[str, Any]]]:
    """Per view of the target labelled ``target`` that holds the share seen: the share, its
    label's obliqueness (None without it), the target region's distance and bearing, and the
    operators' answers there."""
    out = []
    for rec in records:
        t = int(rec.get("target_region", -1))
        frac = rec.get(VISIBLE_KEY)
        if t < 0 or frac is None or rec["regions"][t]["state"] != "target":
            continue
        reg = rec["regions"][t]
        th = _region_bearings(rec)[t]
        out.append((float(frac), rec.get(OBLIQUE_KEY), reg["distance_m"], th, reg["ops"]))
    return out


def visibility_heldout(
    heldout: Sequence[Record],
    fitted: Mapping[str, Mapping[str, Any]],
    section: Mapping[str, Any],
    edges: Sequence[float] = DISTANCE_EDGES_M,
    bearing_edges: Sequence[float] = BEARING_EDGES_DEG,
) -> dict[str, dict[str, float | int]]:
    """How well a ``visibility`` section predicts the operators' answers on held-out views of
    the target: per operator, the views and the mean log-loss of the calibrated target rate,
    with the section's shifts and without them (lower is better)."""
    from pomdp.sensing import Visibility

    vis = Visibility.of(VisibilityDoc.model_validate(section))
    out: dict[str, dict[str, float | int]] = {}
    views = _target_views(heldout)
    for op, f in fitted.items():
        table = RateTable.of(edges, [f["rates"][s] for s in REGION_STATES], bearing_edges)
        plain, shifted, n = 0.0, 0.0, 0
        for share, obl, d, th, ops in views:
            if op not in ops:
                continue
            p0 = min(max(table.rate_at("target", d, th), 1e-6), 1 - 1e-6)
            p1 = min(max(vis.p_positive(op, p0, share, obl), 1e-6), 1 - 1e-6)
            z = bool(ops[op])
            plain -= math.log(p0 if z else 1 - p0)
            shifted -= math.log(p1 if z else 1 - p1)
            n += 1
        if n:
            out[op] = {
                "views": n,
                "log_loss_calibrated": round(plain / n, 4),
                "log_loss": round(shifted / n, 4),
            }
    return out


def fit_visibility(
    train: Sequence[Record],
    fitted: Mapping[str, Mapping[str, Any]],
    boxes_m: Mapping[str, Sequence[Sequence[float]]],
    edges: Sequence[float] = DISTANCE_EDGES_M,
    bearing_edges: Sequence[float] = BEARING_EDGES_DEG,
    fraction_edges: Sequence[float] = VISIBLE_FRACTION_EDGES,
    oblique_edges: Sequence[float] = OBLIQUE_EDGES_DEG,
    rounds: int = 25,
) -> tuple[dict[str, Any], dict[str, Any]]:
    """The ``visibility`` section (:mod:`pomdp.sensing`'s docstring) and its fit's report.

    On every training view of the target whose region is labelled ``target`` and whose
    record holds the share of the target in view (``target_visible_fraction``), each
    operator's answer is set beside its fitted rate on the target at the view's distance and
    bearing (``fitted``, :func:`fit_rates`' output). Per bin of the share, a shift of those
    rates' log-odds; when every such view also holds its label's obliqueness
    (``target_oblique_deg``), per bin of the obliqueness another, added to it, the first bin's
    held at 0 (the two sets are otherwise defined up to a constant passed between them).
    Both are fitted together by maximum likelihood (each with half a count at its bin's mean,
    :func:`_shift_for`), one bin at a time with the others held, ``rounds`` times over."""
    tables = {
        op: RateTable.of(edges, [f["rates"][s] for s in REGION_STATES], bearing_edges)
        for op, f in fitted.items()
    }
    n_bins = len(fraction_edges) - 1
    n_obl = len(oblique_edges) - 1
    views = [(bin_at(fraction_edges, v[0]), *v[1:]) for v in _target_views(train)]
    if not views:
        raise ValueError(f"calibration: no training views of the target with {VISIBLE_KEY}")
    with_obl = all(v[1] is not None for v in views)
    share_bin = np.array([v[0] for v in views])
    obl_bin = np.array([0 if v[1] is None else bin_at(oblique_edges, v[1]) for v in views])
    log_odds: dict[str, list[float]] = {}
    oblique: dict[str, list[float]] = {}
    report: dict[str, Any] = {"views": len(views), "bins": {}}
    for op, table in tables.items():
        keep = np.array([op in v[4] for v in views])
        p = np.clip([table.rate_at("target", v[2], v[3]) for v in views], 1e-6, 1 - 1e-6)[keep]
        logit = np.log(p / (1 - p))
        z = np.array([float(bool(v[4][op])) for v in views if op in v[4]])
        sb, ob = share_bin[keep], obl_bin[keep]
        s_shift, o_shift = np.zeros(n_bins), np.zeros(n_obl)
        for _ in range(rounds if with_obl else 1):
            for b in range(n_bins):
                m = sb == b
                if m.any():
                    s_shift[b] = _shift_for(logit[m] + o_shift[ob[m]], z[m])
            for b in range(1, n_obl if with_obl else 0):
                m = ob == b
                if m.any():
                    o_shift[b] = _shift_for(logit[m] + s_shift[sb[m]], z[m])
        log_odds[op] = [round(float(x), 4) for x in s_shift]
        if with_obl:
            oblique[op] = [round(float(x), 4) for x in o_shift]
        for b in range(n_bins):
            m = sb == b
            if not m.any():
                continue
            label = f"{fraction_edges[b]:g}-{fraction_edges[b + 1]:g}"
            report["bins"].setdefault(label, {})[op] = {
                "views": int(m.sum()),
                "observed": round(float(z[m].mean()), 4),
                "calibrated": round(float(p[m].mean()), 4),
                "log_odds": log_odds[op][b],
            }
        for b in range(n_obl if with_obl else 0):
            m = ob == b
            if not m.any():
                continue
            label = f"{oblique_edges[b]:g}-{oblique_edges[b + 1]:g} deg"
            report.setdefault("oblique_bins", {}).setdefault(label, {})[op] = {
                "views": int(m.sum()),
                "observed": round(float(z[m].mean()), 4),
                "calibrated": round(float(p[m].mean()), 4),
                "log_odds": oblique[op][b],
            }
    section: dict[str, Any] = {
        "method": "share of the target's silhouette in the image and not behind a nearer "
        "object's box (robot.occlusion); per bin, the maximum-likelihood shift of the target "
        "rates' log-odds on the training views, with half a count at the bin's mean",
        "fraction_edges": list(fraction_edges),
        "log_odds": log_odds,
        "boxes_m": {c: [list(b) for b in bs] for c, bs in sorted(boxes_m.items())},
        "views": len(views),
    }
    if with_obl:
        section["method"] += (
            "; and per bin of the label's obliqueness (the sight line's angle to the target "
            "box's nearest face normal), a shift added to it, the first bin's 0, both fitted "
            "together"
        )
        section["oblique_edges_deg"] = list(oblique_edges)
        section["oblique_log_odds"] = oblique
    return section, report


def fit_resemblance(
    pair_records: Sequence[Record],
    train: Sequence[Record],
    fitted: Mapping[str, Mapping[str, Any]],
    edges: Sequence[float] = DISTANCE_EDGES_M,
    bearing_edges: Sequence[float] = BEARING_EDGES_DEG,
) -> tuple[dict[str, Any], dict[str, Any]]:
    """The ``resemblance`` section (module docstring) and what its scale was fitted on.

    ``pair_records`` are :func:`bt.calibration.rigs.resemblance.resemblance_records`' (``target``,
    ``other``, ``views`` and ``positives`` per reference distance); ``fitted`` is
    :func:`fit_rates`' output, whose instance-level operator's target rates weigh each
    exposure."""
    if not pair_records:
        raise ValueError("calibration: no resemblance records")
    pairs = studio_pairs(pair_records)
    measured = [v for row in pairs.values() for v in row.values()]
    resembling = sorted(v for v in measured if v > 0)
    lookup = Resemblance(1.0, len(resembling) / len(measured), tuple(resembling), pairs)
    ops = [name for name, f in fitted.items() if f.get("level") == "instance"]
    xs: list[float] = []
    fired = 0
    if ops:
        rates = fitted[ops[0]]["rates"]
        table = RateTable.of(edges, [rates[s] for s in REGION_STATES], bearing_edges)
        for rec in train:
            for reg, th in zip(rec["regions"], _region_bearings(rec)):
                if reg["state"] != "distractor" or ops[0] not in reg["ops"]:
                    continue
                x = max(
                    (
                        lookup.p_positive(rec["target"], name, table.rate_at("target", d, th))
                        for name, d in reg.get("siblings") or []
                    ),
                    default=0.0,
                )
                if x > 0:
                    xs.append(x)
                    fired += bool(reg["ops"][ops[0]])
    scale = (fired + 0.5) / (sum(xs) + 1.0)
    if xs:
        scale = min(scale, 1.0 / max(xs))
    section = {
        "method": "share of the other's studio views on which the target's instance matcher "
        "said yes; scale: Poisson rate with half a count over resembling siblings in the "
        "training views",
        "scale": round(min(scale, 1.0), 4),
        "share": round(lookup.share, 4),
        "rates": resembling,
        "pairs": {t: dict(sorted(row.items())) for t, row in sorted(pairs.items())},
    }
    report = {
        "pairs": len(measured),
        "resembling_pairs": len(resembling),
        "exposures": len(xs),
        "expected_at_scale_1": round(sum(xs), 3),
        "fired": fired,
    }
    return section, report


def clutter_prior(records: Sequence[Record]) -> npt.NDArray[np.float64]:
    """Per region position, the frequency of distractor / other / empty among non-target regions."""
    n_r = len(records[0]["regions"])
    counts = np.ones((n_r, 3))  # one pseudo-count each
    for rec in records:
        for r, reg in enumerate(rec["regions"]):
            if reg["state"] != "target":
                counts[r, REGION_STATES.index(reg["state"]) - 1] += 1
    return counts / counts.sum(axis=1, keepdims=True)


def replay(
    record: Record,
    cfg: SPConfig,
    p_state: npt.NDArray[np.float64],
    in_scene: float = SCENE_PRIOR_IN,
) -> tuple[int | None, float, int]:
    """Run the SP controller on a recorded view: ``(declared region or None, confidence,
    steps)``."""
    regions = record["regions"]
    n_r = len(regions)
    cells = np.array([float(reg.get("n_cells") or 0) for reg in regions])
    if cells.sum() <= 0:
        cells = np.ones(n_r)
    b0 = np.append(in_scene * cells / cells.sum(), 1.0 - in_scene)
    dist = np.array(
        [
            float(reg["cells_distance_m"]) if reg.get("cells_distance_m") is not None else 2.0
            for reg in regions
        ]
    )
    sp = SceneProcessor(cfg, b0, SceneContext(dist, p_state, np.array(_region_bearings(record))))
    while True:
        a = sp.next_action()
        if a.terminal:
            region, conf = sp.result()
            return region, conf, sp.steps
        assert a.operator is not None and a.region is not None
        sp.update(a, bool(regions[a.region]["ops"][a.operator]))


def vs_probability(
    params: npt.ArrayLike, d: npt.ArrayLike, theta_deg: npt.ArrayLike
) -> npt.NDArray[np.float64]:
    """The VS detection probability for ``params = (p_max, mu_m, sigma_m, sigma_bearing_deg)``."""
    p_max, mu, sigma, sigma_b = np.asarray(params, dtype=np.float64)
    d = np.asarray(d, dtype=np.float64)
    th = np.asarray(theta_deg, dtype=np.float64)
    return np.asarray(
        p_max * np.exp(-0.5 * ((d - mu) / sigma) ** 2) * np.exp(-0.5 * (th / sigma_b) ** 2)
    )


def fit_vs_model(
    d: npt.ArrayLike, theta_deg: npt.ArrayLike, detected: npt.ArrayLike
) -> dict[str, float]:
    """Bernoulli maximum-likelihood fit of the VS model (scipy L-BFGS-B)."""
    y = np.asarray(detected, dtype=np.float64)
    d = np.asarray(d, dtype=np.float64)
    th = np.asarray(theta_deg, dtype=np.float64)

    def nll(params: npt.NDArray[np.float64]) -> float:
        p = np.clip(vs_probability(params, d, th), 1e-4, 1 - 1e-4)
        return float(-(y * np.log(p) + (1 - y) * np.log1p(-p)).sum())

    best = None
    for x0 in ([0.9, 1.5, 1.5, 25.0], [0.8, 0.5, 3.0, 40.0]):
        res = minimize(
            nll, np.array(x0), method="L-BFGS-B",
            bounds=[(0.01, 1.0), (0.0, 8.0), (0.2, 10.0), (2.0, 120.0)],
        )  # fmt: skip
        if best is None or res.fun < best.fun:
            best = res
    assert best is not None
    p_max, mu, sigma, sigma_b = (float(v) for v in best.x)
    return {
        "p_max": round(p_max, 4),
        "mu_m": round(mu, 4),
        "sigma_m": round(sigma, 4),
        "sigma_bearing_deg": round(sigma_b, 3),
        "neg_log_likelihood": round(float(best.fun), 3),
    }


def pipeline_outcomes(
    records: Sequence[Record], cfg: SPConfig, p_state: npt.NDArray[np.float64]
) -> list[dict[str, Any]]:
    """Replay every view: target in scene, its distance and bearing, what the SP declared."""
    out = []
    for rec in records:
        region, _conf, steps = replay(rec, cfg, p_state)
        t = int(rec.get("target_region", -1))
        out.append(
            {
                "in_scene": t >= 0,
                "distance_m": rec.get("target_distance_m"),
                "bearing_deg": rec.get("target_bearing_deg"),
                "detected": region is not None,
                "localised": region is not None and region == t,
                "sibling_declared": region is not None
                and region != t
                and rec["regions"][region]["state"] == "distractor",
                "steps": steps,
            }
        )
    return out


def _binned_rate(
    d: npt.ArrayLike, y: npt.ArrayLike, edges: Sequence[float]
) -> list[dict[str, Any]]:
    d = np.asarray(d, dtype=np.float64)
    y = np.asarray(y, dtype=np.float64)
    b = bins_at(edges, d)
    rows = []
    for k in range(len(edges) - 1):
        sel = b == k
        rows.append(
            {
                "distance_m": round((edges[k] + edges[k + 1]) / 2, 3),
                "n": int(sel.sum()),
                "rate": round(float(y[sel].mean()), 4) if sel.any() else None,
            }
        )
    return rows


def fit_recogniser(
    records: Sequence[Record], edges: Sequence[float] = RECOGNISER_EDGES_M
) -> dict[str, Any]:
    """Recogniser rates per distance bin (module docstring); None-safe on empty bins."""
    n_bins = len(edges) - 1
    vis = np.zeros(n_bins)
    right = np.zeros(n_bins)
    wrong = np.zeros(n_bins)
    for rec in records:
        for v in rec.get("visible", []):
            vis[bins_at(edges, v["distance_m"])] += 1
        for r in rec.get("recognised", []):
            b = bins_at(edges, r["distance_m"])
            if r["correct"]:
                right[b] += 1
            else:
                wrong[b] += 1
    correct = np.clip((right + 0.5) / (vis + 1.0), 0.0, 1.0)
    confused = np.clip((wrong + 0.5) / (vis + 1.0), 0.0, 1.0 - correct)
    precision = (right + 0.5) / (right + wrong + 1.0)
    return {
        "distance_edges_m": list(edges),
        "correct": [round(float(v), 4) for v in correct],
        "confused": [round(float(v), 4) for v in confused],
        "precision": [round(float(v), 4) for v in precision],
        "counts": {
            "visible": [int(v) for v in vis],
            "named_right": [int(v) for v in right],
            "named_wrong": [int(v) for v in wrong],
        },
    }


def fit_sensing_model(
    train: Sequence[Record],
    heldout: Sequence[Record],
    meta: Mapping[str, Any],
    pair_records: Sequence[Record] = (),
) -> dict[str, Any]:
    """The sensing-model document, built as a :class:`~asppomdp.sensing_schema.SensingDocument`
    (version 2) and dumped.

    ``meta`` carries ``camera`` (the :class:`~asppomdp.sensing_schema.CameraDoc` fields),
    ``regions`` ``[rows, cols]``, ``source`` and anything else to report under ``fit``.

    Views drawn to meet a resembling sibling (case ``resembling``, :mod:`bt.calibration.pipeline`)
    are
    many more than a mission meets, and missions' own looks at siblings (case ``mission``,
    :mod:`bt.calibration.fit.mission_looks`) record those regions only: both fit the resemblance's
    scale, and
    everything else is fitted on the other views.
    """
    if not train:
        raise ValueError("calibration: no training records")
    all_train = train
    train = [r for r in all_train if r.get("case") not in RESEMBLANCE_ONLY]
    heldout = [r for r in heldout if r.get("case") not in RESEMBLANCE_ONLY]
    if not train:
        raise ValueError("calibration: no training records besides resembling views")
    regions = tuple(int(x) for x in meta.get("regions", (3, 3)))
    assert len(regions) == 2
    fitted = fit_rates(train)
    sp = SPDoc(
        regions=(regions[0], regions[1]),
        distance_edges_m=list(DISTANCE_EDGES_M),
        bearing_edges_deg=list(BEARING_EDGES_DEG),
        operators={
            name: OperatorDoc(
                tpr=f["tpr"],
                fpr=f["fpr"],
                cost_units=f["cost_units"],
                level=f["level"],
                rates=RatesDoc.model_validate(f["rates"]),
            )
            for name, f in fitted.items()
        },
    )
    cfg = SPConfig.from_sensing(sp_sensing_from(sp))
    recogniser = fit_recogniser(train)
    p_state = clutter_prior(train)
    outcomes = pipeline_outcomes(train, cfg, p_state)
    inv = [o for o in outcomes if o["in_scene"] and o["distance_m"] is not None]
    outv = [o for o in outcomes if not o["in_scene"]]
    if len(inv) < 4:
        raise ValueError(f"calibration: only {len(inv)} views with the target in the scene")
    d = np.array([o["distance_m"] for o in inv])
    th = np.array([o["bearing_deg"] or 0.0 for o in inv])
    det = np.array([o["detected"] for o in inv])
    fit_vs = fit_vs_model(d, th, det)
    eps = (sum(o["detected"] for o in outv) + 0.5) / (len(outv) + 1.0)
    vs = VSDoc(
        p_max=fit_vs["p_max"],
        mu_m=fit_vs["mu_m"],
        sigma_m=fit_vs["sigma_m"],
        sigma_bearing_deg=fit_vs["sigma_bearing_deg"],
        false_positive=round(eps, 4),
    )
    fit = {
        "method": "operator rates by region state and distance (shrunk counts); VS curve by "
        "Bernoulli maximum likelihood (scipy L-BFGS-B) on SP-pipeline replays",
        "train_views": len(train),
        "resembling_views": sum(r.get("case") == RESEMBLING_CASE for r in all_train),
        "mission_looks": sum(r.get("case") == MISSION_CASE for r in all_train),
        "heldout_views": len(heldout),
        "neg_log_likelihood": fit_vs["neg_log_likelihood"],
        "pipeline": _pipeline_summary(outcomes),
        "detection_by_distance": _binned_rate(d, det, DISTANCE_EDGES_M),
        "operator_counts": {name: f["counts"] for name, f in fitted.items()},
        "recogniser_counts": recogniser["counts"],
        "clutter_prior": [[round(float(v), 4) for v in row] for row in p_state],
        **{k: v for k, v in meta.items() if k not in ("camera", "regions", "source", "boxes_m")},
    }
    optional: dict[str, Any] = {}  # sections given only when fitted (document() drops unset)
    if pair_records:
        section, fit["resemblance"] = fit_resemblance(pair_records, all_train, fitted)
        optional["resemblance"] = ResemblanceDoc.model_validate(section)
    if meta.get("boxes_m") and any(r.get(VISIBLE_KEY) is not None for r in train):
        section, fit["visibility"] = fit_visibility(train, fitted, meta["boxes_m"])
        if heldout:
            fit["visibility"]["heldout"] = visibility_heldout(heldout, fitted, section)
        optional["visibility"] = VisibilityDoc.model_validate(section)
    if heldout:
        optional["heldout"] = heldout_check(vs, heldout, cfg, p_state)
    doc = SensingDocument(
        version=2,
        source=str(meta.get("source", "calibrate")),
        camera=CameraDoc.model_validate(meta["camera"]),
        vs=vs,
        sp=sp,
        recogniser=RecogniserDoc.model_validate(
            {k: v for k, v in recogniser.items() if k != "counts"}
        ),
        fit=fit,
        **optional,
    )
    return doc.document()


def _pipeline_summary(outcomes: Sequence[Mapping[str, Any]]) -> dict[str, Any]:
    inv = [o for o in outcomes if o["in_scene"]]
    outv = [o for o in outcomes if not o["in_scene"]]
    rate = lambda xs, k: round(sum(bool(x[k]) for x in xs) / len(xs), 4) if xs else None  # noqa: E731
    return {
        "views_target_in_scene": len(inv),
        "views_target_not_in_scene": len(outv),
        "detected_in_scene": rate(inv, "detected"),
        "right_region_in_scene": rate(inv, "localised"),
        "sibling_declared_in_scene": rate(inv, "sibling_declared"),
        "detected_not_in_scene": rate(outv, "detected"),
        "sibling_declared_not_in_scene": rate(outv, "sibling_declared"),
        "mean_operator_steps": round(float(np.mean([o["steps"] for o in outcomes])), 3),
    }


def heldout_check(
    vs: VSDoc,
    heldout: Sequence[Record],
    cfg: SPConfig,
    p_state: npt.NDArray[np.float64],
) -> dict[str, Any]:
    """Predicted against observed on held-out worlds: the pipeline's detection rate by distance
    (the fitted VS curve ``vs`` vs replayed SP) and each operator's positive rate by region
    state (``cfg``'s rates)."""
    params = (vs.p_max, vs.mu_m, vs.sigma_m, vs.sigma_bearing_deg)
    outcomes = pipeline_outcomes(heldout, cfg, p_state)
    inv = [o for o in outcomes if o["in_scene"] and o["distance_m"] is not None]
    bins = []
    if inv:
        d = np.array([o["distance_m"] for o in inv])
        th = np.array([o["bearing_deg"] or 0.0 for o in inv])
        y = np.array([o["detected"] for o in inv], dtype=float)
        pred = vs_probability(params, d, th)
        b = bins_at(DISTANCE_EDGES_M, d)
        for k in range(len(DISTANCE_EDGES_M) - 1):
            sel = b == k
            if sel.any():
                bins.append(
                    {
                        "distance_m": round((DISTANCE_EDGES_M[k] + DISTANCE_EDGES_M[k + 1]) / 2, 3),
                        "n": int(sel.sum()),
                        "observed": round(float(y[sel].mean()), 4),
                        "predicted": round(float(pred[sel].mean()), 4),
                    }
                )
    weights = np.array([x["n"] for x in bins], dtype=float)
    errs = np.array([abs(x["observed"] - x["predicted"]) for x in bins])
    ops_check: dict[str, Any] = {}
    models = {o.name: o for o in cfg.operators}
    rows = _region_rows(heldout)
    for name, op in models.items():
        per_state = {}
        for state in REGION_STATES:
            sel = [(d, th, ops[name]) for st, d, th, ops in rows if st == state and name in ops]
            if not sel:
                continue
            obs = float(np.mean([z for _, _, z in sel]))
            pred_s = float(np.mean([op.p_positive(state, d, th) for d, th, _ in sel]))
            per_state[state] = {
                "n": len(sel),
                "observed": round(obs, 4),
                "predicted": round(pred_s, 4),
            }
        ops_check[name] = per_state
    eps_obs = [o["detected"] for o in outcomes if not o["in_scene"]]
    return {
        "views": len(heldout),
        "detection_by_distance": bins,
        "detection_mean_abs_error": round(float((weights * errs).sum() / weights.sum()), 4)
        if bins
        else None,
        "false_positive_observed": round(float(np.mean(eps_obs)), 4) if eps_obs else None,
        "false_positive_predicted": vs.false_positive,
        "pipeline": _pipeline_summary(outcomes),
        "operators": ops_check,
    }


def write_plots(doc: Mapping[str, Any], records: Sequence[Record], png_path: Path) -> None:
    """PNG: the pipeline's detection curve (fit, training bins, held-out bins), each operator's
    rate by region state against distance, the operators' rates on the target by the share of
    it seen (with a visibility fit), and the recogniser's rates."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    vs = doc["vs"]
    params = (vs["p_max"], vs["mu_m"], vs["sigma_m"], vs["sigma_bearing_deg"])
    ops = doc["sp"]["operators"]
    vis = (doc.get("fit") or {}).get("visibility")
    n = 2 + len(ops) + (1 if vis else 0)
    fig, axes = plt.subplots(1, n, figsize=(4.2 * n, 3.8))
    ax = axes[0]
    xs = np.linspace(0.0, float(doc["camera"]["range_m"]) + 0.5, 200)
    for theta in (0.0, 15.0, 25.0):
        ax.plot(xs, vs_probability(params, xs, np.full_like(xs, theta)), label=f"fit θ={theta:g}°")
    train_bins = [b for b in doc["fit"]["detection_by_distance"] if b["rate"] is not None]
    ax.plot([b["distance_m"] for b in train_bins], [b["rate"] for b in train_bins], "ko",
            label="train")  # fmt: skip
    held = doc.get("heldout", {}).get("detection_by_distance", [])
    if held:
        ax.plot([b["distance_m"] for b in held], [b["observed"] for b in held], "rs",
                label="held-out")  # fmt: skip
    ax.axhline(vs["false_positive"], color="grey", ls=":", label="ε")
    ax.set(xlabel="target distance (m)", ylabel="p(SP declares a region)", ylim=(0, 1),
           title="VS: whole SP pipeline")  # fmt: skip
    ax.legend(fontsize=7)
    edges = doc["sp"]["distance_edges_m"]
    mids = [(a + b) / 2 for a, b in itertools.pairwise(edges)]
    for ax, (name, op) in zip(axes[1:], ops.items()):
        for state in REGION_STATES:
            rows = op["rates"][state]
            (line,) = ax.plot(mids, rows[0], marker="o", label=f"{state}, axis")
            if len(rows) > 1:
                ax.plot(mids, rows[-1], marker="x", ls="--", color=line.get_color(),
                        label=f"{state}, edge")  # fmt: skip
        ax.set(xlabel="distance (m)", ylabel="p(positive)", ylim=(0, 1),
               title=f"{name} ({op['level']})")  # fmt: skip
        ax.legend(fontsize=7)
    if vis:
        ax = axes[-2]
        labels = list(vis["bins"])
        for name in ops:
            got = [vis["bins"][b].get(name) for b in labels]
            xs_b = [i for i, g in enumerate(got) if g]
            (line,) = ax.plot(xs_b, [got[i]["observed"] for i in xs_b], marker="o", label=name)
            ax.plot(xs_b, [got[i]["calibrated"] for i in xs_b], ls=":", color=line.get_color())
        ax.set_xticks(range(len(labels)), labels, fontsize=7)
        ax.set(xlabel="share of the target seen", ylabel="p(positive) on the target", ylim=(0, 1),
               title="visibility (dotted: rates by distance)")  # fmt: skip
        ax.legend(fontsize=7)
    ax = axes[-1]
    rec = doc.get("recogniser")
    if rec:
        e = rec["distance_edges_m"]
        m = [(a + b) / 2 for a, b in itertools.pairwise(e)]
        for key in ("correct", "confused", "precision"):
            ax.plot(m, rec[key], marker="o", label=key)
        ax.set(xlabel="distance (m)", ylim=(0, 1), title="recogniser")
        ax.legend(fontsize=7)
    fig.suptitle(f"{doc['source']}: {len(records)} views")
    fig.tight_layout()
    fig.savefig(png_path, dpi=90, metadata={"Software": None})
    plt.close(fig)
