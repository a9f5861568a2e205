"""One trial of an experiment, and the executors that run many of them.

A :class:`TrialSpec` is plain, picklable data; :func:`run_trial` builds the world from the
trial's seed (independent streams spawned from it draw the world and the robot's start, the
sensing, the policy's ties and the human: :class:`bt.streams.RandomStreams`) and returns a flat
row for the CSV.

Trials alike but for their human settings (a seed's points of H2's sweep, and H1-combined's
point of H2's knowledge) run as one group (:func:`run_group`): those settings are read only by
the trigger for asking a human, so a trial whose settings a mission already run would have
decided every trigger with as that mission did is that mission, draw for draw
(:meth:`bt.human.Asking.decides_as`), and takes its row (``same_as`` names the
``experiment:point`` that ran it) instead of running it again. Trials alike but for their
ending (H3's existence strategies of a seed and case) are one mission until each ends: the
mission without existence tracking runs and watches the others (:meth:`bt.mission.Mission.watch`),
and each takes the row the mission had when it would have ended.
"""

from __future__ import annotations

import json
import os
import sys
import time
from collections.abc import Callable, Sequence
from concurrent.futures import ProcessPoolExecutor
from dataclasses import asdict, dataclass, fields, replace
from typing import TYPE_CHECKING, Any, TypeVar

from asppomdp.errors import AspPomdpError
from asppomdp.settings import DEFAULTS

if TYPE_CHECKING:
    from bt.human import Asking
    from bt.mission import Ending
    from bt.runner import MissionRun, RunOptions

T = TypeVar("T")
R = TypeVar("R")


@dataclass(frozen=True)
class TrialSpec:
    """Everything one trial needs. ``target``: an object name, ``"*"`` (one drawn uniformly),
    ``"absent:*"`` (an absent target of a drawn class). Its fields are the trial CSV's first
    columns; the settings among them are the run's of the same names (:mod:`asppomdp.settings`:
    None sets nothing, the defaults are read from there)."""

    experiment: str
    point: str
    scenario: str
    seed: int
    target: str = "*"
    sim: str = "grid"
    knowledge_fraction: float | None = None
    policy: str | None = None
    merge: str | None = None
    existence: str | None = None
    human_presence_prob: float | None = None
    entropy_threshold: float | None = None
    time_limit_units: float | None = None
    knowledge_additions_every: int | None = None
    random_start: bool = True  # the paper's trials draw the robot's start (DESIGN 10)
    absent_at_time_limit: bool = DEFAULTS.absent_at_time_limit
    fixed_kb: bool = DEFAULTS.fixed_kb
    reask_tv: float | None = DEFAULTS.reask_tv  # None: the paper's rule (H2 studies its threshold)
    # "mission"; "asp" for the ASP-only prior (no robot); "sequential" for one mission a target,
    # one after another (run_sequential)
    mode: str = "mission"
    planner: str = DEFAULTS.planner  # the search over rooms (bt.room_search); "none": flat


ROW_KEYS = (
    "outcome", "success", "error_cells", "time_units", "path_length_m", "spl",
    "human_queries", "kb_revisions", "decisions", "planning_s_per_decision", "target",
    "target_present", "true_room", "asp_rank", "wall_s",
)  # fmt: skip
#: what may differ between two runs of the same trial: how long it took, and whether its row
#: was another trial's mission
TIMINGS = ("wall_s", "planning_s_per_decision", "same_as")
#: experiments whose rows also hold each target's name, success and time (several a trial)
PER_TARGET_EXPERIMENTS = ("multi-target",)


def digest_line(row: dict[str, Any]) -> str:
    """``row`` as one JSON line without its :data:`TIMINGS`: the same trial gives the same line
    however, wherever and with whatever else it runs (what digests of trials compare)."""
    kept = {k: v for k, v in row.items() if k not in TIMINGS}
    return json.dumps(kept, sort_keys=True, default=str)


def start_columns(start: dict[str, Any]) -> dict[str, Any]:
    """A trial row's columns of where the robot started (the outcome's ``start``): what
    ``asppomdp run --start ROW,COL,HEADING`` takes to rerun it."""
    row, col = start["cell"]
    return {"start_row": row, "start_col": col, "start_heading": start["heading_deg"]}


def run_trial(spec: TrialSpec) -> dict[str, Any]:
    """Run one trial; the row holds the spec's fields and the outcome's."""
    return _trial(spec)[0]


def _trial(
    spec: TrialSpec, watch: Sequence[Ending] = ()
) -> tuple[dict[str, Any], Asking | None, dict[Ending, dict[str, Any]]]:
    """:func:`run_trial`'s row, its mission's record of its questions' triggers (None for the
    ASP-only mode), and the rows its mission would have had under each of the endings it
    watched (``watch``) and saw to their end (:meth:`bt.mission.Mission.watch`; the spec's fields
    are this trial's, the wall time the mission's until that ending)."""
    from bt.runner import outcome_document

    row: dict[str, Any] = {k: v for k, v in asdict(spec).items()}
    if spec.planner == DEFAULTS.planner:  # the paper's experiments' rows as they were
        del row["planner"]
    if spec.mode == "asp":
        row.update(_asp_only(spec))
        return row, None, {}
    run, doc = run_sequential(spec) if spec.mode == "sequential" else run_spec(spec, watch)
    true_room = run.world.object(doc["target"]).room if doc["target_present"] else None

    def filled(doc: dict[str, Any]) -> dict[str, Any]:
        out = {**row, **{k: doc.get(k) for k in ROW_KEYS if k in doc}}
        out.update(start_columns(doc["start"]))
        out.update(true_room=true_room, asp_rank=None, same_as=None)
        if spec.experiment in PER_TARGET_EXPERIMENTS:
            ts = doc["targets"]
            out["targets"] = ",".join(t["target"] for t in ts)
            out["targets_success"] = ",".join(str(int(t["success"])) for t in ts)
            out["targets_time"] = ",".join(f"{t['time_units']:g}" for t in ts)
        return out

    assert run.started_s is not None
    others = {
        e: filled(outcome_document(run, None, end.at_s - run.started_s, end))
        for e, end in run.mission.ended.items()
    }
    return filled(doc), run.mission.asking, others


def sweep_key(spec: TrialSpec) -> TrialSpec | None:
    """What trials of one :func:`run_group` share: the spec but its experiment, point, human
    settings and ending (None for a trial that runs alone: the ASP-only mode)."""
    if spec.mode != "mission":
        return None
    return replace(
        spec, experiment="", point="", human_presence_prob=None, entropy_threshold=None,
        reask_tv=None, existence=None, absent_at_time_limit=False,
    )  # fmt: skip


def _settings(spec: TrialSpec) -> tuple[tuple[float, float, float | None], Ending]:
    """The presence probability, entropy threshold and re-ask bound a trial's mission runs
    with, and its ending (its scenario's where the spec sets none)."""
    from bt.mission import Ending
    from bt.runner import mission_config
    from robot.scenario.load import load_scenario_shared

    cfg = mission_config(load_scenario_shared(spec.scenario), run_options(spec))
    human = (cfg.human_presence_prob, cfg.entropy_threshold, cfg.reask_tv)
    return human, Ending(cfg.existence, cfg.absent_at_time_limit)


def run_group(items: Sequence[tuple[int, TrialSpec]]) -> list[tuple[int, dict[str, Any]]]:
    """Indexed trials of one :func:`sweep_key`: those alike but for their human settings and
    their ending. They run as few missions as can stand for them all: a mission watches every
    other ending of the group (:meth:`bt.mission.Mission.watch`; one without existence
    tracking runs first, as no other ending outlasts it), lowest entropy threshold first. A
    trial whose ending a mission run saw to its end, and whose human settings would have
    decided every trigger as that mission did (:meth:`bt.human.Asking.decides_as`), is that
    mission (until its ending) and takes its row, with its own spec's fields and ``same_as``
    the ``experiment:point`` that ran (timings included: they are that mission's, until the
    ending); the others run. The rows, indexed, in ``items``' order."""
    ran: list[tuple[TrialSpec, Asking, dict[Ending, dict[str, Any]]]] = []
    out: dict[int, dict[str, Any]] = {}
    settings = {i: _settings(spec) for i, spec in items} if len(items) > 1 else {}
    endings = list(dict.fromkeys(ending for _, ending in settings.values()))

    def order(item: tuple[int, TrialSpec]) -> tuple[bool, float]:
        if item[0] not in settings:
            return False, 0.0
        human, ending = settings[item[0]]
        return ending.existence != "off", human[1]

    for i, spec in sorted(items, key=order):
        source = None
        if i in settings:
            human, ending = settings[i]
            source = next((r for r in ran if ending in r[2] and r[1].decides_as(*human)), None)
        if source is None:
            row, asking, others = _trial(spec, endings)
            if asking is not None and i in settings:
                ran.append((spec, asking, {settings[i][1]: row, **others}))
        else:
            theirs = asdict(source[0])
            mine = {k: v for k, v in asdict(spec).items() if v != theirs[k]}
            row = {**source[2][settings[i][1]], **mine}
            row["same_as"] = f"{source[0].experiment}:{source[0].point}"
        out[i] = row
    return [(i, out[i]) for i, _ in items]


def _groups(specs: Sequence[TrialSpec]) -> list[list[tuple[int, TrialSpec]]]:
    """The indexed specs in :func:`run_group`'s groups, in the order each group first comes."""
    groups: dict[object, list[tuple[int, TrialSpec]]] = {}
    for i, spec in enumerate(specs):
        key = sweep_key(spec)
        groups.setdefault(i if key is None else key, []).append((i, spec))
    return list(groups.values())


def run_spec(spec: TrialSpec, watch: Sequence[Ending] = ()) -> tuple[MissionRun, dict[str, Any]]:
    """Build and run the mission of ``spec`` (not the ASP-only mode), watching the endings
    ``watch``: the run (its world, its mission) and the outcome document."""
    from bt.runner import build_run, run_mission
    from robot.scenario.load import load_scenario_shared

    run = build_run(load_scenario_shared(spec.scenario), run_options(spec))
    run.mission.watch(watch)
    return run, run_mission(run)


def run_sequential(spec: TrialSpec) -> tuple[MissionRun, dict[str, Any]]:
    """The sequential search of ``spec``'s targets: one single-target mission a target of the
    world a joint mission of the spec searches, in order. Each starts where the last one
    ended, on the same random streams, with the KB carried over in an SQLite journal, as the
    paper's robot does between errands. The first run, and one document of the whole: sums
    of time, path, decisions, questions and revisions; each target's entry timed from the
    first start; the overall outcome as a joint mission has it
    (:func:`bt.mission.overall_outcome`)."""
    import tempfile
    from pathlib import Path

    from bt.mission import overall_outcome
    from bt.runner import RandomStreams, build_run, run_mission, run_world, start_of
    from robot.scenario.load import load_scenario_shared

    scenario = load_scenario_shared(spec.scenario)
    opts = run_options(spec)
    streams = RandomStreams.from_seed(spec.seed)
    world = run_world(scenario, opts, streams)
    runs, docs, entries = [], [], []
    elapsed = 0.0
    t0 = time.perf_counter()
    with tempfile.TemporaryDirectory(prefix="asppomdp-sequential-") as tmp:
        # one target needs no journal: its mission is the joint one's, draw for draw
        journal = str(Path(tmp) / "kb.sqlite") if len(world.targets) > 1 else None
        here, heading = world.robot_start, world.robot_start_heading_deg
        for t in world.targets:
            w = replace(world, targets=(t,), robot_start=here, robot_start_heading_deg=heading)
            run = build_run(scenario, replace(opts, kb_path=journal), world=w, streams=streams)
            pose = _LastPose(run, here, heading)
            doc = run_mission(run, watchers=[pose])
            here, heading = pose.cell, pose.heading_deg
            entry = dict(doc["targets"][0])
            entry["time_units"] = round(elapsed + float(doc["time_units"]), 6)
            elapsed += float(doc["time_units"])
            runs.append(run)
            docs.append(doc)
            entries.append(entry)
    if len(docs) == 1:
        return runs[0], docs[0]
    decisions = sum(int(d["decisions"]) for d in docs)
    planning = sum(float(d["planning_s_per_decision"]) * int(d["decisions"]) for d in docs)
    first = docs[0]
    combined = {
        **first,
        "start": start_of(world),
        "outcome": overall_outcome([str(e["outcome"]) for e in entries]),
        "success": all(e["success"] for e in entries),
        "spl": None,
        "targets": entries,
        "time_units": round(elapsed, 6),
        "path_length_m": round(sum(float(d["path_length_m"]) for d in docs), 6),
        "human_queries": sum(int(d["human_queries"]) for d in docs),
        "kb_revisions": sum(int(d["kb_revisions"]) for d in docs),
        "decisions": decisions,
        "planning_s_per_decision": round(planning / max(1, decisions), 9),
        "wall_s": round(time.perf_counter() - t0, 3),
    }
    return runs[0], combined


class _LastPose:
    """Where the robot stands after each tick: where a sequential search's next mission
    starts (the backend is closed once a mission ends)."""

    def __init__(self, run: MissionRun, cell: tuple[int, int], heading_deg: float) -> None:
        self.mission = run.mission
        self.cell, self.heading_deg = cell, heading_deg

    def after_tick(self, root: object, time_units: float) -> None:
        import math

        backend = self.mission.backend
        self.cell = backend.robot_cell()
        self.heading_deg = math.degrees(backend.robot_pose().yaw)


def run_options(spec: TrialSpec) -> RunOptions:
    """The run options of a trial: its settings are the options of the same names."""
    from bt.runner import RunOptions

    shared = {f.name for f in fields(RunOptions)} & {f.name for f in fields(TrialSpec)}
    return RunOptions(**{name: getattr(spec, name) for name in shared})


def _asp_only(spec: TrialSpec) -> dict[str, Any]:
    """Rank of the target's true room in the ASP prior built from the KB's answer set."""
    import numpy as np

    from bt.knowledge import world_prior
    from bt.runner import RandomStreams, start_of
    from robot.scenario.load import load_scenario_shared
    from robot.scenario.worlds import build_world

    scenario = load_scenario_shared(spec.scenario)
    # the world a mission of this seed would search (the same stream and draws)
    world = build_world(
        scenario,
        RandomStreams.from_seed(spec.seed).world,
        targets=[spec.target],
        knowledge_fraction=spec.knowledge_fraction,
        random_start=spec.random_start,
    )
    t = world.target
    _, prior = world_prior(scenario, world, None)
    room = world.object(t.name).room if t.present else None
    order = [world.floorplan.rooms[int(k)] for k in np.argsort(-prior.dirichlet, kind="stable")]
    rank = order.index(room) + 1 if room is not None else None
    return {
        "target": t.name,
        "target_present": t.present,
        "true_room": room,
        "asp_rank": rank,
        "success": rank == 1,
        "outcome": None,
        **start_columns(start_of(world)),
    }


OnRow = Callable[[TrialSpec, dict[str, Any]], None]


def execute(
    specs: Sequence[TrialSpec],
    jobs: int,
    executor: str,
    on_row: OnRow,
    ray_timeout_s: float | None = None,
) -> list[dict[str, Any]]:
    """Run ``specs`` and return their rows in spec order; ``on_row(spec, row)`` sees each
    trial as it ends (in any order). ``ray_timeout_s``: how long the Ray cluster of
    ``RAY_ADDRESS`` may take to answer (:mod:`bt.experiments.raycluster`).

    Every scenario and named target is checked first, in this process, so bad input is
    refused before any trial runs."""
    preflight(specs)
    if executor == "local":
        rows = _local(specs, jobs, on_row)
    elif executor == "ray":
        rows = _ray(specs, jobs, on_row, ray_timeout_s)
    else:
        raise AspPomdpError(f"--executor: unknown executor {executor!r} (local, ray)")
    return rows


def preflight(specs: Sequence[TrialSpec]) -> None:
    """Load each scenario and draw one world per named target (raises a ScenarioError)."""
    import numpy as np

    from robot.scenario.expect import target_list
    from robot.scenario.load import load_scenario
    from robot.scenario.worlds import build_world

    checked: set[tuple[str, str]] = set()
    for spec in specs:
        key = (spec.scenario, spec.target)
        if key in checked:
            continue
        checked.add(key)
        scenario = load_scenario(spec.scenario)
        build_world(scenario, np.random.default_rng(spec.seed), targets=target_list(spec.target))


def run_pool(
    fn: Callable[[T], R], items: Sequence[T], jobs: int, on_result: Callable[[R], None]
) -> list[R]:
    """``fn`` over ``items`` in ``jobs`` worker processes (in this process for one job), the
    results in ``items``' order; ``on_result`` sees each as it ends. ``fn`` must be picklable
    (a module-level function)."""
    jobs = max(1, min(jobs, len(items) or 1))
    out: list[R] = []
    if jobs == 1:
        for item in items:
            result = fn(item)
            on_result(result)
            out.append(result)
        return out
    chunk = max(1, min(16, len(items) // (jobs * 8) or 1))
    with ProcessPoolExecutor(max_workers=jobs) as pool:
        for result in pool.map(fn, items, chunksize=chunk):
            on_result(result)
            out.append(result)
    return out


def progress_lines(label: str, total: int) -> Callable[[object], None]:
    """An ``on_result`` for a log without a terminal: ``label: n/total trials, s`` on stderr,
    every 5% and at the end, with the time left at the rate so far
    (``h2-human: 11000/55000 trials, 1245 s, about 83 min left``)."""
    t0 = time.perf_counter()
    step = max(1, total // 20)
    done = [0]

    def line(_result: object) -> None:
        done[0] += 1
        if done[0] % step == 0 or done[0] == total:
            elapsed = time.perf_counter() - t0
            print(f"{label}: {done[0]}/{total} trials, {elapsed:.0f} s"
                  f"{time_left(elapsed, done[0], total)}", file=sys.stderr, flush=True)  # fmt: skip

    return line


def time_left(elapsed_s: float, done: int, total: int) -> str:
    """``, about N min left`` (or ``s``) at the rate so far; empty when done or not started."""
    if done <= 0 or done >= total:
        return ""
    left = elapsed_s * (total - done) / done
    return f", about {left / 60:.0f} min left" if left >= 90 else f", about {left:.0f} s left"


def _local(specs: Sequence[TrialSpec], jobs: int, on_row: OnRow) -> list[dict[str, Any]]:
    def seen(result: list[tuple[int, dict[str, Any]]]) -> None:
        for i, row in result:
            on_row(specs[i], row)

    out: list[dict[str, Any] | None] = [None] * len(specs)
    for result in run_pool(run_group, _groups(specs), jobs, seen):
        for i, row in result:
            out[i] = row
    return [r for r in out if r is not None]


def _ray(
    specs: Sequence[TrialSpec], jobs: int, on_row: OnRow, timeout_s: float | None
) -> list[dict[str, Any]]:
    try:
        import ray
    except ImportError:
        raise AspPomdpError(
            "--executor ray needs Ray: pip install 'asppomdp[ray]' (or use --executor local)"
        ) from None
    from bt.experiments.raycluster import TIMEOUT_S, cause, check_cluster

    if not ray.is_initialized():
        address = os.environ.get("RAY_ADDRESS") or None
        if address is not None and address != "local":
            check_cluster(address, timeout_s or TIMEOUT_S)
        try:
            ray.init(address=address, num_cpus=None if address else jobs, log_to_driver=False)
        except (ConnectionError, RuntimeError) as exc:
            where = f"RAY_ADDRESS {address}" if address else "a local Ray"
            why = cause(type(exc).__name__, str(exc))
            raise AspPomdpError(f"--executor ray: {where}: {why}") from None
    remote = ray.remote(run_group)
    pending = [remote.remote(group) for group in _groups(specs)]
    out: list[dict[str, Any] | None] = [None] * len(specs)
    while pending:
        done, pending = ray.wait(pending, num_returns=1)
        for ref in done:
            for i, row in ray.get(ref):
                on_row(specs[i], row)
                out[i] = row
    return [r for r in out if r is not None]
