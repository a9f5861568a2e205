"""Calibration, orchestrated (DESIGN 7): views drawn like a mission's, recorded, then fitted.

For each of ``worlds`` world seeds spawned from the run's seed (``numpy.random.SeedSequence``),
the generator draws an office (:func:`robot.scenario.worlds.build_world`, the bundled scenario by
default); the VS action set is the one missions plan over (the *true* floor plan's search grid,
closed doors occluding, and :class:`pomdp.vs_pomdp.VSPomdp` with the packaged sensing model).
Each view stands on an action's viewpoint cell, facing its target cell. The view's target is,
with probability 0.5, an object whose cell is in the action's viewed set Λ(a) (so positives are
common; the action is drawn uniformly among those whose Λ(a) holds an object); with probability
0.2, an object out of view whose class has a sibling in view (the scenes where class-level
operators mislead; the action drawn among those where this can happen); with probability
0.15, a name (present out of view, or the class's absent target) that an object in view
resembles (the scenes where the instance operator misleads: its studio rate on the pair is
above 0, :mod:`bt.calibration.rigs.resemblance`, measured first for every name the worlds give a
class); otherwise any object, the action drawn uniformly among all. A case no action allows
falls back to the last.
:func:`bt.calibration.rigs.views.record_views` renders and records;
:func:`bt.calibration.fit.model.fit_sensing_model` fits, holding out the last quarter of the worlds.
The same seed gives the same JSON file (timings are kept out of the fit's input).
"""

from __future__ import annotations

import gzip
import json
import sys
import time
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
import numpy.typing as npt
from scipy import sparse

from asppomdp.errors import AspPomdpError
from asppomdp.jsonio import json_lines
from asppomdp.sensing_schema import CameraDoc
from bt.calibration.fit.model import OBLIQUE_KEY, RESEMBLING_CASE, VISIBLE_KEY, studio_pairs
from bt.calibration.rigs.views import ViewSpec, record_views, without_timing
from bt.mission import search_grid
from pomdp.sensing import load_sensing_model
from pomdp.vs_pomdp import VSPomdp
from robot.bullet.camera import CameraConfig
from robot.scenario.load import Scenario, generated_name, load_scenario
from robot.scenario.worlds import build_world
from robot.world import PlacedObject, World

DEFAULT_WORLDS = 8
DEFAULT_VIEWS_PER_WORLD = 150
P_TARGET_IN_VIEW = 0.5
P_SIBLING_ONLY = 0.2
P_RESEMBLING = 0.15
MISSION_SEED_BASE = 100_000  # missions' looks: seeds no experiment or benchmark uses
RECORDS_SUFFIX = ".records.jsonl"
RESEMBLANCE_KEY = "resemblance_records"  # the records' meta line carries the studio's pairs

Progress = Callable[[int, int], None]


def world_seeds(seed: int, worlds: int) -> list[int]:
    """``worlds`` independent 63-bit world seeds spawned from ``seed``."""
    kids = np.random.SeedSequence(seed).spawn(worlds)
    return [int(k.generate_state(1, np.uint64)[0] >> np.uint64(1)) for k in kids]


def _view_matrix(vs: VSPomdp) -> sparse.csr_matrix:
    """Actions × states: 1 where the state is in the action's Λ(a)."""
    acts = vs.actions
    rows = np.repeat(np.arange(acts.n_actions), np.diff(acts.indptr))
    return sparse.csr_matrix(
        (np.ones(rows.size), (rows, acts.cols)), shape=(acts.n_actions, vs.grid.n_states)
    )


def _eligible_actions(
    vs: VSPomdp, view: sparse.csr_matrix, obj_state: np.ndarray, obj_cls: list[str]
) -> dict[str, Any]:
    """Per case, the actions it may draw: ``in_view`` those whose Λ(a) holds an object,
    ``sibling_only`` those whose Λ(a) holds an object of a class with a member out of it;
    ``view`` is :func:`_view_matrix`'s."""
    acts, n = vs.actions, vs.grid.n_states
    on_states = obj_state >= 0
    any_obj = np.bincount(obj_state[on_states], minlength=n).astype(np.float64)
    sib = np.zeros(acts.n_actions, dtype=bool)
    for cls in sorted(set(obj_cls)):
        of_cls = on_states & np.array([c == cls for c in obj_cls])
        count = view @ np.bincount(obj_state[of_cls], minlength=n).astype(np.float64)
        sib |= (count > 0) & (count < sum(c == cls for c in obj_cls))
    return {
        "in_view": np.flatnonzero(view @ any_obj > 0),
        "sibling_only": np.flatnonzero(sib),
        "any": np.arange(acts.n_actions),
    }


def class_names(scenario: Scenario, worlds: Sequence[World]) -> dict[str, list[str]]:
    """Per primary class, the names ``worlds`` give its objects and the name its absent
    target takes (:func:`robot.scenario.worlds.build_world`'s rule)."""
    out: dict[str, set[str]] = {c: set() for c in scenario.hierarchy.primary}
    for world in worlds:
        names = {o.name for o in world.objects}
        for o in world.objects:
            out.setdefault(o.cls, set()).add(o.name)
        for cls in scenario.hierarchy.primary:
            n = 1 + sum(1 for o in world.objects if o.cls == cls)
            while generated_name(cls, n) in names:
                n += 1
            out[cls].add(generated_name(cls, n))
    return {c: sorted(v) for c, v in sorted(out.items()) if v}


def _resembling(
    objects: Sequence[PlacedObject],
    names: Mapping[str, Sequence[str]],
    pairs: Mapping[str, Mapping[str, float]],
) -> list[list[str]]:
    """Per object, the names of its class that resemble it (studio rate above 0)."""
    return [
        [t for t in names.get(o.cls, ()) if t != o.name and pairs.get(t, {}).get(o.name, 0.0) > 0]
        for o in objects
    ]


def draw_views(
    world: World,
    vs: VSPomdp,
    n_views: int,
    rng: np.random.Generator,
    names: Mapping[str, Sequence[str]] | None = None,
    pairs: Mapping[str, Mapping[str, float]] | None = None,
) -> tuple[list[ViewSpec], list[dict[str, Any]]]:
    """``n_views`` views drawn as the module docstring says, and per view what the VS action
    says of it (``action``, ``case`` drawn, ``target_in_action_view``). ``names`` (per class)
    and ``pairs`` (studio rates, ``pairs[target][other]``) enable the ``resembling`` case.

    A case is drawn first, then an action uniformly among those where the case can happen
    (any action for ``any``), then the target uniformly among the case's candidates."""
    acts, grid = vs.actions, vs.grid
    if acts.n_actions == 0:
        raise AspPomdpError("calibrate: the scenario's floor plan has no VS action")
    objects = list(world.objects)
    if not objects:
        raise AspPomdpError("calibrate: the scenario's world has no object to look for")
    state_cells = np.asarray(grid.state_cells, dtype=np.int64)
    obj_state = np.array(
        [int(grid.state_of_cell[o.cell]) if grid.state_mask[o.cell] else -1 for o in objects],
        dtype=np.int64,
    )
    view = _view_matrix(vs)
    eligible = _eligible_actions(vs, view, obj_state, [o.cls for o in objects])
    resembling = _resembling(objects, names or {}, pairs or {})
    eligible[RESEMBLING_CASE] = _resembling_actions(vs, view, objects, obj_state, resembling)
    views, extra = [], []
    for _ in range(n_views):
        u = float(rng.random())
        case = "any"
        if u < P_TARGET_IN_VIEW:
            case = "in_view"
        elif u < P_TARGET_IN_VIEW + P_SIBLING_ONLY:
            case = "sibling_only"
        elif u < P_TARGET_IN_VIEW + P_SIBLING_ONLY + P_RESEMBLING:
            case = RESEMBLING_CASE
        if eligible[case].size == 0:
            case = "any"
        k = int(eligible[case][int(rng.integers(eligible[case].size))])
        a = acts.action(k)
        in_view = np.isin(obj_state, acts.view_states(k)) & (obj_state >= 0)
        if case == RESEMBLING_CASE:
            named = _resembling_names(objects, in_view, resembling)
            t_name, t_cls = named[int(rng.integers(len(named)))]
            views.append(ViewSpec(a.viewpoint_cell, a.target_cell, t_name, t_cls, state_cells))
            extra.append({"action": k, "case": case, "target_in_action_view": False})
            continue
        if case == "in_view":
            cands = [int(i) for i in np.flatnonzero(in_view)]
        elif case == "sibling_only":
            classes = {objects[i].cls for i in np.flatnonzero(in_view)}
            cands = [i for i, o in enumerate(objects) if o.cls in classes and not in_view[i]]
        else:
            cands = list(range(len(objects)))
        i = cands[int(rng.integers(len(cands)))]
        target = objects[i]
        views.append(
            ViewSpec(a.viewpoint_cell, a.target_cell, target.name, target.cls, state_cells)
        )
        extra.append({"action": k, "case": case, "target_in_action_view": bool(in_view[i])})
    return views, extra


def _resembling_names(
    objects: Sequence[PlacedObject],
    in_view: npt.NDArray[np.bool_],
    resembling: Sequence[Sequence[str]],
) -> list[tuple[str, str]]:
    """The ``(name, class)`` targets out of view that an object in view resembles."""
    idx = [int(i) for i in np.flatnonzero(in_view)]
    shown = {objects[i].name for i in idx}
    return sorted({(t, objects[i].cls) for i in idx for t in resembling[i] if t not in shown})


def _resembling_actions(
    vs: VSPomdp,
    view: sparse.csr_matrix,
    objects: Sequence[PlacedObject],
    obj_state: npt.NDArray[np.int64],
    resembling: Sequence[Sequence[str]],
) -> npt.NDArray[np.int64]:
    """The actions whose Λ(a) holds an object that a name out of it resembles."""
    acts = vs.actions
    held = (obj_state >= 0) & np.array([bool(r) for r in resembling], dtype=bool)
    if not held.any():
        return np.zeros(0, dtype=np.int64)
    # only actions that see a resembled object can qualify; then the names must lie out of view
    seen = view @ np.bincount(obj_state[held], minlength=vs.grid.n_states)
    out = []
    for k in np.flatnonzero(seen > 0):
        in_view = np.isin(obj_state, acts.view_states(int(k))) & (obj_state >= 0)
        if _resembling_names(objects, in_view, resembling):
            out.append(int(k))
    return np.asarray(out, dtype=np.int64)


def collect_resemblance(
    seed: int,
    worlds: int,
    scenario: str = "office",
    progress: Progress | None = None,
    jobs: int = 1,
) -> list[dict[str, Any]]:
    """The studio's resemblance records (:func:`bt.calibration.rigs.resemblance.
    resemblance_records`) for every name the calibration's worlds give a class."""
    from bt.calibration.rigs.resemblance import resemblance_records

    scen = load_scenario(scenario)
    built = [
        build_world(scen, np.random.default_rng(s), knowledge_fraction=0.0)
        for s in world_seeds(seed, worlds)
    ]
    return resemblance_records(class_names(scen, built), CameraConfig(), progress, jobs)


def collect_records(
    seed: int,
    worlds: int,
    views_per_world: int,
    scenario: str = "office",
    progress: Progress | None = None,
    pair_records: Sequence[Mapping[str, Any]] = (),
) -> list[dict[str, Any]]:
    """Render and record ``worlds * views_per_world`` views; ``progress(done, total)``.
    ``pair_records`` (:func:`collect_resemblance`) enable the ``resembling`` case."""
    scen = load_scenario(scenario)
    sensing = load_sensing_model()
    total = worlds * views_per_world
    pairs = studio_pairs(pair_records)
    names: dict[str, set[str]] = {}
    for r in pair_records:
        names.setdefault(str(r["cls"]), set()).update((str(r["target"]), str(r["other"])))
    by_class = {c: sorted(v) for c, v in names.items()}
    out: list[dict[str, Any]] = []
    for w, wseed in enumerate(world_seeds(seed, worlds)):
        rng = np.random.default_rng(wseed)
        world = build_world(scen, rng, knowledge_fraction=0.0)
        plan = world.floorplan
        vs = VSPomdp(search_grid(plan, plan.opaque), sensing)
        views, extra = draw_views(world, vs, views_per_world, rng, by_class, pairs)
        done = len(out)

        def tick(i: int, _n: int, done: int = done) -> None:
            if progress is not None:
                progress(done + i, total)

        recs = record_views(world, views, CameraConfig(), tick, world_seed=wseed)
        for rec, more in zip(recs, extra):
            rec["world"] = w
            rec.update(more)
        out.extend(recs)
    return out


def split_by_world(
    records: list[dict[str, Any]], heldout_fraction: float = 0.25
) -> tuple[list[dict[str, Any]], list[dict[str, Any]], list[int]]:
    """Train and held-out records: the last ``heldout_fraction`` of the worlds (at least one
    when there are two or more) are held out. Returns the held-out world indices too."""
    ids = sorted({int(r["world"]) for r in records})
    n_out = round(len(ids) * heldout_fraction)
    if len(ids) >= 2 and heldout_fraction > 0:
        n_out = min(max(1, n_out), len(ids) - 1)
    held = set(ids[len(ids) - n_out :]) if n_out else set()
    train = [r for r in records if int(r["world"]) not in held]
    heldout = [r for r in records if int(r["world"]) in held]
    return train, heldout, sorted(held)


def records_path(out: Path) -> Path:
    return out.with_suffix(RECORDS_SUFFIX)


def write_records(path: Path, records: list[dict[str, Any]], meta: dict[str, Any]) -> None:
    """JSONL: a first line ``{"meta": ...}``, then one record a line."""
    path.parent.mkdir(parents=True, exist_ok=True)
    with path.open("w", encoding="utf-8") as f:
        f.write(json.dumps({"meta": meta}) + "\n")
        for r in records:
            f.write(json.dumps(r) + "\n")


def read_records(path: Path) -> tuple[list[dict[str, Any]], dict[str, Any]]:
    """Records and meta from :func:`write_records`'s JSONL, or a gzipped copy of it
    (``.gz``, as the shipped model's records are kept); the meta line is optional."""
    try:
        if path.suffix == ".gz":
            with gzip.open(path, "rt", encoding="utf-8") as fh:
                lines = fh.read().splitlines()
        else:
            lines = path.read_text(encoding="utf-8").splitlines()
    except gzip.BadGzipFile:
        raise AspPomdpError(f"--records: {path}: not gzip-compressed (named .gz)") from None
    except EOFError:
        raise AspPomdpError(f"--records: {path}: the gzip stream is cut off") from None
    except UnicodeDecodeError as exc:
        raise AspPomdpError(
            f"--records: {path}: not UTF-8 text (byte {exc.start + 1}): not a records file"
        ) from None
    except IsADirectoryError:
        raise AspPomdpError(f"--records: {path} is a folder; name a .records.jsonl") from None
    except OSError as exc:
        raise AspPomdpError(f"--records: cannot read {path}: {exc.strerror or exc}") from None
    meta: dict[str, Any] = {}
    records = []
    for i, doc in json_lines(lines, f"--records: {path}"):
        if not isinstance(doc, dict):
            raise AspPomdpError(f"--records: {path}: line {i}: not a JSON object")
        if "meta" in doc and len(doc) == 1:
            if not isinstance(doc["meta"], dict):
                raise AspPomdpError(f"--records: {path}: line {i}: 'meta' is not an object")
            meta = dict(doc["meta"])
        elif "regions" in doc and "world" in doc:
            why = _record_fault(doc)
            if why is not None:
                raise AspPomdpError(f"--records: {path}: line {i}: {why}")
            records.append(doc)
        else:
            raise AspPomdpError(f"--records: {path}: line {i}: not a calibration record")
    if not records:
        raise AspPomdpError(f"--records: {path}: no calibration records")
    return records, meta


def _record_fault(doc: dict[str, Any]) -> str | None:
    """What makes a view record unfit for the fit (a key of the wrong type), or None."""
    world = doc["world"]
    if isinstance(world, bool) or not isinstance(world, int):
        return "'world' is not a whole number"
    regions = doc["regions"]
    if not isinstance(regions, list) or not all(isinstance(r, dict) for r in regions):
        return "'regions' is not a list of objects"
    for k, reg in enumerate(regions):
        if not isinstance(reg.get("state"), str):
            return f"regions[{k}].state is not a name"
        ops = reg.get("ops")
        if not isinstance(ops, dict) or not all(isinstance(v, bool) for v in ops.values()):
            return f"regions[{k}].ops is not an object of operators to true/false"
        for key in ("distance_m", "cells_distance_m"):
            v = reg.get(key)
            if v is not None and (isinstance(v, bool) or not isinstance(v, (int, float))):
                return f"regions[{k}].{key} is not a number or null"
    return None


def timing_summary(records: list[dict[str, Any]]) -> dict[str, float]:
    """Mean milliseconds per view of rendering, the operators and recognition."""
    keys = ("render_ms", "ops_ms", "recognise_ms")
    rows = [r["timing"] for r in records if "timing" in r]
    return (
        {k: round(float(np.mean([t.get(k, 0.0) for t in rows])), 2) for k in keys} if rows else {}
    )


def stderr_progress(quiet: bool, label: str = "views") -> Progress:
    """A callback printing ``calibrate: i/n views`` on stderr every 5%."""
    last = [-1]

    def report(i: int, n: int) -> None:
        step = max(1, n // 20)
        if quiet or (i % step and i != n) or i == last[0]:
            return
        last[0] = i
        print(f"calibrate: {i}/{n} {label}", file=sys.stderr, flush=True)

    return report


def add_visibility(
    records: list[dict[str, Any]], meta: dict[str, Any], oblique: bool = False
) -> None:
    """Give each view of the target the share of it in view (``target_visible_fraction``)
    and, with ``oblique``, its label's obliqueness (``target_oblique_deg``, which the fit then
    models as well), from :mod:`robot.occlusion` (the
    camera on the viewpoint cell's centre facing the look-at cell's, as the grid's views are,
    the objects' boxes where PyBullet stands them), and ``meta`` the model boxes (``boxes_m``)
    of the classes the worlds hold. The worlds are rebuilt from the records' world seeds (the
    generator is deterministic in them); records without a world seed, or a meta without its
    scenario, are left as they are."""
    from robot.bullet.models import VARIANTS, make_model
    from robot.occlusion import Camera, object_boxes, target_view

    name = meta.get("scenario")
    cam = meta.get("camera") or {}
    if not name or name == "unknown" or "width_px" not in cam:
        return
    scen = load_scenario(name)
    camera = CameraDoc.model_validate(cam)  # height and pitch default as the model's do
    extents: dict[str, list[tuple[float, float, float]]] = {}

    def box(cls: str, variant: int) -> tuple[float, float, float]:
        if cls not in extents:
            extents[cls] = [make_model(cls, v).box_extents_m for v in range(VARIANTS)]
        return extents[cls][variant]

    worlds: dict[int, tuple[World, dict[str, Any]]] = {}
    for rec in records:
        ws = rec.get("world_seed")
        if ws is None or not rec.get("target_present") or int(rec.get("target_region", -1)) < 0:
            continue
        if ws not in worlds:
            world = build_world(scen, np.random.default_rng(ws), knowledge_fraction=0.0)
            worlds[ws] = (world, object_boxes(world.objects, world.floorplan, box))
        world, boxes = worlds[ws]
        view = Camera.facing_cell(
            world.floorplan, tuple(rec["viewpoint"]), tuple(rec["look_at"]), camera
        )
        seen = target_view(view, boxes, rec["target"])
        if seen is not None:
            rec[VISIBLE_KEY] = round(seen.share, 4)
            if oblique:
                rec[OBLIQUE_KEY] = round(seen.oblique_deg, 3)
    if extents:
        meta["boxes_m"] = {c: [[round(x, 4) for x in b] for b in bs] for c, bs in extents.items()}


def fit_and_write(
    out: Path,
    records: list[dict[str, Any]],
    meta: dict[str, Any],
    heldout_fraction: float = 0.25,
    plot: bool = True,
    oblique: bool = False,
) -> dict[str, Any]:
    """Fit with :mod:`bt.calibration.fit.model`; write the JSON (and the PNG beside it). With
    ``oblique`` the visibility section models the label's obliqueness too
    (:func:`add_visibility`)."""
    from bt.calibration.fit.model import fit_sensing_model, write_plots

    clean = [without_timing(r) for r in records]
    meta = dict(meta)
    add_visibility(clean, meta, oblique)
    train, heldout, held = split_by_world(clean, heldout_fraction)
    if not train:
        raise AspPomdpError("calibrate: no training records (more worlds are needed)")
    pair_records = meta.get(RESEMBLANCE_KEY) or []
    meta = {k: v for k, v in meta.items() if k != RESEMBLANCE_KEY}
    meta = {**meta, "heldout_fraction": heldout_fraction, "heldout_worlds": held}
    try:
        doc = fit_sensing_model(train, heldout, meta, pair_records)
    except ValueError as exc:  # too few views of some kind: the user asked for too few
        raise AspPomdpError(f"{exc}; render more views (--samples, --worlds)") from exc
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(json.dumps(doc, indent=1) + "\n", encoding="utf-8")
    if plot:
        write_plots(doc, clean, out.with_suffix(".png"))
    return doc


def calibration_meta(
    seed: int,
    worlds: int,
    views_per_world: int,
    scenario: str,
    camera: CameraConfig,
    records: list[dict[str, Any]] | None = None,
) -> dict[str, Any]:
    """What the fitter is told besides the records: the run, and the camera as rendered (its
    height and downward pitch measured on the rig, the cell-projection height of the scene)."""
    from robot.bullet.scene import SceneConfig
    from robot.vision.operators import OPERATORS

    rig = (records or [{}])[0].get("camera", {})

    return {
        "source": (
            f"calibrate scenario={scenario} seed={seed} worlds={worlds} "
            f"views_per_world={views_per_world}"
        ),
        "scenario": scenario,
        "seed": seed,
        "worlds": worlds,
        "views_per_world": views_per_world,
        "world_seeds": world_seeds(seed, worlds),
        "camera": {
            "horizontal_fov_deg": camera.horizontal_fov_deg,
            "range_m": camera.range_m,
            "width_px": camera.width_px,
            "height_px": camera.height_px,
            **{k: rig[k] for k in ("height_m", "pitch_deg") if k in rig},
            "object_height_m": SceneConfig().object_height_m,
        },
        "regions": list(SceneConfig().regions_shape),
        "operators": list(OPERATORS),
    }


def calibrate(
    out: Path,
    seed: int = 0,
    worlds: int = DEFAULT_WORLDS,
    views_per_world: int = DEFAULT_VIEWS_PER_WORLD,
    heldout_fraction: float = 0.25,
    plot: bool = True,
    quiet: bool = False,
    scenario: str = "office",
    jobs: int = 1,
    resemblance: bool = True,
    mission_looks: int = 0,
    oblique: bool = False,
) -> dict[str, Any]:
    """Render, record and fit; write ``out`` (JSON, indent 1), its PNG and its records JSONL;
    with ``resemblance``, the studio's sibling resemblance first (:func:`collect_resemblance`,
    ``jobs`` processes), carried in the records' meta line; with ``mission_looks``, that many
    PyBullet missions' looks at siblings
    (:func:`bt.calibration.fit.mission_looks.collect_mission_looks`, seeds
    from ``MISSION_SEED_BASE``, apart from every experiment's) join the records for the
    resemblance's scale; with ``oblique``, the visibility section models the label's
    obliqueness (:func:`add_visibility`).

    Returns the fitted document (``load_sensing_model``'s schema)."""
    t0 = time.perf_counter()
    pairs: list[dict[str, Any]] = []
    if resemblance:
        studio = stderr_progress(quiet, "studio names")
        pairs = collect_resemblance(seed, worlds, scenario, studio, jobs)
    records = collect_records(
        seed, worlds, views_per_world, scenario, stderr_progress(quiet), pairs
    )
    if pairs and mission_looks:
        from bt.calibration.fit.mission_looks import collect_mission_looks

        first = MISSION_SEED_BASE + 1000 * seed
        records += collect_mission_looks(
            range(first, first + mission_looks), scenario, jobs, stderr_progress(quiet, "missions")
        )
    meta = calibration_meta(seed, worlds, views_per_world, scenario, CameraConfig(), records)
    meta["mission_looks"] = mission_looks if pairs else 0
    if pairs:
        meta[RESEMBLANCE_KEY] = pairs
    write_records(records_path(out), records, meta)
    doc = fit_and_write(out, records, meta, heldout_fraction, plot, oblique)
    if not quiet:
        t = timing_summary(records)
        print(
            f"calibrate: {len(records)} views in {time.perf_counter() - t0:.1f} s "
            f"(per view: render {t.get('render_ms')} ms, operators {t.get('ops_ms')} ms, "
            f"recogniser {t.get('recognise_ms')} ms)",
            file=sys.stderr,
            flush=True,
        )
    return doc


def refit(
    records_file: Path,
    out: Path,
    heldout_fraction: float = 0.25,
    plot: bool = True,
    oblique: bool = False,
) -> dict[str, Any]:
    """Fit again from a saved records JSONL without rendering (``oblique``: as
    :func:`calibrate`'s)."""
    records, meta = read_records(records_file)
    if not meta:
        worlds = len({int(r["world"]) for r in records})
        meta = calibration_meta(-1, worlds, 0, "unknown", CameraConfig(), records)
        meta["source"] = f"refit of {records_file.name}"
    return fit_and_write(out, records, meta, heldout_fraction, plot, oblique)


__all__ = [
    "DEFAULT_VIEWS_PER_WORLD",
    "DEFAULT_WORLDS",
    "calibrate",
    "class_names",
    "collect_records",
    "collect_resemblance",
    "draw_views",
    "read_records",
    "refit",
    "split_by_world",
    "world_seeds",
]
