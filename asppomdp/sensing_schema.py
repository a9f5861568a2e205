"""The sensing-model JSON (DESIGN 6 and 7): one pydantic model, written and read.

Calibration builds a :class:`SensingDocument` and dumps it (:func:`bt.calibration.fit.model.
fit_sensing_model`, written to disk by :mod:`bt.calibration.pipeline`); :func:`pomdp.sensing.
load_sensing_model` validates a file with it and builds the runtime models from it. What the
numbers mean is in :mod:`pomdp.sensing`'s docstring. Schema (versions 1 and 2)::

    {"version": 2, "source": "...",
     "camera": {"horizontal_fov_deg", "range_m", "width_px", "height_px",
                "height_m"?, "pitch_deg"?, "object_height_m"?},
     "vs": {"p_max", "mu_m", "sigma_m", "sigma_bearing_deg", "false_positive"},
     "sp": {"regions": [rows, cols],
            "distance_edges_m"?: [e0, e1, ..., en], "bearing_edges_deg"?: [b0, ..., bm],
            "operators": {name: {"tpr", "fpr", "cost_units", "level"?,
                                 "rates"?: {"target": [n] or [m][n], "distractor": ...,
                                            "other": ..., "empty": ...}}, ...}},
     "recogniser"?: {"distance_edges_m": [...], "correct": [n], "confused": [n],
                     "precision": [n]},
     "resemblance"?: {"method"?, "scale", "share", "rates": [...],
                      "pairs": {target: {other: rate}}},
     "visibility"?: {"method"?, "fraction_edges": [0, ..., 1], "log_odds": {op: [n]},
                     "boxes_m": {cls: [[x, y, z], ...]}, "views"?},
     "fit"?: {...}, "heldout"?: {...}}

``fit`` and ``heldout`` are calibration's report (kept, never read); other unknown keys are
ignored. Numbers are JSON numbers (a boolean or a string is refused), finite; counts are
integers. Bad input raises :class:`~asppomdp.errors.CalibrationError` naming the file and the
key (``sp.operators.colour.rates.target[1]``).
"""

from __future__ import annotations

import itertools
from typing import Annotated, Any, Literal, get_args

from pydantic import (
    AfterValidator,
    BaseModel,
    ConfigDict,
    Discriminator,
    Field,
    Strict,
    Tag,
    ValidationError,
    model_validator,
)

from asppomdp.errors import CalibrationError, dotted_key

Level = Literal["class", "instance"]
OPERATOR_LEVELS: tuple[str, ...] = get_args(Level)
REGION_STATES = ("target", "distractor", "other", "empty")  # what an image region holds
VERSIONS = (1, 2)
DEFAULT_CAMERA_HEIGHT_M = 0.485  # the robot's URDF
DEFAULT_CAMERA_PITCH_DEG = 15.0  # downwards
DEFAULT_OBJECT_HEIGHT_M = 0.1

Number = Annotated[float, Strict()]  # an int is read as a float; a bool or a string is not
Positive = Annotated[float, Strict(), Field(gt=0.0)]
NonNegative = Annotated[float, Strict(), Field(ge=0.0)]
Probability = Annotated[float, Strict(), Field(ge=0.0, le=1.0)]
Count = Annotated[int, Strict(), Field(gt=0)]


class KeyedValueError(ValueError):
    """A cross-field check that failed at ``key`` (relative to the model that raised it)."""

    def __init__(self, key: str, message: str) -> None:
        super().__init__(message)
        self.key = key


def _increasing(edges: list[float]) -> list[float]:
    if len(edges) < 2 or edges[0] < 0 or any(a >= b for a, b in itertools.pairwise(edges)):
        raise ValueError(f"expected at least two increasing distances >= 0, got {edges!r}")
    return edges


BinEdges = Annotated[list[Number], AfterValidator(_increasing)]
RateRow = list[Probability]  # one rate per distance bin

# A state's rates are one row of distance bins, or (with ``bearing_edges_deg``) one row per
# bearing bin. The tags name the two shapes in pydantic's error locations, where
# :func:`_key` drops them.
_BY_DISTANCE, _BY_BEARING = "<by distance>", "<by bearing>"


def _rates_shape(value: Any) -> str:
    nested = isinstance(value, list | tuple) and bool(value) and isinstance(value[0], list | tuple)
    return _BY_BEARING if nested else _BY_DISTANCE


StateRates = Annotated[
    Annotated[RateRow, Tag(_BY_DISTANCE)] | Annotated[list[RateRow], Tag(_BY_BEARING)],
    Discriminator(_rates_shape),
]


class _Section(BaseModel):
    model_config = ConfigDict(extra="ignore", frozen=True, allow_inf_nan=False)


class CameraDoc(_Section):
    horizontal_fov_deg: Annotated[float, Strict(), Field(gt=0.0, le=360.0)]
    range_m: Positive
    width_px: Count
    height_px: Count
    height_m: Positive = DEFAULT_CAMERA_HEIGHT_M
    pitch_deg: Annotated[float, Strict(), Field(ge=-89.0, le=89.0)] = DEFAULT_CAMERA_PITCH_DEG
    object_height_m: NonNegative = DEFAULT_OBJECT_HEIGHT_M


class VSDoc(_Section):
    p_max: Probability
    mu_m: Number
    sigma_m: Positive
    sigma_bearing_deg: Positive
    false_positive: Probability


class RatesDoc(_Section):
    target: StateRates
    distractor: StateRates
    other: StateRates
    empty: StateRates

    def by_state(self) -> tuple[list[float] | list[list[float]], ...]:
        """The four states' rates in :data:`REGION_STATES` order, as given."""
        return (self.target, self.distractor, self.other, self.empty)

    def rows(self) -> tuple[list[list[float]], ...]:
        """The four states' rates as rows of distance bins, one row a bearing bin (a single
        row without bearing bins)."""
        return tuple(_rows(x) for x in self.by_state())


def _rows(rates: list[float] | list[list[float]]) -> list[list[float]]:
    if _rates_shape(rates) == _BY_BEARING:
        return [row for row in rates if isinstance(row, list)]
    return [[x for x in rates if not isinstance(x, list)]]


class OperatorDoc(_Section):
    tpr: Probability
    fpr: Probability
    cost_units: NonNegative
    level: Level = "class"
    rates: RatesDoc | None = None


class SPDoc(_Section):
    regions: tuple[Count, Count]
    distance_edges_m: BinEdges | None = None
    bearing_edges_deg: BinEdges | None = None
    operators: dict[str, OperatorDoc]

    @model_validator(mode="after")
    def _rates_fit_the_bins(self) -> SPDoc:
        if not self.operators:
            raise KeyedValueError("operators", "at least one operator is needed")
        for name, op in self.operators.items():
            if op.rates is None:
                continue
            where = f"operators.{name}.rates"
            if self.distance_edges_m is None:
                raise KeyedValueError(where, "needs sp.distance_edges_m")
            n_d = len(self.distance_edges_m) - 1
            n_b = None if self.bearing_edges_deg is None else len(self.bearing_edges_deg) - 1
            for state, raw in zip(REGION_STATES, op.rates.by_state()):
                key = f"{where}.{state}"
                nested = _rates_shape(raw) == _BY_BEARING
                if n_b is None and nested:
                    raise KeyedValueError(key, f"expected {n_d} probabilities, got rows")
                if n_b is None and len(raw) != n_d:
                    raise KeyedValueError(key, _count(n_d, "probabilities", len(raw)))
                if n_b is not None and not (nested and len(raw) == n_b):
                    raise KeyedValueError(
                        key, f"expected {n_b} rows (bearing bins) of {n_d} probabilities"
                    )
                for i, row in enumerate(_rows(raw) if nested else ()):
                    if len(row) != n_d:
                        raise KeyedValueError(f"{key}[{i}]", _count(n_d, "probabilities", len(row)))
        return self


class RecogniserDoc(_Section):
    distance_edges_m: BinEdges
    correct: list[Probability]
    confused: list[Probability]
    precision: list[Probability]

    @model_validator(mode="after")
    def _one_rate_a_bin(self) -> RecogniserDoc:
        n = len(self.distance_edges_m) - 1
        for key in ("correct", "confused", "precision"):
            got = len(getattr(self, key))
            if got != n:
                raise KeyedValueError(key, _count(n, "probabilities", got))
        return self


class ResemblanceDoc(_Section):
    """How often the instance operator, looking for ``target``, says "yes" to ``other``, a
    sibling of its class (:mod:`pomdp.sensing`'s docstring): ``pairs[target][other]`` as the
    studio measured it, ``scale`` turning it into a mission view's rate, and, for a pair the
    table does not hold, the share of measured pairs that resemble at all and their rates."""

    method: Annotated[str, Strict()] = ""
    scale: Probability
    share: Probability
    rates: list[Probability]
    pairs: dict[str, dict[str, Probability]]


class VisibilityDoc(_Section):
    """How the operators' answers on the target change with the share of it in view
    (:mod:`pomdp.sensing`'s docstring): ``log_odds[op][b]`` is added to the log-odds of the
    operator's calibrated rate on the target when the share seen falls in bin ``b`` of
    ``fraction_edges`` (the last bin holds 1); ``oblique_log_odds[op][b]``, optional, is
    added as well when the label's obliqueness (degrees, 0 to 45) falls in bin ``b`` of
    ``oblique_edges_deg``; ``boxes_m[cls]`` are each model variant's extents ``[x, y, z]``
    (m), to stand objects where they stand."""

    method: Annotated[str, Strict()] = ""
    fraction_edges: BinEdges
    log_odds: dict[str, list[Number]]
    boxes_m: dict[str, list[tuple[Positive, Positive, Positive]]]
    views: Annotated[int, Strict(), Field(ge=0)] = 0
    oblique_edges_deg: BinEdges | None = None
    oblique_log_odds: dict[str, list[Number]] = {}

    @model_validator(mode="after")
    def _one_shift_a_bin(self) -> VisibilityDoc:
        edges = self.fraction_edges
        if len(edges) < 2 or edges[0] != 0.0 or edges[-1] < 1.0:
            raise KeyedValueError("fraction_edges", "expected edges from 0 to at least 1")
        n = len(edges) - 1
        for op, shifts in self.log_odds.items():
            if len(shifts) != n:
                got = len(shifts)
                raise KeyedValueError(
                    f"log_odds.{op}", f"expected {n} numbers (one a fraction bin), got {got}"
                )
        for cls, boxes in self.boxes_m.items():
            if not boxes:
                raise KeyedValueError(f"boxes_m.{cls}", "expected at least one variant's box")
        obl = self.oblique_edges_deg
        if obl is None:
            if self.oblique_log_odds:
                raise KeyedValueError("oblique_edges_deg", "oblique_log_odds needs its edges")
            return self
        if len(obl) < 2 or obl[0] != 0.0 or obl[-1] < 45.0:
            raise KeyedValueError("oblique_edges_deg", "expected edges from 0 to at least 45")
        for op, shifts in self.oblique_log_odds.items():
            if len(shifts) != len(obl) - 1:
                raise KeyedValueError(
                    f"oblique_log_odds.{op}",
                    f"expected {len(obl) - 1} numbers (one an obliqueness bin), got {len(shifts)}",
                )
        return self


def _count(n: int, what: str, got: int) -> str:
    return f"expected {n} {what} (one a distance bin), got {got}"


def _known_version(v: int) -> int:
    if v not in VERSIONS:
        raise ValueError(f"expected 1 or 2, got {v!r}")
    return v


class SensingDocument(_Section):
    """The whole file. Build it to write one (:meth:`document`), validate a file with
    :func:`validate_sensing_document`."""

    version: Annotated[int, Strict(), AfterValidator(_known_version)]
    source: Annotated[str, Strict()] = "unknown"
    camera: CameraDoc
    vs: VSDoc
    sp: SPDoc
    recogniser: RecogniserDoc | None = None
    resemblance: ResemblanceDoc | None = None
    visibility: VisibilityDoc | None = None
    fit: dict[str, Any] | None = None  # how calibration fitted it: reported, never read
    heldout: dict[str, Any] | None = None  # calibration's held-out check: reported, never read

    def document(self) -> dict[str, Any]:
        """The JSON document: the keys that were given, in the schema's order."""
        return self.model_dump(mode="json", exclude_unset=True)


def validate_sensing_document(doc: Any, label: str = "<sensing model>") -> SensingDocument:
    """Validate a decoded sensing-model document; errors name ``label`` and the key."""
    try:
        return SensingDocument.model_validate(doc)
    except ValidationError as exc:
        raise CalibrationError(f"{label}: {describe(exc)}") from None


def describe(exc: ValidationError) -> str:
    """``key: message`` for the first error of a sensing-model validation."""
    err = exc.errors()[0]
    key = _key(err["loc"])
    cause = err.get("ctx", {}).get("error")
    if isinstance(cause, KeyedValueError):
        key = f"{key}.{cause.key}" if key != "<root>" else cause.key
    return f"{key}: {_message(err)}"


def _key(loc: tuple[int | str, ...]) -> str:
    return dotted_key(tuple(p for p in loc if p not in (_BY_DISTANCE, _BY_BEARING)))


def _message(err: Any) -> str:
    if err["type"] == "missing":
        return "missing"
    cause = err.get("ctx", {}).get("error")
    if err["type"] == "value_error" and cause is not None:
        return str(cause)
    value = err.get("input")
    if err["type"] in ("model_type", "dict_type"):
        return f"expected an object, got {type(value).__name__}"
    shown = repr(value)
    return f"{err['msg']}, got {shown}" if len(shown) <= 60 else str(err["msg"])


__all__ = [
    "OPERATOR_LEVELS",
    "REGION_STATES",
    "CameraDoc",
    "OperatorDoc",
    "RatesDoc",
    "RecogniserDoc",
    "SPDoc",
    "SensingDocument",
    "VSDoc",
    "VisibilityDoc",
    "validate_sensing_document",
]
