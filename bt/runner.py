"""Build a mission from a scenario and run its behaviour tree to the end.

One ``numpy.random.Generator`` seeded with the run's seed draws the world first and then every
random choice of the mission (policy ties, the human, the grid backend's sensing), so the same
seed gives the same run.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, fields, replace
from pathlib import Path
from typing import IO, Any, Protocol

import numpy as np
import py_trees

from asppomdp.errors import AspPomdpError
from asppomdp.grid import Cell
from asppomdp.settings import DEFAULTS, RUN_OVERRIDES, RUN_SETTINGS, SearchSettings
from bt.hooks import KnowledgeAdditions
from bt.knowledge import open_mission_kb
from bt.mission import EndState, Mission, MissionConfig, MissionHook, search_grid
from bt.record.recorder import ViewRecorder
from bt.record.trace import TextSink, TraceWriter
from bt.streams import RandomStreams
from bt.tree import MissionTree, build_tree
from pomdp.human import HumanRates
from pomdp.sensing import SensingModel, load_sensing_model
from pomdp.vs_pomdp import VSPomdp
from robot.grid import GridBackend, GridSensing
from robot.occlusion import Camera, TargetView, object_boxes, target_view
from robot.scenario.expect import target_list
from robot.scenario.load import Scenario
from robot.scenario.worlds import build_world
from robot.world import Target, World

SIMS = ("bullet", "grid")


@dataclass(frozen=True)
class RunOptions:
    """One run: the simulator, seed, target and what it sets over its scenario's settings.

    The settings are named in :mod:`asppomdp.settings` (:data:`RUN_OVERRIDES`, None: the
    scenario's; :data:`RUN_SETTINGS`, always set), their defaults read from there."""

    sim: str = "bullet"
    seed: int | None = None
    target: str | None = None
    policy: str | None = None
    merge: str | None = None
    existence: str | None = None
    knowledge_fraction: float | None = None
    kb_path: str | None = None
    gui: bool = False
    entropy_threshold: float | None = None
    time_limit_units: float | None = None
    human_presence_prob: float | None = None
    knowledge_additions_every: int | None = None
    max_ticks: int = 200_000
    # the paper's trial protocol (DESIGN 10): a start drawn per trial; the H3 baseline claims
    # "absent" at the time limit; the KB learns no locations during the trial
    random_start: bool = False
    absent_at_time_limit: bool = DEFAULTS.absent_at_time_limit
    fixed_kb: bool = DEFAULTS.fixed_kb
    # the re-ask rule's total-variation bound (None: the paper's rule, ask whenever H is high)
    reask_tv: float | None = DEFAULTS.reask_tv
    # a start of the caller's (a trial's, to rerun it): the world is drawn as random_start
    # draws it, the start then replaced (robot.scenario.worlds.build_world)
    start: Cell | None = None
    start_heading_deg: float = 0.0
    # the search over rooms ("none": the flat VS-POMDP; "asp": bt.room_search)
    planner: str = DEFAULTS.planner


def mission_config(scenario: Scenario, opts: RunOptions) -> MissionConfig:
    """The scenario's settings (its ``[search]`` section, time limit and human), then what
    the run sets over them."""
    h = scenario.human
    section = {f.name: getattr(scenario.search, f.name) for f in fields(SearchSettings)}
    cfg = MissionConfig(
        **section,
        time_limit_units=scenario.time_limit_units,
        entropy_threshold=h.entropy_threshold,
        human_presence_prob=h.presence_prob,
        human_rates=HumanRates(h.p_correct, h.p_unknown, h.p_wrong),
    )
    overrides: dict[str, Any] = {k: getattr(opts, k) for k in RUN_SETTINGS}
    for key in RUN_OVERRIDES:
        value = getattr(opts, key)
        if value is not None:
            overrides[key] = value
    if opts.planner != DEFAULTS.planner:
        overrides["planner"] = opts.planner
    return replace(cfg, **overrides)


def mission_hooks(cfg: MissionConfig) -> list[MissionHook]:
    """The experiment features a mission's config asks for (its KB learns nothing when
    fixed)."""
    hooks: list[MissionHook] = []
    if cfg.knowledge_additions_every > 0 and not cfg.fixed_kb:
        hooks.append(
            KnowledgeAdditions(cfg.knowledge_additions_every, cfg.knowledge_additions_count)
        )
    return hooks


def grid_sensing(world: World, sensing: SensingModel) -> GridSensing:
    """The grid backend's sensing, from the VS-POMDP of the *true* floor plan (closed doors
    occlude), so the backend samples exactly the model the planner uses."""
    plan = world.floorplan
    truth = search_grid(plan, plan.opaque)
    vs = VSPomdp(truth, sensing)
    acts = vs.actions
    regions = sensing.sp.regions
    shape = plan.shape

    def view(viewpoint: Cell, look_at: Cell) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        state = int(truth.state_of_cell[look_at]) if truth.state_mask[look_at] else -1
        k = acts.action_at(viewpoint, state)
        if k is None:  # the line of sight is blocked in the true world (a closed door)
            return (
                np.zeros(shape, bool),
                np.zeros(shape),
                np.full(shape, -1, dtype=np.int64),
            )
        in_view = truth.to_map(acts.view_mask(k).astype(float)) > 0
        p = acts.p_detect_map(k)
        region = np.full(shape, -1, dtype=np.int64)
        reg_states = acts.region_of_states(k, regions, sensing.camera)
        cells = truth.state_cells
        region[cells[:, 0], cells[:, 1]] = reg_states
        return in_view, p, region

    ops = {o.name: o for o in sensing.sp.operators}

    def p_positive(operator: str, state: str, distance_m: float, bearing_deg: float) -> float:
        return ops[operator].p_positive_at(state, distance_m, bearing_deg)

    rec = sensing.recogniser
    res = sensing.resemblance
    target_visible, visibility = _visibility(world, sensing)
    return GridSensing(
        view=view,
        p_positive=p_positive,
        regions_shape=regions,
        recogniser=None if rec is None else rec.rates,
        resemblance=None if res is None else res.p_positive,
        instance_operators=frozenset(o.name for o in sensing.sp.operators if o.level == "instance"),
        target_visible=target_visible,
        visibility=visibility,
    )


def _visibility(
    world: World, sensing: SensingModel
) -> tuple[
    Callable[[Cell, Cell, str], TargetView | None] | None,
    Callable[[str, float, TargetView], float] | None,
]:
    """What the grid's view shows of a target (camera on the viewpoint cell's centre, facing
    the look-at cell's: the share seen and the label's obliqueness) and the rate it moves,
    from ``sensing``'s visibility model."""
    vis = sensing.visibility
    present = frozenset(t.name for t in world.targets if t.present)
    if vis is None or not present:
        return None, None
    plan = world.floorplan
    boxes = object_boxes(world.objects, plan, vis.box)

    def target_visible(viewpoint: Cell, look_at: Cell, name: str) -> TargetView | None:
        if name not in present:
            return None
        camera = Camera.facing_cell(plan, viewpoint, look_at, sensing.camera)
        return target_view(camera, boxes, name)

    def moved(operator: str, p: float, seen: TargetView) -> float:
        return vis.p_positive(operator, p, seen.share, seen.oblique_deg)

    return target_visible, moved


def make_backend(sim: str, world: World, sensing: SensingModel, rng: np.random.Generator,
                 gui: bool = False) -> Any:  # fmt: skip
    if sim == "grid":
        return GridBackend(world, grid_sensing(world, sensing), rng)
    if sim == "bullet":
        from robot.bullet.backend import BulletBackend

        rec = sensing.recogniser
        conf = None if rec is None else (lambda d: float(rec.rates(d)[2]))
        yaw = math.radians(world.robot_start_heading_deg)
        return BulletBackend(world, gui=gui, start_yaw_rad=yaw, confidence=conf)
    raise AspPomdpError(f"--sim: unknown simulator {sim!r} (bullet, grid)")


class TickWatcher(Protocol):
    """What sees the tree after every tick: its root and the mission's time units."""

    def after_tick(self, root: py_trees.behaviour.Behaviour, time_units: float) -> None: ...


@dataclass
class MissionRun:
    """A mission ready to tick: the tree, the mission and what it was built from."""

    scenario: Scenario
    world: World
    mission: Mission
    tree: py_trees.trees.BehaviourTree
    options: RunOptions
    seed: int
    started_s: float | None = None  # when run_mission began (time.perf_counter)

    def identity(self) -> dict[str, Any]:
        """What names this mission in its outcome and its trace: scenario, simulator, seed,
        target and its class."""
        t = self.world.target
        return {
            "scenario": self.scenario.name,
            "sim": self.options.sim,
            "seed": self.seed,
            "target": t.name,
            "target_class": t.cls,
        }


def run_world(scenario: Scenario, opts: RunOptions, streams: RandomStreams) -> World:
    """The world a run of ``opts`` searches, drawn with ``streams.world``."""
    targets = target_list(opts.target) if opts.target is not None else None
    return build_world(
        scenario,
        streams.world,
        targets=targets,
        knowledge_fraction=opts.knowledge_fraction,
        random_start=opts.random_start,
        start=opts.start,
        start_heading_deg=opts.start_heading_deg,
    )


def build_run(
    scenario: Scenario,
    opts: RunOptions,
    *,
    world: World | None = None,
    streams: RandomStreams | None = None,
) -> MissionRun:
    """One mission, ready to tick: its world, backend, KB and tree. A process runs one mission
    at a time: building one starts py_trees' blackboard afresh (its storage and clients live on
    the class), so no key of an earlier mission is read, traced or kept. ``world`` and
    ``streams`` continue where an earlier mission left them (a sequential search's next
    target, :func:`bt.experiments.trials.run_sequential`); by default they come from the seed."""
    seed = scenario.seed if opts.seed is None else opts.seed
    streams = RandomStreams.from_seed(seed) if streams is None else streams
    world = run_world(scenario, opts, streams) if world is None else world
    sensing = load_sensing_model(scenario.sensing_model)
    backend = make_backend(opts.sim, world, sensing, streams.sensing, opts.gui)
    kb = open_mission_kb(scenario, world, opts.kb_path)
    cfg = mission_config(scenario, opts)
    mission = Mission(world, backend, kb, sensing, cfg, streams, mission_hooks(cfg))
    py_trees.blackboard.Blackboard.clear()
    tree = MissionTree(build_tree(cfg.planner))
    tree.setup(mission=mission)
    return MissionRun(scenario, world, mission, tree, opts, seed)


def run_mission(
    run: MissionRun,
    trace: TextSink | None = None,
    progress: Callable[[Mission, int], None] | None = None,
    frames_dir: Path | None = None,
    watchers: Sequence[TickWatcher] = (),
) -> dict[str, Any]:
    """Tick the tree until the mission is decided; the outcome document (DESIGN 9 keys).

    With a ``trace``, each tick line also carries what the run's viewer needs
    (:mod:`bt.record.recorder`), and camera frames are saved in ``frames_dir`` when one is given.
    Each of ``watchers`` sees the tree and the mission's time units after every tick (the
    ``.btlog`` writer, the Groot2 mirror)."""
    t0 = run.started_s = time.perf_counter()
    writer = None
    recorder = None
    if trace is not None:
        recorder = ViewRecorder(run, frames_dir)
        run.mission.backend = recorder.watch(run.mission.backend)
        writer = TraceWriter(trace, run.tree.root, world=recorder.header())
    snapshot = py_trees.visitors.SnapshotVisitor()
    if writer is not None:  # what the trace needs of each tick (a visitor runs on every node)
        run.tree.visitors.append(snapshot)
    ticks = 0
    try:
        while (
            run.tree.root.status
            not in (
                py_trees.common.Status.SUCCESS,
                py_trees.common.Status.FAILURE,
            )
            or ticks == 0
        ):
            run.tree.tick()
            ticks += 1
            if writer is not None and recorder is not None:
                writer.after_tick(run.tree, snapshot.visited, recorder.after_tick())
            for watcher in watchers:
                watcher.after_tick(run.tree.root, run.mission.time_units)
            if progress is not None:
                progress(run.mission, ticks)
            if ticks >= run.options.max_ticks:
                run.mission.give_up("timeout")
                break
    finally:
        run.mission.backend.close()
        run.mission.kb.close()
    return outcome_document(run, ticks, time.perf_counter() - t0)


def outcome_document(
    run: MissionRun, ticks: int | None, wall_s: float, end: EndState | None = None
) -> dict[str, Any]:
    """The outcome document of ``run`` (DESIGN 9 keys), as its mission ended, or as ``end`` says
    it would have under another ending (:meth:`bt.mission.Mission.watch`)."""
    m = run.mission
    e = m.end_state() if end is None else end
    target = run.world.target
    entries = [
        target_entry(run.world, t, te.outcome, te.claimed_cell, te.time_units)
        for t, te in zip(run.world.targets, e.targets, strict=True)
    ]
    several = len(entries) > 1
    first = {**entries[0], "outcome": e.outcome}  # the first target's claim, the mission's end
    true_cell, claimed, error = first["true_cell"], first["claimed_cell"], first["error_cells"]
    success = all(x["success"] for x in entries) if several else first["success"]
    shortest = _shortest_view_path_m(run, true_cell)
    spl: float | None = None  # no path is shortest to an absent target (DESIGN 10)
    if target.present and not several:
        spl = 0.0
        if success:
            spl = 1.0 if shortest == 0 else shortest / max(e.path_length_m, shortest)
    return {
        **run.identity(),
        "target_present": target.present,
        "start": start_of(run.world),
        "outcome": e.outcome,
        "claimed_cell": claimed,
        "true_cell": true_cell,
        "error_cells": error,
        "success": bool(success),
        "targets": entries,
        "spl": None if spl is None else round(spl, 6),
        "time_units": round(e.time_units, 6),
        "operator_units": round(e.operator_units, 6),
        "path_length_m": round(e.path_length_m, 6),
        "shortest_path_m": round(shortest, 6),
        "human_queries": e.human_queries,
        "kb_revisions": e.kb_revisions,
        "kb_conflicts": e.kb_conflicts,
        "ticks": ticks,
        "decisions": e.decisions,
        "planning_s_per_decision": round(e.planning_s / max(1, e.decisions), 9),
        "p_absent": round(e.p_absent, 6),
        "belief_max": round(e.belief_max, 6),
        "policy": m.config.policy,
        "merge": m.config.merge,
        "existence": e.ending.existence,
        "events": list(e.events),
        "entropy_threshold_range": [_finite(x) for x in e.threshold_range],
        # a watched ending's document is its own mission's: its strategy's options
        "options": run_options_document(
            replace(
                run.options,
                existence=e.ending.existence,
                absent_at_time_limit=e.ending.absent_at_time_limit,
            )
            if end is not None
            else run.options
        ),
        "kb_journal": m.kb.journal_record(),  # where a --kb journal stood at the start
        "wall_s": round(wall_s, 3),
    }


def target_entry(
    world: World, target: Target, outcome: str | None, claimed_cell: Cell | None, time_units: float
) -> dict[str, Any]:
    """One target's entry of the outcome document (DESIGN 9): its outcome, claim, true cell,
    error, success and the time it was decided at."""
    true_cell = list(world.object(target.name).cell) if target.present else None
    claimed = list(claimed_cell) if claimed_cell is not None else None
    error = None
    if true_cell is not None and claimed is not None:
        error = max(abs(true_cell[0] - claimed[0]), abs(true_cell[1] - claimed[1]))
    if target.present:
        success = outcome == "found" and error is not None and error <= 1
    else:
        success = outcome == "absent"
    return {
        "target": target.name,
        "outcome": outcome,
        "claimed_cell": claimed,
        "true_cell": true_cell,
        "error_cells": error,
        "success": bool(success),
        "time_units": round(time_units, 6),
    }


def run_options_document(opts: RunOptions) -> dict[str, Any]:
    """What the run was asked for (its :class:`RunOptions`, ``gui`` aside): enough to run it
    again (``RunOptions(**doc)``), as ``asppomdp explain`` does."""
    out: dict[str, Any] = {}
    for f in fields(RunOptions):
        if f.name == "gui":
            continue
        value = getattr(opts, f.name)
        out[f.name] = list(value) if isinstance(value, tuple) else value
    return out


def start_of(world: World) -> dict[str, Any]:
    """Where the robot started: ``cell`` ``[row, col]`` and ``heading_deg`` (counter-clockwise
    from east)."""
    return {"cell": list(world.robot_start), "heading_deg": world.robot_start_heading_deg}


def _finite(x: float) -> float | None:
    return None if math.isinf(x) else x


def _shortest_view_path_m(run: MissionRun, true_cell: list[int] | None) -> float:
    """Length of the shortest drive from the start to a viewpoint of the target's cell."""
    if true_cell is None:
        return 0.0
    m = run.mission
    grid = m.search.grid
    cell = (true_cell[0], true_cell[1])
    if not grid.state_mask[cell]:
        return 0.0
    acts = m.search.vs.actions
    ks = acts.actions_for_target(grid.state_index(cell))
    if ks.size == 0:
        return 0.0
    d = acts.travel.distances_from(run.world.robot_start)[acts.viewpoint_flat[ks]]
    d = d[np.isfinite(d)]
    return float(d.min() * grid.cell_size_m) if d.size else 0.0


def write_artifacts(run: MissionRun, doc: dict[str, Any], out_dir: Path) -> dict[str, str]:
    """outcome.json and the mission PNG (belief heat map, path, target, claim)."""
    import json

    from bt.record.plots import plot_mission

    out_dir.mkdir(parents=True, exist_ok=True)
    (out_dir / "outcome.json").write_text(json.dumps(doc, indent=2) + "\n")
    true_cell: Cell | None = tuple(doc["true_cell"]) if doc["true_cell"] else None
    claimed: Cell | None = tuple(doc["claimed_cell"]) if doc["claimed_cell"] else None
    png = plot_mission(
        out_dir / "mission.png",
        run.world.floorplan,
        run.mission.belief_map(),
        run.mission.robot_path,
        true_cell,
        claimed,
        f"{doc['scenario']} / {doc['sim']} seed {doc['seed']}: {doc['target']} {doc['outcome']}"
        f" in {doc['time_units']:.1f} units",
    )
    return {"outcome": str(out_dir / "outcome.json"), "plot": str(png)}


class _Tee:
    """One text sink writing to several files."""

    def __init__(self, streams: Sequence[IO[str]]) -> None:
        self.streams = streams

    def write(self, text: str) -> int:
        for s in self.streams:
            s.write(text)
        return len(text)

    def flush(self) -> None:
        for s in self.streams:
            s.flush()


def run_to_folder(
    run: MissionRun,
    out_dir: Path | None,
    *,
    trace_copy: Path | None = None,
    progress: Callable[[Mission, int], None] | None = None,
    btlog: Path | None = None,
    groot_port: int | None = None,
) -> dict[str, Any]:
    """Run ``run`` as ``asppomdp run`` does: with ``out_dir``, write the run's folder
    (``outcome.json``, ``trace.jsonl``, ``frames/``, ``mission.png``, ``viewer.html``:
    DESIGN 9); with ``trace_copy``, write the trace there too; with ``btlog``, Groot2's replay
    log (:mod:`bt.record.btlog`); with ``groot_port``, mirror the tree live to Groot2 on that
    port (:mod:`bt.record.groot`). The outcome document, with ``artifacts`` naming what was
    written."""
    from bt.record.btlog import BtlogWriter
    from bt.record.groot import GrootMirror
    from bt.record.viewer import write_viewer

    mirror = GrootMirror(run.tree.root, groot_port) if groot_port is not None else None

    trace_paths = [out_dir / "trace.jsonl"] if out_dir is not None else []
    if trace_copy is not None:
        trace_paths.append(trace_copy)
    if out_dir is not None:
        out_dir.mkdir(parents=True, exist_ok=True)
    streams = [open(p, "w", encoding="utf-8") for p in trace_paths]
    log_file = open(btlog, "wb") if btlog is not None else None
    try:
        frames = out_dir / "frames" if out_dir is not None else None
        tee = _Tee(streams) if streams else None
        watchers: list[TickWatcher] = []
        if log_file is not None:
            watchers.append(BtlogWriter(log_file, run.tree.root))
        if mirror is not None:
            watchers.append(mirror)
        doc = run_mission(run, trace=tee, progress=progress, frames_dir=frames, watchers=watchers)
    finally:
        for s in streams:
            s.close()
        if log_file is not None:
            log_file.close()
        if mirror is not None:
            mirror.close()
    artifacts = {}
    if out_dir is not None:
        artifacts = write_artifacts(run, doc, out_dir)
        artifacts["trace"] = str(out_dir / "trace.jsonl")
        artifacts["viewer"] = str(write_viewer(out_dir / "trace.jsonl", outcome=doc).path)
    if trace_copy is not None:
        artifacts["trace_copy"] = str(trace_copy)
    if btlog is not None:
        artifacts["btlog"] = str(btlog)
    doc["artifacts"] = artifacts
    return doc


__all__ = [
    "SIMS",
    "MissionRun",
    "RandomStreams",
    "RunOptions",
    "build_run",
    "run_mission",
    "run_to_folder",
]
