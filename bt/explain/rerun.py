"""Re-running a mission from its run folder, recording what each decision was made from.

A run folder's ``outcome.json`` names the scenario, simulator, seed, target and strategies;
same seed, same run, so the mission is built again (:func:`bt.runner.build_run`) and ticked to
its end with recorders around the calls that decide: the VS policy's ``choose`` (every
action's expected information gain and time, the score the policy maximises), each scene
processor's ``next_action`` (the value of every operator and region), the entropy trigger
(``need_human``), each prior (its KB step), each look's observation and p(absent) after every
tick. The recorders only read: they draw nothing and change no state, so the re-run is the run
(:func:`rerun` checks it against ``outcome.json`` and ``trace.jsonl``). A run from a KB journal
(``--kb``) is re-run from a copy of the journal cut back to where it stood at the run's start
(the outcome's ``kb_journal``); the journal itself is only read. Nothing is added to a mission
that is not explained.
"""

from __future__ import annotations

import json
import tempfile
from dataclasses import dataclass, field, fields, replace
from pathlib import Path
from typing import Any

import numpy as np
import py_trees

from asppomdp.errors import AspPomdpError, KBError
from bt.mission import Mission
from bt.record.trace import load_trace
from bt.runner import MissionRun, RunOptions, build_run, run_mission
from pomdp.human import normalized_entropy
from reasoning.journal import JournalStart, copy_at_start
from robot.scenario.load import Scenario, load_scenario

#: Candidates kept per VS decision (the best by the policy's score), the chosen one always.
TOP = 5


class ExplainError(AspPomdpError):
    """A run folder that cannot be explained (the message names the file or option)."""


@dataclass
class Decision:
    """One VS decision: the candidates' gain, times and score, and the chosen action."""

    tick: int
    robot_cell: tuple[int, int]
    chosen: int | None
    score_name: str
    candidates: list[dict[str, Any]]
    belief_entropy: float
    room_best: dict[str, dict[str, Any]] = field(default_factory=dict)  # each room's best look


@dataclass
class SPStep:
    """One scene processor choice: the chosen action and the next best, by value."""

    tick: int
    look: int  # the VS decision (index into decisions) whose scene this is
    chosen: dict[str, Any]
    next_best: dict[str, Any] | None
    detected: bool | None = None


@dataclass
class Recording:
    """What the re-run saw, tick by tick."""

    decisions: list[Decision] = field(default_factory=list)
    sp_steps: list[SPStep] = field(default_factory=list)
    triggers: list[dict[str, Any]] = field(default_factory=list)
    priors: list[dict[str, Any]] = field(default_factory=list)
    looks: list[dict[str, Any]] = field(default_factory=list)
    p_absent: list[float] = field(default_factory=list)  # after each tick
    tick: int = 0


@dataclass
class Rerun:
    """A run folder re-run: its outcome document, trace, the rebuilt mission and recording."""

    folder: Path
    outcome: dict[str, Any]
    trace_ticks: list[dict[str, Any]]
    run: MissionRun
    recording: Recording


def _read_outcome(folder: Path) -> dict[str, Any]:
    path = folder / "outcome.json"
    if not folder.is_dir():
        raise ExplainError(f"{folder}: not a run folder (no such directory)")
    if not path.is_file() or not (folder / "trace.jsonl").is_file():
        raise ExplainError(f"{folder}: not a run folder (needs outcome.json and trace.jsonl)")
    try:
        doc = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise ExplainError(f"{path}: not a JSON outcome document ({exc})") from None
    keys = ("scenario", "sim", "seed", "target", "outcome", "ticks", "policy", "merge")
    missing = [k for k in keys if not isinstance(doc, dict) or k not in doc]
    if missing:
        raise ExplainError(f"{path}: not an outcome document (no {', '.join(missing)})")
    return doc


class _Watcher:
    """Counts ticks and keeps p(absent) after each (a run_mission watcher)."""

    def __init__(self, mission: Mission, rec: Recording) -> None:
        self.mission, self.rec = mission, rec

    def after_tick(self, root: py_trees.behaviour.Behaviour, time_units: float) -> None:
        self.rec.tick += 1
        self.rec.p_absent.append(float(self.mission.p_absent))


def _instrument(mission: Mission, rec: Recording) -> None:
    """Record around the mission's deciding calls (instance attributes: this mission only)."""
    policy = mission.policy
    choose = policy.choose

    def recording_choose(belief: Any, robot_cell: Any, ctx: Any) -> Any:
        gain = ctx.info_gain(belief)
        travel_cells = np.asarray(ctx.actions.travel_cells(robot_cell), dtype=np.float64)
        times = ctx.action_times(robot_cell)
        if policy.name == "greedy" and getattr(policy, "reward", "entropy") == "entropy":
            score, name = np.where(np.isfinite(times), gain, -np.inf), "I(a)"
        else:
            score, name = np.where(np.isfinite(times), gain / times, -np.inf), "I(a)/t(a)"
        try:
            action = choose(belief, robot_cell, ctx)
        except Exception:
            rec.decisions.append(Decision(rec.tick + 1, tuple(robot_cell), None, name, [], 0.0))
            raise
        k = int(action.index)
        finite = np.flatnonzero(np.isfinite(score))
        order = finite[np.argsort(-score[finite], kind="stable")]
        # rank: 1 + the actions scored higher beyond the policy's tie tolerance (ties are drawn)
        best = float(score[order[0]]) if order.size else 0.0
        sorted_scores = np.sort(score[finite])
        tol = 1e-12 * max(1.0, abs(best))
        rank = np.zeros(score.size, dtype=np.int64)
        above = sorted_scores.size - np.searchsorted(sorted_scores, score[finite] + tol, "right")
        rank[finite] = 1 + above
        keep = [int(i) for i in order[:TOP]]
        keep += [k] if k not in keep else []
        time_model = ctx.time

        def candidate(i: int) -> dict[str, Any]:
            a = ctx.action(i)
            return {
                "index": i,
                "viewpoint": list(a.viewpoint_cell),
                "look_at": list(a.target_cell),
                "room": mission.plan.room_of(a.target_cell),
                "info_gain": float(gain[i]),
                "travel_units": float(time_model.travel_cost * travel_cells[i]),
                "look_units": float(time_model.action_units),
                "time_units": float(times[i]),
                "score": float(score[i]),
                "rank": int(rank[i]),
            }

        grid = ctx.grid
        cells = grid.state_cells[ctx.actions.target_states[order]]
        rooms_of = grid.room_index[cells[:, 0], cells[:, 1]] if order.size else order
        room_best = {}
        for r, room in enumerate(mission.plan.rooms):
            mine = order[rooms_of == r]
            if mine.size:
                room_best[room] = candidate(int(mine[0]))  # order is best first
        candidates = [candidate(i) for i in keep]
        h = normalized_entropy(belief)
        rec.decisions.append(
            Decision(rec.tick + 1, tuple(robot_cell), k, name, candidates, h, room_best)
        )
        return action

    policy.choose = recording_choose  # type: ignore[method-assign]

    start_scene = mission.start_scene

    def recording_start_scene(viewpoint: Any, look_at: Any) -> None:
        start_scene(viewpoint, look_at)
        sp = mission.sp
        if sp is None:
            return
        next_action = sp.next_action
        look = len(rec.decisions) - 1

        def recording_next_action() -> Any:
            values = np.array(sp.action_values(), dtype=np.float64)
            if sp.steps >= sp.cfg.max_operator_steps:
                values[: sp.cfg.n_apply] = -np.inf
            action = next_action()
            order = [int(i) for i in np.argsort(-values, kind="stable") if np.isfinite(values[i])]
            rest = [i for i in order if i != action.index]
            rec.sp_steps.append(
                SPStep(
                    rec.tick + 1,
                    look,
                    _sp_action(sp, action.index, values),
                    _sp_action(sp, rest[0], values) if rest else None,
                )
            )
            return action

        sp.next_action = recording_next_action  # type: ignore[method-assign]

    mission.start_scene = recording_start_scene  # type: ignore[method-assign]

    need_human = mission.need_human

    def recording_need_human(present: bool) -> bool:
        need = need_human(present)
        c, asking = mission.config, mission.asking
        _, h, _ = asking.triggers[-1]
        tv = asking.belief_moved(mission.search.room_belief())
        rec.triggers.append(
            {
                "tick": rec.tick + 1,
                "asked": bool(need),
                "human_near": bool(present),
                "entropy": float(h),
                "threshold": float(c.entropy_threshold),
                "reask_tv": c.reask_tv,
                "belief_moved": tv,
                "reason": asking.reason,
            }
        )
        return need

    mission.need_human = recording_need_human  # type: ignore[method-assign]

    generate_prior = mission.generate_prior

    def recording_generate_prior() -> Any:
        prior = generate_prior()
        step = mission.facts.step if mission.facts is not None else mission.kb.step
        rec.priors.append({"tick": rec.tick + 1, "kb_step": step, "prior": prior})
        return prior

    mission.generate_prior = recording_generate_prior  # type: ignore[method-assign]

    update_beliefs = mission.update_beliefs

    def recording_update_beliefs(k: int) -> Any:
        before = float(mission.p_absent)
        belief_before = mission.search.belief.copy()
        sp = mission.sp
        obs = update_beliefs(k)
        region, confidence = sp.result() if sp is not None and sp.done else (None, 0.0)
        applied = [] if sp is None else [
            {"operator": sp.cfg.operators[o].name, "region": r, "detected": d}
            for (o, r), d in sp.applied.items()
        ]  # fmt: skip
        after = mission.search.belief
        rec.looks.append(
            {
                "tick": rec.tick + 1,
                "decision": len(rec.decisions) - 1,
                "action": int(k),
                "declared_region": region,
                "confidence": float(confidence),
                "p_absent_before": before,
                "p_absent_after": float(mission.p_absent),
                "belief_max_before": float(belief_before.max()) if belief_before.size else 0.0,
                "belief_max_after": float(after.max()) if after.size else 0.0,
                "operators": applied,
                "claimed_room": None,
            }
        )
        return obs

    mission.update_beliefs = recording_update_beliefs  # type: ignore[method-assign]


def _sp_action(sp: Any, index: int, values: Any) -> dict[str, Any]:
    a = sp.describe(int(index))
    cost = 0.0
    if a.kind == "apply":
        cost = float(sp.cfg.operators[int(index) // sp.cfg.n_regions].cost_units)
    return {
        "kind": a.kind,
        "operator": a.operator,
        "region": a.region,
        "value": float(values[index]),  # expected reward and information value, less cost
        "cost_units": cost,
    }


def _options(doc: dict[str, Any], path: Path) -> list[RunOptions]:
    """The options the run was made with, as its outcome records them (``options``); for an
    outcome from before that record, the options it could have been made with, most likely
    first (it names the seed, target and strategies, not whether the target or start was
    given)."""
    recorded = doc.get("options")
    if isinstance(recorded, dict):
        names = {f.name for f in fields(RunOptions)}
        unknown = sorted(set(recorded) - names)
        if unknown:
            raise ExplainError(f"{path / 'outcome.json'}: options: unknown key {unknown[0]!r}")
        opts = dict(recorded)
        for key, value in opts.items():
            if not _plain_option(key, value):
                raise ExplainError(
                    f"{path / 'outcome.json'}: options: {key} = {value!r} is not a value of "
                    "that option"
                )
        if isinstance(opts.get("start"), list):
            opts["start"] = tuple(opts["start"])
        try:
            return [RunOptions(**opts)]
        except TypeError as exc:
            raise ExplainError(f"{path / 'outcome.json'}: options: {exc}") from None
    base = {
        "sim": doc["sim"],
        "seed": int(doc["seed"]),
        "policy": doc["policy"],
        "merge": doc["merge"],
        "existence": doc.get("existence"),
    }
    # an absent target is named after its class by the world (absent:<class> made it)
    named = doc["target"] if doc.get("target_present", True) else f"absent:{doc['target_class']}"
    out = [RunOptions(**base), RunOptions(**base, target=named)]
    start = doc.get("start") or {}
    if isinstance(start.get("cell"), list) and len(start["cell"]) == 2:
        cell = (int(start["cell"][0]), int(start["cell"][1]))
        heading = float(start.get("heading_deg", 0.0))
        for target in (None, named):
            out.append(RunOptions(**base, target=target, start=cell, start_heading_deg=heading))
    return out


def _plain_option(key: str, value: Any) -> bool:
    """Whether ``value`` is of the kind :class:`RunOptions`' field ``key`` holds (read from the
    field's annotation: ``int``, ``float``, ``str``, ``bool`` or a cell, maybe ``None``)."""
    kind = str(next(f.type for f in fields(RunOptions) if f.name == key))
    if value is None:
        return "None" in kind
    if isinstance(value, bool):
        return kind.startswith("bool")
    if kind.startswith("Cell"):
        return (
            isinstance(value, list)
            and len(value) == 2
            and all(isinstance(v, int) and not isinstance(v, bool) for v in value)
        )
    if kind.startswith("int"):
        return isinstance(value, int)
    if kind.startswith("float"):
        return isinstance(value, (int, float))
    return kind.startswith("str") and isinstance(value, str)


_SAME = ("target", "outcome", "ticks", "decisions", "claimed_cell", "human_queries")


def record_mission(
    scenario: Scenario, opts: RunOptions
) -> tuple[dict[str, Any], MissionRun, Recording]:
    """Build and run one mission with the recorders: its outcome document, the run, and what
    the recorders saw."""
    run = build_run(scenario, opts)
    rec = Recording()
    _instrument(run.mission, rec)
    doc = run_mission(run, watchers=[_Watcher(run.mission, rec)])
    return doc, run, rec


@dataclass
class RunFolder:
    """A run folder read and checked, before anything is re-run."""

    folder: Path
    outcome: dict[str, Any]
    trace_ticks: list[dict[str, Any]]
    scenario: Scenario


def open_run(folder: str | Path, scenario: str | Path | None = None) -> RunFolder:
    """Read run folder ``folder`` and its scenario (``scenario``, default the bundled one the
    outcome names); ExplainError if it is not a run folder."""
    path = Path(folder)
    doc = _read_outcome(path)
    try:
        trace = load_trace(path / "trace.jsonl")
    except AspPomdpError as exc:
        raise ExplainError(str(exc)) from None
    source = scenario if scenario is not None else doc["scenario"]
    try:
        sc: Scenario = load_scenario(source)
    except AspPomdpError as exc:
        raise ExplainError(
            f"{path / 'outcome.json'}: scenario {doc['scenario']!r} cannot be loaded ({exc}); "
            "name its file with --scenario"
        ) from None
    return RunFolder(path, doc, trace.ticks, sc)


def _journal_at_start(doc: dict[str, Any], path: Path, journal: str | Path | None, tmp: str) -> str:
    """A copy, in ``tmp``, of the KB journal the run started from (``--kb``), cut back to where
    it stood then (the outcome's ``kb_journal``): what the mission knew. The user's file, named
    by ``journal`` or the record, is only read. ExplainError when it cannot be cut back."""
    where = path / "outcome.json"
    rec = doc.get("kb_journal")
    keys = {"file": str, "facts": int, "conflicts": int, "opened_at": str, "sha256": str}
    if not isinstance(rec, dict) or any(
        not isinstance(rec.get(k), t) or isinstance(rec.get(k), bool) for k, t in keys.items()
    ):
        raise ExplainError(
            f"{where}: the run started from a KB journal (--kb) but kb_journal does not record "
            "where it stood then (file, facts, conflicts, opened_at, sha256): it cannot be re-run"
        )
    start = JournalStart(rec["facts"], rec["conflicts"], rec["opened_at"], rec["sha256"])
    copy = Path(tmp) / "kb.sqlite"
    try:
        copy_at_start(rec["file"] if journal is None else journal, start, copy)
    except KBError as exc:
        raise ExplainError(f"{exc} (the journal of run {path})") from None
    return str(copy)


def rerun(
    folder: str | Path | RunFolder,
    scenario: str | Path | None = None,
    journal: str | Path | None = None,
) -> Rerun:
    """Re-run the mission of a run folder (:func:`open_run`), recording its decisions;
    ExplainError if the re-run does not reproduce it. A run from a KB journal is re-run from a
    copy of ``journal`` (default the file its outcome names) cut back to the run's start."""
    rf = folder if isinstance(folder, RunFolder) else open_run(folder, scenario)
    path, doc = rf.folder, rf.outcome
    options = _options(doc, path)
    with tempfile.TemporaryDirectory(prefix="asppomdp-explain-") as tmp:
        if journal is not None and not any(o.kb_path for o in options):
            raise ExplainError(f"--kb {journal}: the run did not start from a KB journal")
        if any(o.kb_path for o in options):
            copy = _journal_at_start(doc, path, journal, tmp)
            options = [replace(o, kb_path=copy) if o.kb_path else o for o in options]
        return _rerun(rf, options)


def _rerun(rf: RunFolder, options: list[RunOptions]) -> Rerun:
    path, doc = rf.folder, rf.outcome
    tried = []
    for opts in options:
        try:
            again, run, rec = record_mission(rf.scenario, opts)
        except AspPomdpError as exc:  # options this scenario refuses: not the run's
            tried.append(f"target {opts.target!r}: {exc}")
            continue
        differs = [k for k in _SAME if again.get(k) != doc.get(k)]
        if not differs and _close(again.get("time_units"), doc.get("time_units")):
            return Rerun(path, doc, rf.trace_ticks, run, rec)
        tried.append(", ".join(f"{k} {again.get(k)!r} not {doc.get(k)!r}" for k in differs))
    raise ExplainError(
        f"{path / 'outcome.json'}: re-running seed {doc['seed']} does not reproduce the run "
        f"({'; '.join(t for t in tried if t) or 'time_units differ'}); it was made with "
        "options the outcome does not record (--knowledge, --time-limit, --kb)"
    )


def _close(a: Any, b: Any) -> bool:
    if not isinstance(a, (int, float)) or not isinstance(b, (int, float)):
        return a == b
    return abs(float(a) - float(b)) <= 1e-5 * max(1.0, abs(float(b)))
