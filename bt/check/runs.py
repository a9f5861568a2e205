"""Run a scenario file's expectations and judge them.

Every file is loaded and validated, and one world is drawn per expectation, before any mission
runs or any folder is written, so bad input is refused (exit 2) with nothing done. Each seed of
an expectation is one mission, built by :func:`bt.runner.build_run` exactly as ``asppomdp run``
builds it, and writes a run folder (``outcome.json``, ``trace.jsonl``, ``mission.png``) under
``<out>/<file>/expect-<i>/seed-<n>/``. A run meets its expectation when it meets every per-run
bound; the expectation passes when the share of its runs that do is at least ``min_success``.
"""

from __future__ import annotations

import time
from collections import Counter
from collections.abc import Callable, Sequence
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import tomllib

from asppomdp.errors import AspPomdpError, ScenarioError
from robot.scenario.expect import Expectation, KBAtom
from robot.scenario.load import Scenario, load_scenario, resolve_scenario_path

#: slack on the share of seeds, so 0.6 of 5 seeds (3 runs) is met by 3 runs in floating point
_SHARE_EPS = 1e-9


@dataclass(frozen=True)
class ScenarioFile:
    """A validated scenario file and where its runs go (``None``: no run folders)."""

    path: Path
    scenario: Scenario
    out_dir: Path | None

    def run_dir(self, e: Expectation, seed: int | None = None) -> Path | None:
        if self.out_dir is None:
            return None
        d = self.out_dir / f"expect-{e.index}"
        return d if seed is None else d / f"seed-{seed}"


@dataclass(frozen=True)
class RunTask:
    """One mission of one expectation: plain data, so a worker process can take it."""

    path: str
    key: str  # the expectation's key, ``expect[i]``
    seed: int
    sim: str
    target: str | None
    policy: str | None
    merge: str | None
    kb_atoms: tuple[tuple[str, str, bool], ...]  # (text, symbol, fluent) of each kb_holds atom
    run_dir: str | None

    @classmethod
    def of(cls, sf: ScenarioFile, e: Expectation, seed: int) -> RunTask:
        d = sf.run_dir(e, seed)
        atoms = tuple((a.text, str(a.symbol), a.fluent) for a in e.kb_holds)
        return cls(str(sf.path), e.key, seed, e.sim, e.target, e.policy, e.merge, atoms,
                   None if d is None else str(d))  # fmt: skip


@dataclass(frozen=True)
class RunRecord:
    """What one run measured, and which per-run bounds it missed."""

    seed: int
    target: str
    outcome: str
    error_cells: int | None
    time_units: float
    kb: dict[str, bool]  # kb_holds atom -> held at the end
    run_dir: str | None
    wall_s: float
    misses: tuple[str, ...] = ()
    # with several targets, each one's (target, outcome, error_cells, time_units): the bounds
    # apply to each
    targets: tuple[tuple[str, str, int | None, float], ...] = ()

    @property
    def met(self) -> bool:
        return not self.misses

    def each(self) -> tuple[tuple[str, str, int | None, float], ...]:
        """The run's targets as the bounds judge them: each of several, or the one."""
        return self.targets or ((self.target, self.outcome, self.error_cells, self.time_units),)


@dataclass(frozen=True)
class Criterion:
    """One bound of an expectation and what the runs measured against it."""

    key: str
    bound: Any
    met: int  # runs that meet it
    runs: int
    measured: str  # e.g. "max 41.2" or "found 4, timeout 1"

    def text(self) -> str:
        """``time_units <= 40: 4/5 (max 41.2)``: the bound, the runs meeting it, the measure."""
        if self.key == "outcome":
            bound = f"outcome {self.bound}"
        elif self.key == "max_error_cells":
            bound = f"error_cells <= {self.bound}"
        elif self.key == "max_time_units":
            bound = f"time_units <= {self.bound:g}"
        else:
            bound = self.key
        return f"{bound}: {self.met}/{self.runs} ({self.measured})"


@dataclass(frozen=True)
class ExpectResult:
    """The verdict on one expectation: ``pass``, ``fail`` or ``skip`` (another ``--sim``)."""

    file: str
    scenario: str
    expectation: Expectation
    status: str
    runs: tuple[RunRecord, ...] = ()
    criteria: tuple[Criterion, ...] = ()
    run_dir: str | None = None

    @property
    def share(self) -> float:
        return sum(r.met for r in self.runs) / len(self.runs) if self.runs else 0.0

    def success_text(self) -> str:
        """``success 4/5 = 0.80 >= 0.60``: the measured share against ``min_success``."""
        met = sum(r.met for r in self.runs)
        op = ">=" if self.status == "pass" else "<"
        return (
            f"success {met}/{len(self.runs)} = {self.share:.2f} {op} "
            f"{self.expectation.min_success:.2f}"
        )

    def measured_text(self) -> str:
        """Every bound with what was measured against it, on one line."""
        if self.status == "skip":
            return "skipped (--sim)"
        parts = [self.success_text()] + [c.text() for c in self.criteria]
        return "; ".join(parts)

    def wall_s(self) -> float:
        return sum(r.wall_s for r in self.runs)


@dataclass
class Plan:
    """The validated files and their expectations in file order, each to run or to skip."""

    files: list[ScenarioFile]
    entries: list[tuple[ScenarioFile, Expectation, bool]] = field(default_factory=list)

    @property
    def selected(self) -> list[tuple[ScenarioFile, Expectation]]:
        return [(sf, e) for sf, e, run in self.entries if run]

    def tasks(self) -> list[RunTask]:
        return [RunTask.of(sf, e, seed) for sf, e in self.selected for seed in e.seeds]


# --------------------------------------------------------------------------- finding the files
def has_expectations(path: Path) -> bool:
    """True when the TOML file holds ``[[expect]]`` tables (its other content is not checked)."""
    try:
        raw = tomllib.loads(path.read_text(encoding="utf-8"))
    except tomllib.TOMLDecodeError as exc:
        raise ScenarioError(str(path), "toml", f"not valid TOML: {exc}") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise ScenarioError(str(path), "file", f"cannot read: {exc}") from None
    return "expect" in raw


def find_files(args: Sequence[str]) -> list[Path]:
    """The scenario files named by ``args``: files as given (or bundled names), and under each
    folder every ``*.toml`` that holds ``[[expect]]`` tables (recursively, sorted; hidden files
    and folders, such as a virtual environment's, left out)."""
    if not args:
        raise AspPomdpError("check: name at least one scenario file or folder")
    out: list[Path] = []
    for a in args:
        p = Path(a)
        if p.is_dir():
            found = [
                f
                for f in sorted(p.rglob("*.toml"))
                if not any(part.startswith(".") for part in f.relative_to(p).parts)
                and has_expectations(f)
            ]
            if not found:
                raise ScenarioError(a, "expect", "no scenario file with [[expect]] tables here")
            out += found
        else:
            out.append(resolve_scenario_path(a))
    seen: set[Path] = set()
    unique = []
    for f in out:
        key = f.resolve()
        if key not in seen:
            seen.add(key)
            unique.append(f)
    return unique


def load_files(
    args: Sequence[str], out_dir: Path | None = None, need_expectations: bool = True
) -> list[ScenarioFile]:
    """Load and check every file named by ``args``, and draw one world per expectation (what
    only a draw shows, such as a room too full for its objects)."""
    files: list[ScenarioFile] = []
    stems: Counter[str] = Counter()
    for path in find_files(args):
        scenario = load_scenario(path)
        if need_expectations and not scenario.expectations:
            raise ScenarioError(str(path), "expect", "the file has no [[expect]] tables")
        for e in scenario.expectations:
            draw_world(scenario, e)
        stems[path.stem] += 1
        name = path.stem if stems[path.stem] == 1 else f"{path.stem}-{stems[path.stem]}"
        files.append(ScenarioFile(path, scenario, None if out_dir is None else out_dir / name))
    return files


def draw_world(scenario: Scenario, e: Expectation) -> None:
    """Draw the world of ``e``'s first seed (raises the ScenarioError a run would)."""
    import numpy as np

    from robot.scenario.expect import target_list
    from robot.scenario.worlds import build_world

    targets = target_list(e.target) if e.target else None
    build_world(scenario, np.random.default_rng(e.seeds[0]), targets=targets)


def plan(args: Sequence[str], sim: str | None = None, out_dir: Path | None = None) -> Plan:
    """The files named by ``args``, checked, with the expectations of ``sim`` (all when
    ``None``) to run and the others to skip."""
    files = load_files(args, out_dir)
    p = Plan(files)
    for sf in files:
        for e in sf.scenario.expectations:
            p.entries.append((sf, e, sim is None or e.sim == sim))
    if not p.selected:
        raise AspPomdpError(f"check: no [[expect]] table with sim = {sim!r} in the files given")
    return p


# --------------------------------------------------------------------------- running
def run_task(task: RunTask, scenario: Scenario | None = None) -> RunRecord:
    """Run one mission of one expectation (in this process) and measure it; judging is left to
    :func:`judge_run`, in the process that holds the expectation."""
    import clingo
    import py_trees

    from bt.record.viewer import write_viewer
    from bt.runner import RunOptions, build_run, run_mission, write_artifacts

    t0 = time.perf_counter()
    if scenario is None:
        scenario = load_scenario(task.path)
    # a fresh blackboard, whatever ran before in this process: same seed, same run
    py_trees.blackboard.Blackboard.clear()
    opts = RunOptions(
        sim=task.sim, seed=task.seed, target=task.target, policy=task.policy, merge=task.merge
    )
    run = build_run(scenario, opts)
    run_dir = Path(task.run_dir) if task.run_dir else None
    if run_dir is not None:
        run_dir.mkdir(parents=True, exist_ok=True)
        with open(run_dir / "trace.jsonl", "w", encoding="utf-8") as trace:
            doc = run_mission(run, trace=trace, frames_dir=run_dir / "frames")
        write_artifacts(run, doc, run_dir)
        write_viewer(run_dir / "trace.jsonl", outcome=doc)  # the run folder's viewer.html
    else:
        doc = run_mission(run)
    kb = run.mission.kb  # the mission closed its journal, not its answer sets
    held: dict[str, bool] = {}
    for text, symbol, fluent in task.kb_atoms:
        atom = KBAtom(text, clingo.parse_term(symbol), fluent)
        if fluent:
            held[text] = kb.holds(atom.holds_at(kb.current_step)) is True
        else:
            held[text] = symbol in kb.answer_set()
    return RunRecord(
        seed=task.seed,
        target=doc["target"],
        outcome=doc["outcome"],
        error_cells=doc["error_cells"],
        time_units=float(doc["time_units"]),
        targets=tuple(
            (t["target"], t["outcome"], t["error_cells"], float(t["time_units"]))
            for t in doc["targets"]
        )
        if len(doc["targets"]) > 1
        else (),
        kb=held,
        run_dir=task.run_dir,
        wall_s=time.perf_counter() - t0,  # building, running and writing the run
    )


def _num(x: float) -> str:
    return f"{round(x, 2):g}"


def judge_run(e: Expectation, r: RunRecord) -> RunRecord:
    """``r`` with the per-run bounds of ``e`` it misses, each as measured against the bound."""
    misses = []
    for name, outcome, error, units in r.each():
        who = f"{name}: " if r.targets else ""
        if e.outcome is not None and outcome != e.outcome:
            misses.append(f"{who}outcome {outcome}, not {e.outcome}")
        if e.max_error_cells is not None:
            if error is None:
                misses.append(f"{who}no error_cells (outcome {outcome}), bound {e.max_error_cells}")
            elif error > e.max_error_cells:
                misses.append(f"{who}error_cells {error} > {e.max_error_cells}")
        if e.max_time_units is not None and units > e.max_time_units:
            misses.append(f"{who}time_units {_num(units)} > {e.max_time_units:g}")
    for atom in e.kb_holds:
        if not r.kb.get(atom.text, False):
            misses.append(f"the KB does not hold {atom.text}")
    return replace(r, misses=tuple(misses))


def judge(sf: ScenarioFile, e: Expectation, runs: Sequence[RunRecord]) -> ExpectResult:
    """The verdict on ``e`` over its runs, with each bound's measurement."""
    n = len(runs)
    criteria: list[Criterion] = []
    # a run meets a bound when each of its targets does (the measures count every target)
    if e.outcome is not None:
        counts = Counter(t[1] for r in runs for t in r.each())
        measured = ", ".join(f"{k} {v}" for k, v in counts.most_common())
        met = sum(1 for r in runs if all(t[1] == e.outcome for t in r.each()))
        criteria.append(Criterion("outcome", e.outcome, met, n, measured))
    if e.max_error_cells is not None:
        bound = e.max_error_cells
        errors = [t[2] for r in runs for t in r.each() if t[2] is not None]
        met = sum(1 for r in runs if all(t[2] is not None and t[2] <= bound for t in r.each()))
        measured = f"max {max(errors)}" if errors else "no claim"
        claimless = sum(1 for r in runs for t in r.each()) - len(errors)
        if errors and claimless:
            measured += f", {claimless} without a claim"
        criteria.append(Criterion("max_error_cells", e.max_error_cells, met, n, measured))
    if e.max_time_units is not None:
        worst = max(t[3] for r in runs for t in r.each())
        met = sum(1 for r in runs if all(t[3] <= e.max_time_units for t in r.each()))
        criteria.append(Criterion("max_time_units", e.max_time_units, met, n, f"max {_num(worst)}"))
    if e.kb_holds:
        met = sum(1 for r in runs if all(r.kb.get(a.text, False) for a in e.kb_holds))
        missing = Counter(a.text for r in runs for a in e.kb_holds if not r.kb.get(a.text, False))
        measured = (
            "all held" if not missing
            else ", ".join(f"{k} missing in {v}" for k, v in missing.items())
        )  # fmt: skip
        criteria.append(Criterion("kb_holds", [a.text for a in e.kb_holds], met, n, measured))
    share = sum(r.met for r in runs) / n
    status = "pass" if share + _SHARE_EPS >= e.min_success else "fail"
    d = sf.run_dir(e)
    return ExpectResult(
        file=str(sf.path),
        scenario=sf.scenario.name,
        expectation=e,
        status=status,
        runs=tuple(runs),
        criteria=tuple(criteria),
        run_dir=None if d is None else str(d),
    )


def execute(
    p: Plan,
    jobs: int = 1,
    on_run: Callable[[RunRecord], None] | None = None,
) -> list[ExpectResult]:
    """Run every selected expectation (``jobs`` worker processes) and judge it; the others come
    back with status ``skip``. Results are in the plan's order; runs in seed order."""
    if jobs < 1:
        raise AspPomdpError(f"--jobs: {jobs} is not a positive number of workers")
    tasks = p.tasks()
    jobs = min(jobs, len(tasks))
    records: list[RunRecord] = []
    if jobs <= 1:
        by_path = {str(sf.path): sf.scenario for sf in p.files}
        for t in tasks:
            records.append(run_task(t, by_path[t.path]))
            if on_run is not None:
                on_run(records[-1])
    else:
        with ProcessPoolExecutor(max_workers=jobs) as pool:
            for rec in pool.map(run_task, tasks):
                records.append(rec)
                if on_run is not None:
                    on_run(rec)
    by_key: dict[tuple[str, str], list[RunRecord]] = {}
    for t, rec in zip(tasks, records):
        by_key.setdefault((t.path, t.key), []).append(rec)
    results = []
    for sf, e, selected in p.entries:
        if not selected:
            results.append(ExpectResult(str(sf.path), sf.scenario.name, e, "skip"))
            continue
        runs = [judge_run(e, r) for r in by_key[(str(sf.path), e.key)]]
        results.append(judge(sf, e, runs))
    return results


__all__ = ["ExpectResult", "Plan", "RunRecord", "RunTask", "execute", "plan", "run_task"]
