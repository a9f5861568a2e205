"""Mission throughput: whole missions on the grid backend (in-process, after warm-up) and one
PyBullet mission, on the bundled office. Prints JSON; progress goes to stderr.

    python benchmarks/mission.py --json [--grid-trials 40] [--no-bullet] [--btlog]

With ``--btlog``, each grid seed also runs with a ``.btlog`` written as it ticks (the XML
export and the log, :mod:`bt.record.btlog`), the two runs of a seed in alternating order;
``btlog.overhead`` is the logged runs' total wall time over the others', minus 1
(``overhead_median``: the median over seeds of the same ratio, steadier on a busy machine), and
``btlog.writer_share`` the share of the logged runs' wall time spent in the writer.
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
import tempfile
import time
from pathlib import Path

from bt.record.btlog import BtlogWriter
from bt.runner import RunOptions, build_run, run_mission
from robot.scenario.load import load_scenario


class _TimedWriter:
    """A .btlog writer that adds the time spent in it to ``spent``: opening and closing the
    file, the XML export and every tick's records."""

    def __init__(self, path: Path, root, spent: list[float]) -> None:
        t0 = time.perf_counter()
        self.fh = open(path, "wb")
        self.writer = BtlogWriter(self.fh, root)
        self.spent = spent
        spent[0] += time.perf_counter() - t0

    def after_tick(self, root, time_units: float) -> None:
        t0 = time.perf_counter()
        self.writer.after_tick(root, time_units)
        self.spent[0] += time.perf_counter() - t0

    def close(self) -> None:
        t0 = time.perf_counter()
        self.fh.close()
        self.spent[0] += time.perf_counter() - t0


def _mission(
    scenario, btlog: Path | None = None, spent: list[float] | None = None, **opts
) -> tuple[dict, float]:
    t0 = time.perf_counter()
    run = build_run(scenario, RunOptions(**opts))
    if btlog is None:
        doc = run_mission(run)
    else:
        writer = _TimedWriter(btlog, run.tree.root, spent if spent is not None else [0.0])
        doc = run_mission(run, watchers=[writer])
        writer.close()
    return doc, time.perf_counter() - t0


def _btlog_rounds(office, seeds: int) -> dict:
    """Each seed's grid mission without and with a .btlog, alternating which runs first."""
    plain: list[tuple[dict, float]] = []
    logged: list[tuple[dict, float]] = []
    spent = [0.0]
    with tempfile.TemporaryDirectory() as tmp:
        for seed in range(seeds):
            # a new file a run, as `asppomdp run --btlog` writes (truncating one costs the disk)
            log = Path(tmp) / f"{seed}.btlog"
            opts = {"sim": "grid", "seed": seed, "target": "*", "human_presence_prob": 0.0}
            for with_log in (seed % 2 == 0, seed % 2 == 1):
                doc, wall = _mission(office, log if with_log else None, spent, **opts)
                (logged if with_log else plain).append((doc, wall))
            print(f"[mission] btlog {seed + 1}/{seeds}", file=sys.stderr)
    timed = ("wall_s", "planning_s_per_decision")
    same = all(
        {k: v for k, v in a.items() if k not in timed}
        == {k: v for k, v in b.items() if k not in timed}
        for (a, _), (b, _) in zip(plain, logged)
    )
    without = sum(w for _, w in plain)
    logged_s = sum(w for _, w in logged)
    return {
        "missions": seeds,
        "s_without": round(without, 4),
        "s_with": round(logged_s, 4),
        "overhead": round(logged_s / without - 1, 4),
        "overhead_median": round(
            statistics.median(b / a - 1 for (_, a), (_, b) in zip(plain, logged)), 4
        ),
        "writer_s": round(spent[0], 4),
        "writer_share": round(spent[0] / logged_s, 4),
        "same_outcomes": same,
    }


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--json", action="store_true")
    ap.add_argument("--grid-trials", type=int, default=40)
    ap.add_argument("--no-bullet", action="store_true")
    ap.add_argument("--btlog", action="store_true", help="also time grid missions with a .btlog")
    args = ap.parse_args()
    office = load_scenario("office")
    # warm-up: imports, compiled kernels, model caches
    _mission(office, sim="grid", seed=0, target="*")
    walls, decisions, success = [], [], []
    for seed in range(args.grid_trials):
        doc, wall = _mission(office, sim="grid", seed=seed, target="*", human_presence_prob=0.0)
        walls.append(wall)
        decisions.append(doc["decisions"])
        success.append(doc["success"])
        print(f"[mission] grid {seed + 1}/{args.grid_trials}", file=sys.stderr)
    out: dict = {
        "grid": {
            "missions": args.grid_trials,
            "s_per_mission_median": round(statistics.median(walls), 4),
            "s_per_mission_mean": round(statistics.fmean(walls), 4),
            "missions_per_s": round(len(walls) / sum(walls), 3),
            "s_per_decision": round(sum(walls) / max(1, sum(decisions)), 5),
            "success": round(sum(success) / len(success), 4),
        }
    }
    if args.btlog:
        out["btlog"] = _btlog_rounds(office, args.grid_trials)
    if not args.no_bullet:
        doc, wall = _mission(office, sim="bullet")
        out["bullet"] = {
            "wall_s": round(wall, 3),
            "outcome": doc["outcome"],
            "error_cells": doc["error_cells"],
            "path_length_m": doc["path_length_m"],
            "ticks": doc["ticks"],
        }
    print(json.dumps(out, indent=2) if args.json else out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
