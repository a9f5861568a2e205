"""Explanations on demand: a grid mission's full explanation (``asppomdp explain``) against
the mission itself, on the bundled office. Prints JSON; progress goes to stderr.

    python benchmarks/explain.py [--seeds 5]

For each seed a grid mission is written to a run folder as ``asppomdp run`` writes it, then
explained whole (re-run with the recorders, the prior's reasons, every decision, the ending:
:mod:`bt.explain`). ``explain_s`` is the explanation's wall time (the target: at most 2 s);
``mission_s`` the plain mission's (``build_run`` and ``run_mission``, no recorder) and
``recorded_mission_s`` the same mission with the recorders, in the same process, the two in
alternating order; ``recorder_overhead`` the second over the first, minus 1. A mission that is
not explained runs no recorder: ``run_loads_explain`` is whether running one imports
:mod:`bt.explain` at all (it must not).

``journal``: a mission (seed 2) run from a KB journal one earlier mission (seed 1) wrote to,
explained from a copy of the journal cut back to its start (``explain_s``, against the
mission's own ``mission_s``, its KB opened from the journal included); ``start_s`` is what
noting the journal's start costs the mission when its KB opens it (the rows' digest, median of
20) and ``start_share`` that over the mission's ``build_run`` (which opens the KB).
"""

from __future__ import annotations

import argparse
import json
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from bt.explain.document import build_document
from bt.explain.rerun import record_mission, rerun
from bt.runner import RunOptions, build_run, run_mission, run_to_folder
from reasoning.journal import Journal, JournalStart, utc_now
from robot.scenario.load import load_scenario

TARGET_S = 2.0
_PROBE = (
    "import sys; from bt.runner import RunOptions, build_run, run_mission; "
    "from robot.scenario.load import load_scenario; "
    "run_mission(build_run(load_scenario('office'), RunOptions(sim='grid', seed=1))); "
    "print('bt.explain' in sys.modules)"
)


def _plain(scenario, opts: RunOptions) -> float:
    t0 = time.perf_counter()
    run_mission(build_run(scenario, opts))
    return time.perf_counter() - t0


def _recorded(scenario, opts: RunOptions) -> float:
    t0 = time.perf_counter()
    record_mission(scenario, opts)
    return time.perf_counter() - t0


def _journal(scenario, tmp: Path) -> dict[str, float | int]:
    """A journal run explained, and what noting its start costs (see the module docstring)."""
    path = tmp / "kb.sqlite"
    run_mission(build_run(scenario, RunOptions(sim="grid", seed=1, kb_path=str(path))))
    with Journal(path) as j:
        rows, conflicts = j.rows(), j.conflicts()
    start = []
    for _ in range(20):
        t0 = time.perf_counter()
        JournalStart.of(rows, conflicts, utc_now())
        start.append(time.perf_counter() - t0)
    opts = RunOptions(sim="grid", seed=2, kb_path=str(path))
    t0 = time.perf_counter()
    run = build_run(scenario, opts)
    build_s = time.perf_counter() - t0
    folder = tmp / "journal-run"
    t0 = time.perf_counter()
    run_to_folder(run, folder)
    mission_s = build_s + time.perf_counter() - t0
    t0 = time.perf_counter()
    build_document(rerun(folder))
    explain_s = time.perf_counter() - t0
    print(f"journal: explain {explain_s:.3f} s", file=sys.stderr)
    return {
        "rows": len(rows) + len(conflicts),
        "explain_s": explain_s,
        "mission_s": mission_s,
        "explain_over_mission": explain_s / mission_s,
        "start_s": statistics.median(start),
        "build_run_s": build_s,
        "start_share": statistics.median(start) / build_s,
    }


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--seeds", type=int, default=5)
    parser.add_argument("--json", action="store_true", help="(the output is always JSON)")
    args = parser.parse_args()
    office = load_scenario("office")
    _plain(office, RunOptions(sim="grid", seed=0))  # warm-up: imports, caches, numba
    _recorded(office, RunOptions(sim="grid", seed=0))
    explain_s: list[float] = []
    plain_s: list[float] = []
    recorded_s: list[float] = []
    with tempfile.TemporaryDirectory() as tmp:
        for seed in range(1, args.seeds + 1):
            opts = RunOptions(sim="grid", seed=seed)
            folder = Path(tmp) / f"run{seed}"
            run_to_folder(build_run(office, opts), folder)
            t0 = time.perf_counter()
            build_document(rerun(folder))
            explain_s.append(time.perf_counter() - t0)
            pair = [(_plain, plain_s), (_recorded, recorded_s)]
            for fn, out in pair if seed % 2 else pair[::-1]:
                out.append(fn(office, opts))
            print(f"seed {seed}: explain {explain_s[-1]:.3f} s", file=sys.stderr)
        journal = _journal(office, Path(tmp))
    probe = subprocess.run(
        [sys.executable, "-c", _PROBE], capture_output=True, text=True, check=True
    )
    doc = {
        "scenario": "office",
        "sim": "grid",
        "seeds": args.seeds,
        "explain_s": {"median": statistics.median(explain_s), "max": max(explain_s)},
        "target_s": TARGET_S,
        "within_target": max(explain_s) <= TARGET_S,
        "mission_s": statistics.median(plain_s),
        "recorded_mission_s": statistics.median(recorded_s),
        "recorder_overhead": sum(recorded_s) / sum(plain_s) - 1.0,
        "run_loads_explain": probe.stdout.strip() == "True",
        "journal": journal,
    }
    json.dump(doc, sys.stdout, indent=2)
    sys.stdout.write("\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
