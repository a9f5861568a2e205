"""Sensing models of both POMDP levels, read from a calibration JSON (DESIGN 6 and 7).

The JSON's schema is one pydantic model, :class:`asppomdp.sensing_schema.SensingDocument`,
which calibration writes with and :func:`load_sensing_model` reads with (versions 1 and 2;
extra keys such as ``samples`` are ignored).

An operator's optional ``level`` says what it tells apart: ``"class"`` (the default: it fires on
any object of the target's class, so its ``fpr`` should count same-class distractors) or
``"instance"`` (it fires on the target object only).

**Context-dependent rates** (version 2, DESIGN 6): an operator's probability of a positive
output on one image region depends on what the region holds, its *region state*: the target
(``target``), only an object of the target's class that is not the target (``distractor``),
only objects of other classes (``other``) or nothing (``empty``), on the distance of that
object (bins ``distance_edges_m``; the last bin extends to infinity, the first down to zero)
and, with ``bearing_edges_deg``, on its absolute bearing from the camera axis (each state's
rates are then one row of distance bins per bearing bin).
``tpr`` and ``fpr`` stay as summaries (the target rate, and the rate pooled over the other
states as calibration met them); a version-1 operator without ``rates`` reads as ``tpr`` on the
target, ``tpr`` on a distractor for a class-level operator (``fpr`` for an instance-level one),
and ``fpr`` on the other states, at every distance.

The **recogniser** names the non-target objects in view (for KB revision): ``correct[b]`` is the
rate at which an object at a distance in bin ``b`` is named right, ``confused[b]`` the rate at
which it is given the name of a same-class sibling, and ``precision[b]`` the share of names
given at that distance that were right (the confidence of a recognised object).

The optional **resemblance** is what the instance-level operator makes of a target's
siblings. Siblings differ by the code of their labels, and two codes drawn from two names can
be close: the operator, looking for one, then says "yes" to the other from most sides, in
every view of it. So this is a property of the pair, not of a view. ``pairs[target][other]``
is the share of ``other``'s studio views on which ``target``'s matcher said "yes"
(:mod:`bt.calibration.rigs.resemblance`); in a mission's view the operator fires on a region holding
``other`` at ``scale * pairs[target][other] * p_target``, where ``p_target`` is its calibrated
rate on the target itself at that distance and bearing. A pair the table does not hold (a
scenario's own names) gets a rate drawn once from its names: with probability ``share`` one of
``rates``, the measured rates of pairs that resemble, else 0. The grid backend samples this
(:mod:`robot.grid`); the SP-POMDP, which does not know which sibling a region holds, reasons
with the calibrated ``distractor`` rates.

The optional **visibility** is how much of the target a view shows. Calibration's renders
say that the operators' answers on the target depend on it far more than on distance: an
object cut by the image's edge or standing behind a nearer one is rarely matched by its label,
and from one viewpoint it stays so. The share seen is computed from where the objects truly
stand, their boxes (``boxes_m``, per class and model variant) in their cell quadrants
(:mod:`robot.occlusion`); ``log_odds[op][b]`` is added to the log-odds of the operator's
calibrated rate on the target when that share falls in bin ``b`` of ``fraction_edges``, fitted
by maximum likelihood on calibration's views of the target (:func:`bt.calibration.fit.model.
fit_visibility`). Optionally (``asppomdp calibrate --oblique``; not in the shipped model),
``oblique_log_odds[op][b]`` is added as well when the label's obliqueness, the angle between
the sight line and the target box's nearest face normal (0 to 45 degrees,
:func:`robot.occlusion.label_obliqueness`), falls in bin ``b`` of ``oblique_edges_deg``; the
two sets of shifts are fitted together. The grid backend samples this; the SP-POMDP, which
cannot see what stands in front of a cell it believes in, reasons with the calibrated rates,
averaged over the views.

The camera's ``height_m`` and ``pitch_deg`` (downwards) place the pinhole that maps cells to
image regions on the grid backend (defaults: the robot's URDF, 0.485 m and 15°).

VS observation function (paper section 3.2: Gaussian in distance, here with bearing as well), for
a cell ``j`` at distance ``d_j`` metres and bearing ``θ_j`` from the camera axis, inside the viewed
set Λ(a)::

    p(D | s_j, a) = max(ε, clip(p_max · exp(-½((d_j − μ)/σ)²) · exp(-½(θ_j/σ_θ)²), 0, 1))

and ``ε`` (the false-positive rate) outside Λ(a). The floor at ``ε`` inside the view keeps a
negative observation from ever raising the belief of the viewed set.
"""

from __future__ import annotations

import bisect
import json
import math
import zlib
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from functools import cached_property, lru_cache
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np
import numpy.typing as npt

from asppomdp.errors import CalibrationError
from asppomdp.sensing_schema import (
    DEFAULT_CAMERA_HEIGHT_M,
    DEFAULT_CAMERA_PITCH_DEG,
    DEFAULT_OBJECT_HEIGHT_M,
    REGION_STATES,
    SensingDocument,
    SPDoc,
    VisibilityDoc,
    validate_sensing_document,
)

DEFAULT_NAME = "default"
_PACKAGED = "sensing_default.json"


@dataclass(frozen=True)
class CameraModel:
    horizontal_fov_deg: float
    range_m: float
    width_px: int
    height_px: int
    height_m: float = DEFAULT_CAMERA_HEIGHT_M
    pitch_deg: float = DEFAULT_CAMERA_PITCH_DEG
    object_height_m: float = DEFAULT_OBJECT_HEIGHT_M

    @property
    def focal_px(self) -> float:
        return (self.width_px / 2) / math.tan(math.radians(self.horizontal_fov_deg) / 2)

    def pixel_of(
        self, forward_m: npt.ArrayLike, left_m: npt.ArrayLike
    ) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:
        """Pixel ``(u, v)`` of points ``object_height_m`` above the floor, ``forward_m`` ahead
        of the camera's foot point and ``left_m`` to its left (a pinhole pitched down by
        ``pitch_deg``); points behind the image plane get ``nan``."""
        x = np.asarray(forward_m, dtype=np.float64)
        y = np.asarray(left_m, dtype=np.float64)
        z = self.object_height_m - self.height_m
        pitch = math.radians(self.pitch_deg)
        depth = x * math.cos(pitch) - z * math.sin(pitch)  # along the optical axis
        up = x * math.sin(pitch) + z * math.cos(pitch)
        safe = np.where(depth > 1e-6, depth, np.nan)
        f = self.focal_px
        return self.width_px / 2 - f * y / safe, self.height_px / 2 - f * up / safe

    def region_of(
        self, forward_m: npt.ArrayLike, left_m: npt.ArrayLike, regions: tuple[int, int]
    ) -> npt.NDArray[np.int64]:
        """Row-major image region of each point (see :meth:`pixel_of`), ``-1`` off the image."""
        u, v = self.pixel_of(forward_m, left_m)
        inside = (u >= 0) & (u < self.width_px) & (v >= 0) & (v < self.height_px)
        col = np.clip(np.nan_to_num(u * regions[1] / self.width_px), 0, regions[1] - 1)
        row = np.clip(np.nan_to_num(v * regions[0] / self.height_px), 0, regions[0] - 1)
        return np.where(inside, row.astype(np.int64) * regions[1] + col.astype(np.int64), -1)


@dataclass(frozen=True)
class VSSensing:
    """Parameters of the VS-level detection probability (module docstring)."""

    p_max: float
    mu_m: float
    sigma_m: float
    sigma_bearing_deg: float
    false_positive: float

    def p_detect(
        self, distance_m: npt.ArrayLike, bearing_rad: npt.ArrayLike
    ) -> npt.NDArray[np.float64]:
        """p(D | s_j, a) for cells inside the view, vectorized; values in [ε, 1]."""
        d = np.asarray(distance_m, dtype=np.float64)
        th = np.asarray(bearing_rad, dtype=np.float64)
        sb = math.radians(self.sigma_bearing_deg)
        p = (
            self.p_max
            * np.exp(-0.5 * ((d - self.mu_m) / self.sigma_m) ** 2)
            * np.exp(-0.5 * (th / sb) ** 2)
        )
        return np.maximum(self.false_positive, np.clip(p, 0.0, 1.0))


def bins_at(edges: Sequence[float], distance_m: npt.ArrayLike) -> npt.NDArray[np.int64]:
    """Bin index of each distance for bin ``edges`` (outermost bins extend to 0 and infinity;
    NaN falls in the first): the one rule for every binned rate, fitted or read."""
    return _bins(_edges(tuple(edges)), np.asarray(distance_m, dtype=np.float64))


def _bins(edges: npt.NDArray[np.float64], d: npt.NDArray[np.float64]) -> npt.NDArray[np.int64]:
    """:func:`bins_at` with the edges as an array."""
    flat = d.ravel()
    i = np.searchsorted(edges, flat, side="right") - 1  # NaN sorts last: the top bin
    # clipped in place (np.clip's checks cost more than the search on a view's few cells)
    np.minimum(np.maximum(i, 0, out=i), edges.size - 2, out=i)
    i[np.isnan(flat)] = 0
    return i.reshape(d.shape)


def bin_at(edges: Sequence[float], x: float) -> int:
    """:func:`bins_at` of one value, without arrays (the grid backend asks one at a time; the
    visibility's share bins are read the same way)."""
    if x != x:  # NaN
        return 0
    return min(max(bisect.bisect_right(edges, x) - 1, 0), len(edges) - 2)


@lru_cache(maxsize=64)
def _edges(edges: tuple[float, ...]) -> npt.NDArray[np.float64]:
    return np.asarray(edges, dtype=np.float64)


@dataclass(frozen=True)
class RateTable:
    """An operator's positive rate by region state (:data:`REGION_STATES`), distance bin and,
    optionally, bin of the absolute bearing from the camera axis (objects near the image's
    edge are cut by it and seen obliquely)."""

    edges_m: tuple[float, ...]
    rates: tuple[tuple[tuple[float, ...], ...], ...]  # rates[state][bearing bin][distance bin]
    bearing_edges_deg: tuple[float, ...] = (0.0, 180.0)

    @classmethod
    def of(
        cls,
        edges_m: Sequence[float],
        rates: Sequence[Sequence[Sequence[float]]],
        bearing_edges_deg: Sequence[float] | None = None,
    ) -> RateTable:
        """A table from lists (a model file's, or the fitter's): ``rates[state][bearing
        bin][distance bin]``, states in :data:`REGION_STATES` order; one bearing bin without
        ``bearing_edges_deg``."""
        return cls(
            tuple(edges_m),
            tuple(tuple(tuple(row) for row in by_bearing) for by_bearing in rates),
            tuple(bearing_edges_deg) if bearing_edges_deg is not None else (0.0, 180.0),
        )

    @cached_property
    def _table(self) -> npt.NDArray[np.float64]:
        return np.asarray(self.rates, dtype=np.float64)  # (state, bearing bin, distance bin)

    def rates_by_state(
        self, distance_m: npt.ArrayLike, bearing_deg: npt.ArrayLike = 0.0
    ) -> npt.NDArray[np.float64]:
        """Rates of every state (rows, in :data:`REGION_STATES` order) at each place."""
        d = np.asarray(distance_m, dtype=np.float64)
        b = np.abs(np.asarray(bearing_deg, dtype=np.float64))
        if b.shape != d.shape:
            b = np.broadcast_to(b, d.shape)
        bearing_edges, edges = self._edge_arrays
        return self._table[:, _bins(bearing_edges, b), _bins(edges, d)]

    @cached_property
    def _edge_arrays(self) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:
        return _edges(self.bearing_edges_deg), _edges(self.edges_m)

    def rate(
        self, state: str, distance_m: npt.ArrayLike, bearing_deg: npt.ArrayLike = 0.0
    ) -> npt.NDArray[np.float64]:
        return self.rates_by_state(distance_m, bearing_deg)[REGION_STATES.index(state)]

    def rate_at(self, state: str, distance_m: float, bearing_deg: float = 0.0) -> float:
        """:meth:`rate` at one place, as a float."""
        by_bearing = self.rates[REGION_STATES.index(state)]
        return by_bearing[bin_at(self.bearing_edges_deg, abs(bearing_deg))][
            bin_at(self.edges_m, distance_m)
        ]


@dataclass(frozen=True)
class OperatorModel:
    """A scene-processing operator: its rates of positive output and its cost.

    ``tpr`` and ``fpr`` summarise the rates (target present in the region / not); ``rates``
    (calibrated, optional) gives them by region state and distance (module docstring).
    """

    name: str
    tpr: float
    fpr: float
    cost_units: float
    level: str = "class"  # "class" or "instance": see the module docstring
    rates: RateTable | None = None

    def p_positive(
        self, state: str, distance_m: npt.ArrayLike, bearing_deg: npt.ArrayLike = 0.0
    ) -> npt.NDArray[np.float64]:
        """p(positive | region state, distance and bearing of what it holds), vectorized."""
        d = np.asarray(distance_m, dtype=np.float64)
        if self.rates is not None:
            return self.rates.rate(state, d, bearing_deg)
        if state == "target" or (state == "distractor" and self.level == "class"):
            return np.full(d.shape, self.tpr)
        return np.full(d.shape, self.fpr)

    def p_positive_at(self, state: str, distance_m: float, bearing_deg: float = 0.0) -> float:
        """:meth:`p_positive` at one place, as a float (no arrays: the grid backend's call)."""
        if self.rates is not None:
            return self.rates.rate_at(state, distance_m, bearing_deg)
        if state == "target" or (state == "distractor" and self.level == "class"):
            return self.tpr
        return self.fpr

    def p_positive_states(
        self, distance_m: npt.ArrayLike, bearing_deg: npt.ArrayLike = 0.0
    ) -> npt.NDArray[np.float64]:
        """:meth:`p_positive` of every state at once: shape ``(n, 4)``, columns in
        :data:`REGION_STATES` order."""
        if self.rates is not None:
            return self.rates.rates_by_state(distance_m, bearing_deg).T
        return np.stack([self.p_positive(x, distance_m) for x in REGION_STATES], axis=-1)


@dataclass(frozen=True)
class RecogniserModel:
    """Calibrated rates of the recogniser that names non-target objects (module docstring)."""

    edges_m: tuple[float, ...]
    correct: tuple[float, ...]
    confused: tuple[float, ...]
    precision: tuple[float, ...]

    def rates(self, distance_m: float) -> tuple[float, float, float]:
        """``(correct, confused, precision)`` at ``distance_m``."""
        b = bin_at(self.edges_m, distance_m)
        return self.correct[b], self.confused[b], self.precision[b]


@dataclass(frozen=True)
class Resemblance:
    """How often the instance operator, looking for one object, says "yes" to a sibling of
    its class (module docstring): a property of the pair, the same in every view and world."""

    scale: float
    share: float
    rates: tuple[float, ...]
    pairs: Mapping[str, Mapping[str, float]]

    def studio_rate(self, target: str, other: str) -> float:
        """The studio's rate for the pair; a pair it did not measure gets one drawn from the
        measured pairs' distribution by the pair's names (the same draw every time), as the
        labels themselves are drawn from their names."""
        row = self.pairs.get(target)
        if row is not None and other in row:
            return row[other]
        if target == other or not self.rates:
            return 0.0
        u = zlib.crc32(f"{target}\x00{other}".encode()) / 2.0**32
        if u >= self.share:
            return 0.0
        return self.rates[min(int(u / self.share * len(self.rates)), len(self.rates) - 1)]

    def p_positive(self, target: str, other: str, p_target: float) -> float:
        """The operator's rate on a region holding ``other`` where it would fire on
        ``target`` itself at ``p_target``: ``scale * studio_rate * p_target``."""
        return min(1.0, self.scale * self.studio_rate(target, other) * p_target)


@dataclass(frozen=True)
class Visibility:
    """How an operator's rate on the target moves with what a view shows of it (module
    docstring): a log-odds shift per bin of the share seen, another per bin of the label's
    obliqueness (when the model has one), and the objects' boxes."""

    fraction_edges: tuple[float, ...]
    log_odds: Mapping[str, tuple[float, ...]]
    boxes_m: Mapping[str, tuple[tuple[float, float, float], ...]]
    oblique_edges_deg: tuple[float, ...] = ()
    oblique_log_odds: Mapping[str, tuple[float, ...]] = field(default_factory=dict)

    @classmethod
    def of(cls, doc: VisibilityDoc) -> Visibility:
        """The runtime model of a validated ``visibility`` section."""
        return cls(
            tuple(doc.fraction_edges),
            {op: tuple(v) for op, v in doc.log_odds.items()},
            {c: tuple((b[0], b[1], b[2]) for b in bs) for c, bs in doc.boxes_m.items()},
            tuple(doc.oblique_edges_deg or ()),
            {op: tuple(v) for op, v in doc.oblique_log_odds.items()},
        )

    def shift(self, operator: str, fraction: float, oblique_deg: float | None = None) -> float:
        """The log-odds added to ``operator``'s rate on a target ``fraction`` of which is seen,
        its label ``oblique_deg`` off square (no obliqueness term when None)."""
        row = self.log_odds.get(operator)
        out = 0.0 if row is None else row[bin_at(self.fraction_edges, fraction)]
        obl = self.oblique_log_odds.get(operator)
        if obl is not None and oblique_deg is not None:
            out += obl[bin_at(self.oblique_edges_deg, oblique_deg)]
        return out

    def p_positive(
        self, operator: str, p_target: float, fraction: float, oblique_deg: float | None = None
    ) -> float:
        """``p_target`` (the calibrated rate at the view's distance and bearing) with the
        shifts of ``fraction`` and ``oblique_deg`` added to its log-odds."""
        p = min(max(p_target, 1e-6), 1.0 - 1e-6)
        z = math.log(p / (1.0 - p)) + self.shift(operator, fraction, oblique_deg)
        return 1.0 / (1.0 + math.exp(-z))

    def box(self, cls: str, variant: int) -> tuple[float, float, float] | None:
        """Extents ``(x, y, z)`` (m) of ``cls``'s model ``variant``, None for a class the
        table does not hold."""
        boxes = self.boxes_m.get(cls)
        return None if not boxes else boxes[variant % len(boxes)]


@dataclass(frozen=True)
class SPSensing:
    regions: tuple[int, int]
    operators: tuple[OperatorModel, ...]

    @property
    def n_regions(self) -> int:
        return self.regions[0] * self.regions[1]


@dataclass(frozen=True)
class SensingModel:
    camera: CameraModel
    vs: VSSensing
    sp: SPSensing
    source: str = "parametric-default"
    path: str = ""
    recogniser: RecogniserModel | None = None
    resemblance: Resemblance | None = None
    visibility: Visibility | None = None


def load_sensing_model(path_or_name: str = DEFAULT_NAME) -> SensingModel:
    """Read and validate a sensing-model JSON; ``"default"`` is the packaged file.

    Raises :class:`~asppomdp.errors.CalibrationError` naming the file and the key at fault.
    """
    label, text = sensing_model_text(path_or_name)
    return _model_of_text(text, label)


def sensing_model_text(path_or_name: str = DEFAULT_NAME) -> tuple[str, str]:
    """The file a sensing model is read from (as it is named in messages) and its text."""
    if path_or_name == DEFAULT_NAME:
        ref = resources.files("pomdp").joinpath("data", _PACKAGED)
        return f"pomdp/data/{_PACKAGED}", ref.read_text(encoding="utf-8")
    try:
        return str(path_or_name), Path(path_or_name).read_text(encoding="utf-8")
    except OSError as exc:
        raise CalibrationError(
            f"{path_or_name}: cannot read sensing model: {exc.strerror}"
        ) from exc


@lru_cache(maxsize=8)
def _model_of_text(text: str, label: str) -> SensingModel:
    """The model a file's text gives (every mission of a run reads the same file: it is
    parsed and validated once; keyed by the text itself, so an edited file is read anew)."""
    try:
        doc = json.loads(text)
    except json.JSONDecodeError as exc:
        raise CalibrationError(f"{label}: not valid JSON: {exc.msg} (line {exc.lineno})") from exc
    return parse_sensing_model(doc, label)


def parse_sensing_model(doc: Any, label: str = "<sensing model>") -> SensingModel:
    """Validate a decoded sensing-model document (:class:`~asppomdp.sensing_schema.
    SensingDocument`) and build its runtime models; errors name ``label`` and the key."""
    return sensing_model_from(validate_sensing_document(doc, label), label)


def sensing_model_from(doc: SensingDocument, label: str = "") -> SensingModel:
    """The runtime models of a validated document; ``label`` becomes :attr:`SensingModel.path`."""
    c = doc.camera
    camera = CameraModel(
        c.horizontal_fov_deg,
        c.range_m,
        c.width_px,
        c.height_px,
        c.height_m,
        c.pitch_deg,
        c.object_height_m,
    )
    v = doc.vs
    vs = VSSensing(v.p_max, v.mu_m, v.sigma_m, v.sigma_bearing_deg, v.false_positive)
    recogniser = None
    if doc.recogniser is not None:
        r = doc.recogniser
        recogniser = RecogniserModel(
            tuple(r.distance_edges_m), tuple(r.correct), tuple(r.confused), tuple(r.precision)
        )
    resemblance = None
    if doc.resemblance is not None:
        m = doc.resemblance
        resemblance = Resemblance(m.scale, m.share, tuple(sorted(m.rates)), m.pairs)
    visibility = None if doc.visibility is None else Visibility.of(doc.visibility)
    return SensingModel(
        camera,
        vs,
        sp_sensing_from(doc.sp),
        doc.source,
        label,
        recogniser,
        resemblance,
        visibility,
    )


def sp_sensing_from(doc: SPDoc) -> SPSensing:
    """The runtime SP model of a validated ``sp`` section (the fitter builds one on its own)."""
    ops = []
    for name, od in doc.operators.items():
        table = None
        if od.rates is not None:
            assert doc.distance_edges_m is not None  # SPDoc checks it
            table = RateTable.of(doc.distance_edges_m, od.rates.rows(), doc.bearing_edges_deg)
        ops.append(OperatorModel(name, od.tpr, od.fpr, od.cost_units, od.level, table))
    return SPSensing((doc.regions[0], doc.regions[1]), tuple(ops))
