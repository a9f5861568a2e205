"""``asppomdp experiment NAME``: rerun one of the paper's experiments (DESIGN 10).

Writes ``trials.csv`` (one row per trial), ``summary.json`` and ``NAME.png`` into ``--out``
(default ``runs/experiments/NAME-<timestamp>/``), with a progress bar on stderr.

``asppomdp experiment all`` runs the six in one pool, with one progress bar: each
experiment's files go to ``OUT/NAME/``, and ``OUT/index.json`` and ``OUT/index.md`` list
them with their headline figures and the wall time. ``--trials`` sets the trials per point of
the grid experiments; ``--robot-trials`` those of robot-baselines (30 a target by default).
``--sim grid|bullet`` runs every trial on one backend instead of each experiment's own.

Each finished trial is appended to ``OUT/checkpoint.jsonl`` as it ends
(:mod:`bt.experiments.checkpoint`): a run that is stopped (a killed job, a closed laptop) goes on
with the same command plus ``--resume``, and runs only the trials it lacks. The checkpoint is
removed once the results are written.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time
from dataclasses import replace
from pathlib import Path

from bt.cli._common import add_json_flag, print_json, unwritable


def add_parser(sub: argparse._SubParsersAction) -> None:
    from bt.experiments import EXPERIMENTS

    p = sub.add_parser("experiment", help="rerun one of the paper's experiments")
    p.add_argument("name", choices=[*sorted(EXPERIMENTS), "all"], help="which experiment")
    p.add_argument("--trials", type=int, help="trials per point (default: 5000; 30 a target "
                   "for robot-baselines)")  # fmt: skip
    p.add_argument("--robot-trials", type=int, help="with 'all': trials a target of "
                   "robot-baselines (default 30)")  # fmt: skip
    p.add_argument("--jobs", type=int, default=os.cpu_count() or 1, help="worker processes")
    p.add_argument("--executor", choices=("local", "ray"), default="local")
    p.add_argument("--ray-timeout", type=float, default=30.0, metavar="SECONDS", help="with "
                   "--executor ray: how long the cluster of RAY_ADDRESS may take to answer "
                   "(30)")  # fmt: skip
    p.add_argument("--seed", type=int, default=0, help="seed of the first trial")
    p.add_argument("--scenario", help="scenario file or bundled name (default: office)")
    p.add_argument("--targets", help="comma-separated target objects (robot-baselines)")
    p.add_argument("--sim", choices=("grid", "bullet"), help="run every trial on this backend "
                   "(default: each experiment's own: PyBullet for robot-baselines, the grid for "
                   "the others), e.g. robot-baselines on the grid in seconds, or a few trials of "
                   "a grid experiment in PyBullet to check the grid against it")  # fmt: skip
    p.add_argument("--planner", choices=("none", "asp"), help="search the rooms of an ASP plan "
                   "in turn (asp) or not (none, the paper's and the default) in every trial; "
                   "'planning' runs both")  # fmt: skip
    p.add_argument("--out", metavar="DIR", help="result folder")
    p.add_argument("--resume", action="store_true", help="go on with the stopped run in --out "
                   "(its checkpoint.jsonl): run only the trials it lacks")  # fmt: skip
    p.add_argument("--report-done", action="store_true", help="with --resume: run nothing; "
                   "write the results of each experiment whose trials are all in the checkpoint "
                   "(a run still going, or stopped) and say what the others lack")  # fmt: skip
    add_json_flag(p)
    p.set_defaults(func=run)


def _count(value: int | None, default: int, flag: str) -> int:
    from asppomdp.errors import AspPomdpError

    n = default if value is None else value
    if n < 1:
        raise AspPomdpError(f"{flag}: {n} is not a positive number of trials")
    return n


def run(args: argparse.Namespace) -> int:
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TimeRemainingColumn

    from asppomdp.errors import AspPomdpError
    from bt.experiments import EXPERIMENTS
    from bt.experiments.checkpoint import Checkpoint, ordered, spec_key
    from bt.experiments.trials import TrialSpec, execute, progress_lines
    from robot.scenario.load import load_scenario

    paper = sorted(n for n, e in EXPERIMENTS.items() if e.in_all)
    names = paper if args.name == "all" else [args.name]
    if args.jobs < 1:
        raise AspPomdpError(f"--jobs: {args.jobs} is not a positive number of workers")
    if not args.ray_timeout > 0:  # NaN too
        raise AspPomdpError(
            f"--ray-timeout: {args.ray_timeout} is not a positive number of seconds"
        )
    if args.robot_trials is not None and args.name != "all":
        raise AspPomdpError("--robot-trials: only with 'experiment all' (use --trials)")
    targets = tuple(t.strip() for t in args.targets.split(",")) if args.targets else None
    plan = []  # (experiment, trials per point, specs)
    for name in names:
        exp = EXPERIMENTS[name]
        if args.name == "all" and exp.sim == "bullet":
            trials = _count(args.robot_trials, exp.default_trials, "--robot-trials")
        else:
            trials = _count(args.trials, exp.default_trials, "--trials")
        load_scenario(args.scenario or exp.scenario)  # refuse a bad scenario before any trial
        specs = exp.specs(trials, args.seed, args.scenario, targets)
        if args.sim is not None:
            specs = [replace(s, sim=args.sim) for s in specs]
        if args.planner is not None and exp.name != "planning":
            specs = [replace(s, planner=args.planner) for s in specs]
        plan.append((exp, trials, specs))
    stamp = time.strftime("%Y%m%d-%H%M%S")
    label = "all" if args.name == "all" else names[0]
    if args.resume and not args.out:
        raise AspPomdpError("--resume: name the stopped run's folder with --out")
    out = Path(args.out) if args.out else Path("runs") / "experiments" / f"{label}-{stamp}"
    if (why := unwritable(out, "folder")) is not None:
        raise AspPomdpError(f"--out: {why}")
    all_specs = [spec for _, _, specs in plan for spec in specs]
    checkpoint = Checkpoint(out)
    if checkpoint.exists() and not args.resume:
        raise AspPomdpError(
            f"--out: {checkpoint.path} holds a stopped run: add --resume to go on with it, or "
            "choose another folder"
        )
    if args.report_done and not args.resume:
        raise AspPomdpError("--report-done: only with --resume (it reads the run's checkpoint)")
    done = checkpoint.load(all_specs) if args.resume else {}
    if args.resume and not checkpoint.exists():
        print(f"{label}: --resume: {checkpoint.path} holds no trials; starting afresh",
              file=sys.stderr)  # fmt: skip
    if args.report_done:
        return _report_done(plan, done, out, args)
    # seed by seed, every point of a seed together: a stopped run then holds whole seeds of
    # every point, which --report-done can summarise as a smaller run (rows are written in
    # spec order whatever the order they ran in)
    remaining = sorted((s for s in all_specs if spec_key(s) not in done), key=lambda s: s.seed)
    if done:
        print(f"{label}: resuming, {len(done)} of {len(all_specs)} trials already done",
              file=sys.stderr)  # fmt: skip
    t0 = time.perf_counter()
    tty = sys.stderr.isatty()
    # without a terminal (a log file, CI) the bar is off: a plain line every 5%
    log_line = progress_lines(label, len(remaining))

    # what made the trials, read before they run (the checkout may change while they do)
    meta = _meta(args, plan)
    with Progress(
        "[progress.description]{task.description}",
        BarColumn(),
        MofNCompleteColumn(),
        TimeRemainingColumn(),
        transient=args.json,
        disable=not tty,
    ) as progress:
        task = progress.add_task(label, total=len(all_specs), completed=len(done))

        def advance(spec: TrialSpec, row: dict) -> None:
            checkpoint.append(spec, row)
            progress.advance(task)
            if not tty:
                log_line(row)

        try:
            new = (
                execute(remaining, args.jobs, args.executor, advance, args.ray_timeout)
                if remaining
                else []
            )
        finally:
            checkpoint.close()
    rows = ordered(all_specs, done, remaining, new)
    wall = round(time.perf_counter() - t0, 3)
    by_name: dict[str, list[dict]] = {name: [] for name in names}
    for row in rows:
        by_name[row["experiment"]].append(row)
    if done:
        meta["resumed_trials"] = len(done)  # the wall time is this invocation's
    if args.name != "all":
        exp, trials, _ = plan[0]
        summary = _write(exp, by_name[exp.name], out, trials, args.scenario, meta, wall)
        checkpoint.remove()
        if args.json:
            print_json(summary)
        else:
            _print(summary, out)
        return 0
    summaries = [
        _write(exp, by_name[exp.name], out / exp.name, trials, args.scenario, meta, None)
        for exp, trials, _ in plan
    ]
    index = _index(summaries, wall, meta, out)
    checkpoint.remove()
    if args.json:
        print_json(index)
    else:
        for summary in summaries:
            _print(summary, out / summary["experiment"])
        print(f"all: {len(all_specs)} trials in {wall:.0f} s; index: {out / index['files']['md']}")
    return 0


def _meta(args: argparse.Namespace, plan: list) -> dict:
    """What every summary of a run records of how it ran, and what made it (the version, the
    source commit, the sensing models)."""
    from bt.experiments.provenance import provenance

    scenarios = [args.scenario or exp.scenario for exp, _, _ in plan]
    return {
        "seed0": args.seed,
        "executor": args.executor,
        "jobs": args.jobs,
        "provenance": provenance(scenarios),
    }


def _report_done(plan: list, done: dict, out: Path, args: argparse.Namespace) -> int:
    """``--report-done``: the results of every experiment the checkpoint holds whole; the
    checkpoint is left as it is (the run may still be going).

    An experiment it holds in part is summarised on its first ``k`` trials a point, the
    longest run of seeds from the first that every point holds (``seeds_done``), in
    ``partial-K/`` beside where its whole results would go: the same paired design as the
    whole run, at ``k`` trials a point."""
    from bt.experiments.checkpoint import spec_key

    meta = {**_meta(args, plan), "partial_run": True}
    entries = []
    for exp, trials, specs in plan:
        keys = [spec_key(s) for s in specs]
        have = sum(k in done for k in keys)
        entry: dict = {"experiment": exp.name, "trials": len(keys), "done": have}
        folder = out / exp.name if args.name == "all" else out
        if have == len(keys):
            rows = [done[k] for k in keys]
            written = _write(exp, rows, folder, trials, args.scenario, meta, None)
            entry["files"] = _under(written["files"], folder, out)
        elif have:
            first, seeds = _whole_seeds(specs, keys, done)
            entry["seeds_done"] = seeds
            if seeds:
                rows = [done[k] for s, k in zip(specs, keys) if s.seed < first + seeds]
                part = {**meta, "of_trials_per_point": trials}
                written = _write(exp, rows, folder / f"partial-{seeds}", seeds, args.scenario,
                                 part, None)  # fmt: skip
                entry["partial_files"] = _under(written["files"], folder / f"partial-{seeds}", out)
        entries.append(entry)
    if args.json:
        print_json({"experiments": entries, "out": str(out)})
    else:
        for e in entries:
            state = f"written to {out / e['files']['summary']}" if "files" in e else (
                f"{e['trials'] - e['done']} trials to go")  # fmt: skip
            if "partial_files" in e:
                where = out / e["partial_files"]["summary"]
                state += f"; its first {e['seeds_done']} trials a point written to {where}"
            print(f"{e['experiment']}: {e['done']}/{e['trials']} trials done, {state}")
    return 0


def _under(files: dict[str, str], folder: Path, out: Path) -> dict[str, str]:
    """``files`` (relative to ``folder``) relative to ``out``."""
    return {k: (folder / v).relative_to(out).as_posix() for k, v in files.items()}


def _whole_seeds(specs: list, keys: list[str], done: dict) -> tuple[int, int]:
    """The experiment's first seed, and how many seeds from it every one of its points holds."""
    missing = [s.seed for s, k in zip(specs, keys) if k not in done]
    first = min(s.seed for s in specs)
    return first, (min(missing) if missing else max(s.seed for s in specs) + 1) - first


def _write(
    exp: object,
    rows: list[dict],
    out: Path,
    trials: int,
    scenario: str | None,
    meta: dict,
    wall: float | None,
) -> dict:
    """One experiment's summary, CSV and PNG in ``out``; the summary document."""
    from bt.experiments import Experiment
    from bt.experiments.report import plot, summarise, write_csv

    assert isinstance(exp, Experiment)
    summary = summarise(exp, rows)
    summary.update({"trials_per_point": trials, "scenario": scenario or exp.scenario, **meta})
    # the others took another threshold's mission (bt/experiments/trials.py, run_group)
    ran = [r for r in rows if r.get("same_as") is None]
    if len(ran) < len(rows):
        summary["trials_reused"] = len(rows) - len(ran)
    if wall is not None:
        summary["wall_s"] = wall
    else:  # run in a shared pool: the trials' own time, summed over workers
        summary["trial_wall_s_sum"] = round(sum(float(r.get("wall_s") or 0.0) for r in ran), 3)
    out.mkdir(parents=True, exist_ok=True)
    write_csv(out / "trials.csv", rows)
    png = plot(exp, rows, summary, out / f"{exp.name}.png")
    # relative to the summary's folder: a record names no path of the machine that made it
    summary["files"] = {
        "csv": "trials.csv",
        "summary": "summary.json",
        "plot": png.relative_to(out).as_posix(),
    }
    (out / "summary.json").write_text(json.dumps(summary, indent=2) + "\n")
    return summary


#: The summary keys an index shows beside each experiment's points, when it has them.
_HEADLINES = ("time_ratio_vs_ours", "share_error_le_5", "share_done_within_75")


def _index(summaries: list[dict], wall: float, meta: dict, out: Path) -> dict:
    """``index.json`` and ``index.md`` for ``experiment all``: every experiment's points, its
    headline figures and files, and the whole run's wall time."""
    from bt.experiments.report import markdown_table

    entries = []
    for s in summaries:
        entry = {
            "experiment": s["experiment"],
            "paper": s["paper"],
            "trials_per_point": s["trials_per_point"],
            "points": s["points"],
            "files": {k: f"{s['experiment']}/{v}" for k, v in s["files"].items()},
        }
        entry.update({k: s[k] for k in _HEADLINES if k in s})
        entries.append(entry)
    doc = {"experiments": entries, "wall_s": wall, **meta}
    lines = [f"# asppomdp experiment all: {len(entries)} experiments in {wall:.0f} s", ""]
    for s, e in zip(summaries, entries):
        lines += [f"## {e['experiment']}", "", f"Paper: {e['paper']}. "
                  f"{e['trials_per_point']} trials a point.", "", markdown_table(s)]  # fmt: skip
        for k in _HEADLINES:
            if k in e:
                lines.append(f"\n{k}: `{json.dumps(e[k])}`")
        lines += ["", f"![{e['experiment']}]({e['files']['plot']})", ""]
    out.mkdir(parents=True, exist_ok=True)
    doc["files"] = {"json": "index.json", "md": "index.md"}
    (out / "index.json").write_text(json.dumps(doc, indent=2) + "\n")
    (out / "index.md").write_text("\n".join(lines) + "\n")
    return doc


def _print(summary: dict, folder: Path) -> None:
    from rich.console import Console
    from rich.table import Table

    points = summary["points"]
    first = next(iter(points.values()))
    cols = ["top1", "top2"] if "top1" in first else ["success", "time_units_mean", "spl_mean"]
    table = Table(title=f"{summary['experiment']} (paper: {summary['paper']})")
    table.add_column("point")
    table.add_column("trials", justify="right")
    for c in cols:
        table.add_column(c, justify="right")
    for label, p in points.items():
        table.add_row(label, str(p["trials"]), *(f"{p[c]:.3f}" if p[c] is not None else "-"
                                                  for c in cols))  # fmt: skip
    console = Console()
    console.print(table)
    for key in ("time_ratio_vs_ours", "share_error_le_5", "share_done_within_75"):
        if key in summary:
            console.print(f"{key}: {summary[key]}")
    for name, path in summary["files"].items():
        console.print(f"{name}: {folder / path}")
