"""Sensing models of both POMDP levels, read from a calibration JSON (DESIGN 6 and 7).

Schema (version 1; extra keys such as ``samples`` or ``fit`` are allowed and ignored)::

    {"version": 1, "source": "...",
     "camera": {"horizontal_fov_deg", "range_m", "width_px", "height_px"},
     "vs": {"p_max", "mu_m", "sigma_m", "sigma_bearing_deg", "false_positive"},
     "sp": {"regions": [rows, cols],
            "operators": {name: {"tpr", "fpr", "cost_units", "level"?}, ...}}}

An operator's optional ``level`` says what it tells apart: ``"class"`` (the default: it fires on
any object of the target's class, so its ``fpr`` should count same-class distractors) or
``"instance"`` (it fires on the target object only).

VS observation function (paper section 3.2: Gaussian in distance, here with bearing as well), for
a cell ``j`` at distance ``d_j`` metres and bearing ``θ_j`` from the camera axis, inside the viewed
set Λ(a)::

    p(D | s_j, a) = max(ε, clip(p_max · exp(-½((d_j − μ)/σ)²) · exp(-½(θ_j/σ_θ)²), 0, 1))

and ``ε`` (the false-positive rate) outside Λ(a). The floor at ``ε`` inside the view keeps a
negative observation from ever raising the belief of the viewed set.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np
import numpy.typing as npt

from asppomdp.errors import CalibrationError

DEFAULT_NAME = "default"
OPERATOR_LEVELS = ("class", "instance")
_PACKAGED = "sensing_default.json"


@dataclass(frozen=True)
class CameraModel:
    horizontal_fov_deg: float
    range_m: float
    width_px: int
    height_px: int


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


@dataclass(frozen=True)
class OperatorModel:
    """A scene-processing operator: rates of positive output given target present / absent."""

    name: str
    tpr: float
    fpr: float
    cost_units: float
    level: str = "class"  # "class" or "instance": see the module docstring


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


def load_sensing_model(path_or_name: str = DEFAULT_NAME) -> SensingModel:
    """Read and validate a sensing-model JSON; ``"default"`` is the packaged file.

    Raises :class:`~asppomdp.errors.CalibrationError` naming the file and the key at fault.
    """
    if path_or_name == DEFAULT_NAME:
        ref = resources.files("pomdp").joinpath("data", _PACKAGED)
        label = f"pomdp/data/{_PACKAGED}"
        text = ref.read_text(encoding="utf-8")
    else:
        label = str(path_or_name)
        try:
            text = Path(path_or_name).read_text(encoding="utf-8")
        except OSError as exc:
            raise CalibrationError(f"{label}: cannot read sensing model: {exc.strerror}") from exc
    try:
        doc = json.loads(text)
    except json.JSONDecodeError as exc:
        raise CalibrationError(f"{label}: not valid JSON: {exc.msg} (line {exc.lineno})") from exc
    return parse_sensing_model(doc, label)


def parse_sensing_model(doc: Any, label: str = "<sensing model>") -> SensingModel:
    """Validate a decoded sensing-model document (see the module docstring for the schema)."""
    v = _Validator(label)
    root = v.obj(doc, "")
    version = root.get("version")
    if version != 1 or isinstance(version, bool):
        v.fail("version", f"expected 1, got {version!r}")
    source = root.get("source", "unknown")
    if not isinstance(source, str):
        v.fail("source", "must be a string")
    cam = v.obj(v.key(root, "camera", ""), "camera")
    camera = CameraModel(
        horizontal_fov_deg=v.num(
            cam, "horizontal_fov_deg", "camera", lo=0.0, hi=360.0, open_lo=True
        ),
        range_m=v.num(cam, "range_m", "camera", lo=0.0, open_lo=True),
        width_px=v.int_(cam, "width_px", "camera"),
        height_px=v.int_(cam, "height_px", "camera"),
    )
    vsd = v.obj(v.key(root, "vs", ""), "vs")
    vs = VSSensing(
        p_max=v.num(vsd, "p_max", "vs", lo=0.0, hi=1.0),
        mu_m=v.num(vsd, "mu_m", "vs"),
        sigma_m=v.num(vsd, "sigma_m", "vs", lo=0.0, open_lo=True),
        sigma_bearing_deg=v.num(vsd, "sigma_bearing_deg", "vs", lo=0.0, open_lo=True),
        false_positive=v.num(vsd, "false_positive", "vs", lo=0.0, hi=1.0),
    )
    spd = v.obj(v.key(root, "sp", ""), "sp")
    regions = v.key(spd, "regions", "sp")
    if (
        not isinstance(regions, list)
        or len(regions) != 2
        or not all(isinstance(x, int) and not isinstance(x, bool) and x > 0 for x in regions)
    ):
        v.fail("sp.regions", f"expected [rows, cols] of positive integers, got {regions!r}")
    ops_doc = v.obj(v.key(spd, "operators", "sp"), "sp.operators")
    if not ops_doc:
        v.fail("sp.operators", "at least one operator is needed")
    ops = []
    for name, od in ops_doc.items():
        where = f"sp.operators.{name}"
        od = v.obj(od, where)
        tpr = v.num(od, "tpr", where, lo=0.0, hi=1.0)
        fpr = v.num(od, "fpr", where, lo=0.0, hi=1.0)
        cost = v.num(od, "cost_units", where, lo=0.0)
        level = od.get("level", "class")
        if level not in OPERATOR_LEVELS:
            v.fail(f"{where}.level", f"expected one of {list(OPERATOR_LEVELS)}, got {level!r}")
        ops.append(OperatorModel(str(name), tpr, fpr, cost, level))
    sp = SPSensing((int(regions[0]), int(regions[1])), tuple(ops))
    return SensingModel(camera, vs, sp, source, label)


class _Validator:
    def __init__(self, label: str) -> None:
        self.label = label

    def fail(self, key: str, message: str) -> None:
        raise CalibrationError(f"{self.label}: {key or '<root>'}: {message}")

    def obj(self, value: Any, where: str) -> dict[str, Any]:
        if not isinstance(value, dict):
            self.fail(where, f"expected an object, got {type(value).__name__}")
        return value

    def key(self, d: dict[str, Any], key: str, where: str) -> Any:
        if key not in d:
            self.fail(f"{where}.{key}" if where else key, "missing")
        return d[key]

    def num(
        self,
        d: dict[str, Any],
        key: str,
        where: str,
        lo: float | None = None,
        hi: float | None = None,
        open_lo: bool = False,
    ) -> float:
        full = f"{where}.{key}"
        x = self.key(d, key, where)
        if isinstance(x, bool) or not isinstance(x, (int, float)) or not math.isfinite(x):
            self.fail(full, f"expected a finite number, got {x!r}")
        if lo is not None and (x < lo or (open_lo and x == lo)):
            self.fail(full, f"must be {'>' if open_lo else '>='} {lo}, got {x}")
        if hi is not None and x > hi:
            self.fail(full, f"must be <= {hi}, got {x}")
        return float(x)

    def int_(self, d: dict[str, Any], key: str, where: str) -> int:
        x = self.key(d, key, where)
        if isinstance(x, bool) or not isinstance(x, int) or x <= 0:
            self.fail(f"{where}.{key}", f"expected a positive integer, got {x!r}")
        return int(x)
