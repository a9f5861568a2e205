"""Scale: grid missions on generated floors, from the office's 15x15 up to 60x60 cells.

Each size is ``ROWSxCOLS/ROOMS/OBJECTS`` (primary classes: one per ten objects, at least ten:
``robot.scenario.generate.default_classes``). For each seed ``s`` the floor is what
``asppomdp scenario generate --rooms ROOMS --size ROWSxCOLS --objects OBJECTS --seed s`` writes,
and the mission is what ``asppomdp run FILE --sim grid --seed s`` runs (world, target, start
and every choice drawn from ``s``; the scenario's defaults: knowledge 0.5, a human near half
the time). **Time limit**: 100 units x rows x cols / 225 (the office's 100 units on its 15x15
cells), written into each generated scenario (``robot.scenario.generate.time_limit_units``).

Per size, over the seeds:

* ``s_per_decision``: mission wall time (build and run, as ``benchmarks/mission.py`` times
  it) summed over missions, over their decisions summed; ``cpu_s_per_decision``: the same in
  this process's CPU time (steadier than wall time on a shared machine);
  ``s_per_decision_median``: the median over missions of each one's wall time per decision
  (long missions weigh less: a KB's steps, and so its tells, grow with the mission);
  ``planning_s_per_decision``: the missions' own planning seconds per decision;
* ``mission_wall_s``: median and mean mission wall time; ``build_s_median``: its share
  spent building the mission (world, KB, action set, the grid backend's sensing);
* ``kb_ground_ms``: build the mission's KB (statics, the known objects' rooms at step 1) and
  solve it, median over seeds; ``kb_tell_ms``: tell one seen object's room at a new step and
  read the locations again, median over ten tells at steps 2..11 of each seed's KB;
* ``peak_rss_mb``: peak resident memory of the worker process that ran the size (each size
  runs in a fresh process, after a warm-up office mission);
* ``success``: share of missions that localized their target (claimed within one cell);
  ``stopped_by_max_steps``: timeouts that came before the time limit, from the mission's cap of
  ``MissionConfig.max_steps`` actions (400), which the large floors' limits can outlast.

The same figures for a bundled scenario (``--reference``, default the office; its target
drawn from each seed, as on generated floors) are reported beside the sizes, outside the fit.
``growth`` fits log(s_per_decision) against log(cells) over the sizes: the slope, and the
factor per 10x cells (the issue asks for at most 3). Prints a table (stdout; on stderr with
``--json``, which prints the JSON document on stdout) and writes a log-log PNG of per-decision
wall time against cells. Progress goes to stderr.

    python benchmarks/scale.py --json [--seeds 0-4] [--sizes 15x15/4/50,25x25/8/100]
        [--reference office] [--out benchmarks/results/scale.png]
"""

from __future__ import annotations

import argparse
import json
import math
import os
import resource
import statistics
import sys
import time
from collections import Counter
from concurrent.futures import ProcessPoolExecutor
from multiprocessing import get_context
from pathlib import Path
from typing import Any

from robot.scenario.expect import parse_seed_text

DEFAULT_SIZES = "15x15/4/50,25x25/8/100,41x56/20/200,60x60/30/300"
REPO = Path(__file__).resolve().parent.parent
DEFAULT_PNG = REPO / "benchmarks" / "results" / "scale.png"
TIME_LIMIT_RULE = "100 units x rows x cols / 225 (the office's 100 units on 15x15)"
TELLS = 10


def _sizes(text: str, seeds: list[int]) -> list[dict[str, Any]]:
    from robot.scenario.generate import parse_size

    out = []
    for item in text.split(","):
        parts = item.strip().split("/")
        if len(parts) != 3:
            raise SystemExit(f"--sizes: {item!r} is not ROWSxCOLS/ROOMS/OBJECTS")
        shape = parse_size(parts[0])
        label = f"{shape[0]}x{shape[1]}/{int(parts[1])}/{int(parts[2])}"
        out.append(
            {"label": label, "shape": shape, "rooms": int(parts[1]), "objects": int(parts[2]),
             "seeds": seeds}
        )  # fmt: skip
    return out


def _kb_times(scenario: Any, world: Any) -> tuple[float, list[float]]:
    """Ground-and-solve of the mission's KB, then TELLS seen-object tells at new steps (ms)."""
    from bt.knowledge import build_kb
    from reasoning.facts import holds_in

    t0 = time.perf_counter()
    kb = build_kb(scenario, world, None)
    kb.known_locations(1)
    ground_ms = (time.perf_counter() - t0) * 1e3
    rooms = world.floorplan.rooms
    tells = []
    try:
        for i, obj in enumerate(o for o in world.objects if o.name != world.target.name):
            if i >= TELLS:
                break
            step = kb.current_step + 1
            other = rooms[(rooms.index(obj.room) + 1) % len(rooms)]
            t0 = time.perf_counter()
            kb.tell(holds_in(obj.name, other, step), source="sensor", confidence=0.9)
            located = kb.known_locations(step)
            tells.append((time.perf_counter() - t0) * 1e3)
            assert located[obj.name] == other
    finally:
        kb.close()
    return ground_ms, tells


def _scenario(task: dict[str, Any], seed: int) -> Any:
    """The seed's generated floor, or the bundled scenario of a reference row."""
    import tomllib

    from robot.scenario.generate import GenerateRequest, generate_scenario
    from robot.scenario.load import load_scenario, parse_scenario

    if "bundled" in task:
        return load_scenario(task["bundled"])
    req = GenerateRequest(task["rooms"], task["shape"], task["objects"], seed=seed)
    return parse_scenario(tomllib.loads(generate_scenario(req)), f"generated {task['label']}")


def run_size(task: dict[str, Any]) -> dict[str, Any]:
    """Every seed's floor and mission of one size (or of a bundled reference scenario, its
    target drawn from the seed as on generated floors), in this (fresh) process."""
    import numpy as np

    from bt.runner import RunOptions, build_run, run_mission
    from robot.scenario.load import load_scenario
    from robot.scenario.worlds import build_world

    label, seeds = task["label"], task["seeds"]
    target = "*" if "bundled" in task else None
    run_mission(build_run(load_scenario("office"), RunOptions(sim="grid", seed=0, target="*")))
    runs, grounds, tells = [], [], []
    for seed in seeds:
        scenario = _scenario(task, seed)
        world = build_world(
            scenario, np.random.default_rng(seed), targets=[target] if target else None
        )
        ground_ms, tell_ms = _kb_times(scenario, world)
        grounds.append(ground_ms)
        tells += tell_ms
        t0, c0 = time.perf_counter(), time.process_time()
        mission = build_run(scenario, RunOptions(sim="grid", seed=seed, target=target))
        built = time.perf_counter() - t0
        doc = run_mission(mission)
        wall, cpu = time.perf_counter() - t0, time.process_time() - c0
        runs.append(
            {
                "seed": seed,
                "target": doc["target"],
                "outcome": doc["outcome"],
                "success": doc["success"],
                "error_cells": doc["error_cells"],
                "time_units": doc["time_units"],
                "decisions": doc["decisions"],
                "human_queries": doc["human_queries"],
                "planning_s_per_decision": doc["planning_s_per_decision"],
                "build_s": round(built, 4),
                "wall_s": round(wall, 4),
                "cpu_s": round(cpu, 4),
            }
        )
        print(
            f"[scale] {label} seed {seed}: {doc['outcome']} err={doc['error_cells']} "
            f"{doc['time_units']:.0f} units, {doc['decisions']} decisions, "
            f"{doc['human_queries']} questions, {wall:.2f} s",
            file=sys.stderr,
            flush=True,
        )
    walls = [r["wall_s"] for r in runs]
    decisions = sum(r["decisions"] for r in runs)
    planning = sum(r["planning_s_per_decision"] * r["decisions"] for r in runs)
    plan = scenario.floorplan
    return {
        "size": label,
        "rows": plan.shape[0],
        "cols": plan.shape[1],
        "cells": plan.shape[0] * plan.shape[1],
        "rooms": len(plan.rooms),
        "objects": len(world.objects),
        "classes": len(scenario.hierarchy.primary),
        "time_limit_units": scenario.time_limit_units,
        "missions": len(runs),
        "success": round(sum(r["success"] for r in runs) / len(runs), 4),
        "outcomes": dict(Counter(r["outcome"] for r in runs)),
        # timeouts before the time limit: the mission's action cap (MissionConfig.max_steps)
        "stopped_by_max_steps": sum(
            r["outcome"] == "timeout" and r["time_units"] < (scenario.time_limit_units or math.inf)
            for r in runs
        ),
        "s_per_decision": round(sum(walls) / max(1, decisions), 6),
        "cpu_s_per_decision": round(sum(r["cpu_s"] for r in runs) / max(1, decisions), 6),
        "s_per_decision_median": round(
            statistics.median(r["wall_s"] / max(1, r["decisions"]) for r in runs), 6
        ),
        "planning_s_per_decision": round(planning / max(1, decisions), 6),
        "mission_wall_s_median": round(statistics.median(walls), 4),
        "mission_wall_s_mean": round(statistics.fmean(walls), 4),
        "build_s_median": round(statistics.median(r["build_s"] for r in runs), 4),
        "decisions_mean": round(decisions / len(runs), 2),
        "time_units_mean": round(statistics.fmean(r["time_units"] for r in runs), 2),
        "human_queries_mean": round(statistics.fmean(r["human_queries"] for r in runs), 2),
        "kb_ground_ms": round(statistics.median(grounds), 2),
        "kb_tell_ms": round(statistics.median(tells), 2),
        "peak_rss_mb": round(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024, 1),
        "runs": runs,
    }


def _in_fresh_process(task: dict[str, Any]) -> dict[str, Any]:
    """One size in a process of its own (spawned), so its peak memory is its own."""
    with ProcessPoolExecutor(max_workers=1, mp_context=get_context("spawn")) as pool:
        return pool.submit(run_size, task).result()


def growth(rows: list[dict[str, Any]], key: str = "s_per_decision") -> dict[str, Any] | None:
    """Least-squares slope of log(rows[key]) on log(cells), and the factor per 10x cells."""
    if len({r["cells"] for r in rows}) < 2 or any(r[key] <= 0 for r in rows):
        return None
    pts = [(math.log10(r["cells"]), math.log10(r[key])) for r in rows]
    mx = statistics.fmean(x for x, _ in pts)
    my = statistics.fmean(y for _, y in pts)
    slope = sum((x - mx) * (y - my) for x, y in pts) / sum((x - mx) ** 2 for x, _ in pts)
    first, last = rows[0], rows[-1]
    return {
        "loglog_slope": round(slope, 4),
        "per_10x_cells": round(10**slope, 3),
        "cells_ratio_last_first": round(last["cells"] / first["cells"], 3),
        "ratio_last_first": round(last[key] / first[key], 3),
    }


def plot(rows: list[dict[str, Any]], path: Path, seeds: list[int]) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import matplotlib.ticker

    cells = [r["cells"] for r in rows]
    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    ax.loglog(cells, [r["s_per_decision"] * 1e3 for r in rows], "o-", label="mission wall")
    ax.loglog(cells, [r["cpu_s_per_decision"] * 1e3 for r in rows], "^-", label="mission CPU")
    ax.loglog(
        cells, [r["planning_s_per_decision"] * 1e3 for r in rows], "s--", label="planning only"
    )
    x0, y0 = cells[0], rows[0]["s_per_decision"] * 1e3
    xs = [x0, max(cells)]
    ax.loglog(xs, [y0 * (x / x0) ** math.log10(3) for x in xs], ":", c="grey", label="3x per 10x")
    for r in rows:
        ax.annotate(
            f"{r['size']}\nsuccess {r['success']:.2f}",
            (r["cells"], r["s_per_decision"] * 1e3),
            textcoords="offset points",
            xytext=(4, 6),
            fontsize=7,
        )
    ax.margins(x=0.2, y=0.15)
    ax.set_xticks(sorted(set(cells)))
    ax.xaxis.set_major_formatter(matplotlib.ticker.ScalarFormatter())
    ax.xaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
    ax.set_xlabel("cells (rows x cols)")
    ax.set_ylabel("time per decision (ms)")
    ax.set_title(f"Grid missions on generated floors ({len(seeds)} seeds a size)")
    ax.legend(fontsize=8)
    ax.grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def table(doc: dict[str, Any]) -> str:
    head = (
        f"{'size':>16} {'cells':>6} {'limit':>6} {'ms/dec':>7} {'cpu ms':>7} {'plan ms':>7} "
        f"{'wall s':>7} {'build':>6} {'dec':>6} {'units':>7} {'asks':>5} {'ground':>7} {'tell':>6} "
        f"{'MB':>6} {'success':>7}"
    )
    lines = [
        f"time limit: {doc['time_limit_rule']}, and at most {doc['max_steps']} actions; "
        f"seeds {doc['seeds']}; load average {doc['load_avg_1min']} (start, end)",
        head,
    ]
    for r in doc["sizes"] + ([doc["reference"]] if doc["reference"] else []):
        lines.append(
            f"{r['size']:>16} {r['cells']:>6} {r['time_limit_units']:>6.0f} "
            f"{r['s_per_decision'] * 1e3:>7.2f} {r['cpu_s_per_decision'] * 1e3:>7.2f} "
            f"{r['planning_s_per_decision'] * 1e3:>7.2f} "
            f"{r['mission_wall_s_median']:>7.2f} "
            f"{r['build_s_median']:>6.2f} {r['decisions_mean']:>6.1f} "
            f"{r['time_units_mean']:>7.1f} {r['human_queries_mean']:>5.1f} "
            f"{r['kb_ground_ms']:>7.1f} {r['kb_tell_ms']:>6.1f} {r['peak_rss_mb']:>6.0f} "
            f"{r['success']:>7.2f}"
        )
    for what, g in (("wall", doc["growth"]), ("CPU", doc["growth_cpu"])):
        if g is not None:
            lines.append(
                f"per-decision {what} time: log-log slope {g['loglog_slope']}, "
                f"x{g['per_10x_cells']} per 10x cells"
            )
    lines.append(
        "columns: ms/dec, cpu ms = mission wall, CPU / decisions; wall s, build = median "
        "mission, its build;\n"
        "dec, units, asks = mean decisions, time units, questions; ground, tell = KB ms; "
        "MB = peak RSS"
    )
    return "\n".join(lines)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--json", action="store_true", help="print one JSON document on stdout")
    ap.add_argument("--seeds", default="0-4", help="seeds: LO-HI or a,b,c (default 0-4)")
    ap.add_argument(
        "--sizes", default=DEFAULT_SIZES, help=f"ROWSxCOLS/ROOMS/OBJECTS,... ({DEFAULT_SIZES})"
    )
    ap.add_argument("--out", type=Path, default=DEFAULT_PNG, help="PNG path")
    ap.add_argument(
        "--reference",
        default="office",
        help="bundled scenario reported beside the sizes, target drawn per seed ('' for none)",
    )
    args = ap.parse_args()
    if args.out.suffix.lower() != ".png":
        ap.error(f"--out {args.out}: the plot is written as PNG; give a .png path")
    if not args.out.resolve().parent.is_dir():
        ap.error(f"--out {args.out}: no such folder {args.out.parent}")
    seeds = list(parse_seed_text(args.seeds))
    load_before = os.getloadavg()[0]
    started = time.perf_counter()
    rows = [_in_fresh_process(task) for task in _sizes(args.sizes, seeds)]
    reference = None
    if args.reference:
        ref = {"label": f"{args.reference} (bundled)", "bundled": args.reference, "seeds": seeds}
        reference = _in_fresh_process(ref)
    from bt.mission import MissionConfig

    doc: dict[str, Any] = {
        "time_limit_rule": TIME_LIMIT_RULE,
        "max_steps": MissionConfig().max_steps,
        "sim": "grid",
        "seeds": args.seeds,
        "sizes": rows,
        "reference": reference,
        "growth": growth(rows),
        "growth_cpu": growth(rows, "cpu_s_per_decision"),
        "wall_s": round(time.perf_counter() - started, 1),
        # wall times stretch when other work shares the cores; CPU times much less
        "load_avg_1min": [round(load_before, 2), round(os.getloadavg()[0], 2)],
    }
    png = plot(rows, args.out, seeds).resolve()
    doc["png"] = str(png.relative_to(REPO)) if png.is_relative_to(REPO) else str(png)
    if args.json:
        print(table(doc), file=sys.stderr)
        print(json.dumps(doc, indent=2))
    else:
        print(table(doc))
    return 0


if __name__ == "__main__":
    sys.exit(main())
