"""KB benchmark (DESIGN 5): ground-and-solve and incremental-tell times, as JSON.

The KB: 50 objects in the 10 primary classes of DESIGN 3's hierarchy (five each), 5 rooms,
30 steps; half of the objects' rooms known at step 1 (the scenario's default knowledge), one
target object, and over the steps what a mission tells: a door found closed (step 10), the
target's class seen absent from a room (step 20), a human placing the target (step 25). Two
times, in ms, medians over ``--runs`` runs (default 25):

* ``ground_solve_ms``: build the KB (statics, steps 1..30, every fact) and solve it, reading
  the known locations at step 30. The KB goes from step 1 to 30 on its rolling program (the
  state repeats from step 2, so nothing is ground: ``KnowledgeBase._jump_to``), and the facts at
  the earlier steps ground a window from step 10, the first of them, on the state the jump saw;
  ``per_step_program`` grounds steps 1..30 for it, alternated with it;
* ``incremental_ms``: tell one fact at a new step (31) and solve again (the tell's conflict
  check), then read the locations at step 31. The 30 steps before it span more than the
  window, so this tell also slides it (a new program over the newest steps, carrying the
  state before them): the worst case of a mission's tell, not its pace;
* ``steps``: a mission's pace, a tell at each new step and a read, for steps 31..130 (the
  window's slides included): ``per_step_ms`` its mean, ``p95_ms``, ``last10_ms`` the mean of
  the last ten (flat with a window, growing without), for the default window and, as the
  baseline in the same process, for a KB that grounds the whole history (``window_none``).

With a window the KB goes on to new steps with its rolling program (reasoning/kbrolling.py,
RollingProgram), which a KB returns to a pool for the next when it closes, as a mission's does:
every KB here is closed after its run, so after the first the process has one in the pool, as
an experiment's worker has. ``per_step_program`` repeats the incremental tell and the steps with
``rolling=False`` (the KB grounding each new step, as before the rolling program), the
baseline in the same process, and ``ratio`` gives rolling over per-step.

Targets (DESIGN 5 / the foundation issue): ground_solve_ms <= 50, incremental_ms <= 10; the
performance issue's: ground_solve_ms <= 25, incremental_ms <= 2.
Usage: ``python benchmarks/kb.py --json``.
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
import time

import numpy as np

from reasoning.facts import holds_accessible, holds_exists, holds_in
from reasoning.hierarchy import ClassHierarchy
from reasoning.kb import WINDOW, KnowledgeBase

ROOMS = ("lab", "office", "kitchen", "conference", "library")
CLASSES = {
    "electronics": ["computing", "imaging", "telecom"],
    "computing": ["laptop", "desktop", "monitor", "keyboard"],
    "imaging": ["printer", "scanner", "projector", "camera"],
    "telecom": ["phone", "router"],
}
STEPS = 30


def synthetic_kb(
    seed: int = 0, window: int | None = WINDOW, rolling: bool = True
) -> tuple[KnowledgeBase, dict[str, str]]:
    """The benchmark's KB, built and solved once; also returns object -> room of everything."""
    rng = np.random.default_rng(seed)
    hierarchy = ClassHierarchy.from_mapping(CLASSES)
    objects = {f"{c}{i}": c for c in hierarchy.primary for i in range(1, 6)}
    rooms = {o: ROOMS[int(rng.integers(len(ROOMS)))] for o in objects}
    known = sorted(objects)[::2]
    target = "printer2"
    kb = KnowledgeBase.from_facts(
        ROOMS, objects, hierarchy, {o: rooms[o] for o in known}, tellable=[target],
        window=window, rolling=rolling,
    )  # fmt: skip
    kb.advance(STEPS)
    kb.tell(holds_accessible("kitchen", 10, negated=True))
    kb.tell(holds_exists("printer", "library", 20, negated=True))
    kb.tell(holds_in(target, "office", 25), source="human", confidence=0.7)
    kb.known_locations(STEPS)
    return kb, rooms


def time_ground_solve(rolling: bool = True) -> float:
    start = time.perf_counter()
    kb, _ = synthetic_kb(rolling=rolling)
    kb.close()
    return (time.perf_counter() - start) * 1e3


def time_incremental(rolling: bool = True) -> float:
    kb, rooms = synthetic_kb(rolling=rolling)
    moved = sorted(kb.known_locations(STEPS))[0]
    other = next(r for r in ROOMS if r != rooms[moved])
    start = time.perf_counter()
    kb.tell(holds_in(moved, other, STEPS + 1), source="sensor")
    located = kb.known_locations(STEPS + 1)
    elapsed = (time.perf_counter() - start) * 1e3
    assert located[moved] == other
    kb.close()
    return elapsed


def time_steps(window: int | None, n: int = 100, rolling: bool = True) -> dict[str, float]:
    """A tell at each new step and a read, steps 31..30+n, in ms per step."""
    kb, _ = synthetic_kb(window=window, rolling=rolling)
    moved = sorted(kb.known_locations(STEPS))[0]
    times = []
    for k in range(n):
        step = STEPS + 1 + k
        start = time.perf_counter()
        kb.tell(holds_in(moved, ROOMS[k % len(ROOMS)], step), source="sensor")
        kb.known_locations(step)
        times.append((time.perf_counter() - start) * 1e3)
    kb.close()
    return {
        "per_step_ms": round(statistics.fmean(times), 2),
        "p95_ms": round(float(np.percentile(times, 95)), 2),
        "last10_ms": round(statistics.fmean(times[-10:]), 2),
    }


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--json", action="store_true", help="print one JSON document")
    parser.add_argument("--runs", type=int, default=25, help="runs per median (>= 20)")
    args = parser.parse_args(argv)
    time_ground_solve()  # warm up imports and clingo
    # alternated with the per-step program's, the baseline in the same process
    grounds = [(time_ground_solve(), time_ground_solve(rolling=False)) for _ in range(args.runs)]
    ground = statistics.median(g for g, _ in grounds)
    per_step_ground = statistics.median(g for _, g in grounds)
    incremental = statistics.median(time_incremental() for _ in range(args.runs))
    windowed, whole = time_steps(WINDOW), time_steps(None)
    per_step_incremental = statistics.median(
        time_incremental(rolling=False) for _ in range(args.runs)
    )
    per_step = time_steps(WINDOW, rolling=False)
    doc = {
        "ground_solve_ms": round(ground, 2),
        "incremental_ms": round(incremental, 2),
        "window": WINDOW,
        "steps_31_130": {
            f"window_{WINDOW}": windowed,
            "window_none": whole,
            "per_step_ratio": round(windowed["per_step_ms"] / whole["per_step_ms"], 3),
        },
        "per_step_program": {
            "ground_solve_ms": round(per_step_ground, 2),
            "incremental_ms": round(per_step_incremental, 2),
            f"steps_31_130_window_{WINDOW}": per_step,
            "ratio": {
                "ground_solve": round(ground / per_step_ground, 3),
                "incremental": round(incremental / per_step_incremental, 3),
                "per_step_ms": round(windowed["per_step_ms"] / per_step["per_step_ms"], 3),
            },
        },
        "runs": args.runs,
        "objects": 50,
        "rooms": len(ROOMS),
        "steps": STEPS,
    }
    if args.json:
        json.dump(doc, sys.stdout)
        sys.stdout.write("\n")
    else:
        for key, value in doc.items():
            print(f"{key}: {value}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
