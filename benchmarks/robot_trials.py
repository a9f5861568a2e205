"""PyBullet trial throughput: the robot baselines' trials of a few seeds (every strategy and
target), in one process, as JSON: seconds a trial (median and total) and a digest of the rows
without their timings, so two trees can be checked to run the same trials.

    python benchmarks/robot_trials.py --json [--seeds 1] [--seed0 0] [--trials N]
    python benchmarks/robot_trials.py --tree base=/path/to/old/checkout --tree main=. \\
        [--rounds 3] [--seeds 1]

``--trials N`` runs only the first N of them. ``--without KEYS`` leaves those row keys out of
the digest, so a change that only adds columns can show the rest of every row unchanged.
``--jobs N`` runs them in N worker processes, as
``asppomdp experiment --jobs N`` does (``s_total`` is then the pool's wall time, the workers'
start included, and ``s_per_trial_median`` the median of the rows' mission times): PyBullet
trials side by side on every core are what the experiments' time is made of.

``--parts`` (in this process) also says where the trials' time goes: the physics steps
(``BulletWorld.step``, PyBullet's solver), the mission camera's renders (TinyRenderer) and
OpenCV's template matching (the instance matcher and the feature operator), each as seconds,
calls and a share of the total; ``rest`` is everything else (Python, clingo, NumPy). The first
three are C work that only shrinks by changing what PyBullet simulates or perceives.

With ``--tree`` each tree runs this script in a fresh process (its code first on the import
path), alternated round by round as ``benchmarks/mission_ab.py`` does, and the medians, their
ratio to the first tree's and whether every tree's rows agree are printed. The robot
baselines are the part of ``asppomdp experiment all`` that runs on PyBullet (450 trials at 30 a
target, about a third of its trial time), and a change there must leave PyBullet's trials as
they were: they are the truth the grid's sensing is calibrated on.
"""

from __future__ import annotations

import argparse
import contextlib
import hashlib
import json
import os
import statistics
import subprocess
import sys
import time
from collections.abc import Iterator
from pathlib import Path
from typing import Any

# bt.experiments.trials.TIMINGS and digest_line, written out: with --tree this script runs on
# older checkouts, which lack them
TIMINGS = ("wall_s", "planning_s_per_decision", "same_as")


@contextlib.contextmanager
def _timed_parts() -> Iterator[dict[str, list[float]]]:
    """Time, while open, what a PyBullet trial spends its C work in: per part ``[seconds,
    calls]``. (PyBullet's own functions cannot be wrapped: its client hands its id only to
    built-in functions, so the physics is timed at ``BulletWorld.step``.)"""
    import cv2

    import robot.bullet.backend as backend
    from robot.bullet.world import BulletWorld

    parts: dict[str, list[float]] = {}
    wrapped = []
    for part, owner, name in (
        ("physics", BulletWorld, "step"),
        ("render", backend, "render"),
        ("match", cv2, "matchTemplate"),
    ):
        inner = getattr(owner, name)
        acc = parts[part] = [0.0, 0]

        def timed(*args: Any, _inner: Any = inner, _acc: list[float] = acc, **kw: Any) -> Any:
            t0 = time.perf_counter()
            try:
                return _inner(*args, **kw)
            finally:
                _acc[0] += time.perf_counter() - t0
                _acc[1] += 1

        wrapped.append((owner, name, inner))
        setattr(owner, name, timed)
    try:
        yield parts
    finally:
        for owner, name, inner in wrapped:
            setattr(owner, name, inner)


def measure(
    seeds: int,
    seed0: int,
    limit: int | None = None,
    jobs: int = 1,
    parts: bool = False,
    without: tuple[str, ...] = (),
) -> dict[str, Any]:
    """Run the trials of seeds ``seed0 .. seed0 + seeds - 1`` (the first ``limit``), here or
    in ``jobs`` worker processes; with ``parts`` (here only) where their time went. The rows'
    digest leaves out the keys ``without`` too."""
    from bt.experiments import EXPERIMENTS
    from bt.experiments.trials import run_pool, run_trial

    specs = EXPERIMENTS["robot-baselines"].specs(seeds, seed0)[:limit]
    done = [0]

    def seen(row: dict[str, Any]) -> None:
        done[0] += 1
        print(f"[robot_trials] {done[0]}/{len(specs)} {row['point']} {row['target']}",
              file=sys.stderr)  # fmt: skip

    timed = None
    if jobs > 1:
        t0 = time.perf_counter()
        rows = run_pool(run_trial, specs, jobs, seen)
        total = time.perf_counter() - t0
        walls = [float(row["wall_s"]) for row in rows]
    else:
        run_trial(specs[0])  # warm-up: imports, the SP policy, model fits read from the cache
        rows, walls = [], []
        with _timed_parts() if parts else contextlib.nullcontext() as timed:
            for spec in specs:
                t0 = time.perf_counter()
                rows.append(run_trial(spec))
                walls.append(time.perf_counter() - t0)
                seen(rows[-1])
        total = sum(walls)
    lines = [
        json.dumps(
            {k: v for k, v in row.items() if k not in TIMINGS and k not in without},
            sort_keys=True,
            default=str,
        )
        for row in rows
    ]
    doc = {
        "trials": len(specs),
        "jobs": jobs,
        "s_per_trial_median": round(statistics.median(walls), 4),
        "s_total": round(total, 3),
        "rows_sha256": hashlib.sha256("\n".join(lines).encode()).hexdigest(),
    }
    if timed is not None:
        rest = total - sum(s for s, _ in timed.values())
        doc["parts"] = {
            **{p: {"s": round(s, 3), "share": round(s / total, 4), "calls": int(n)}
               for p, (s, n) in timed.items()},
            "rest": {"s": round(rest, 3), "share": round(rest / total, 4)},
        }  # fmt: skip
    return doc


def compare(
    trees: dict[str, Path],
    rounds: int,
    seeds: int,
    seed0: int,
    limit: int | None = None,
    jobs: int = 1,
    without: tuple[str, ...] = (),
) -> dict[str, Any]:
    runs: dict[str, list[dict[str, Any]]] = {name: [] for name in trees}
    order = list(trees.items())
    script = str(Path(__file__).resolve())
    for i in range(rounds):
        for name, path in order if i % 2 == 0 else order[::-1]:
            env = {**os.environ, "PYTHONPATH": str(path)}
            argv = [sys.executable, script, "--json", "--seeds", str(seeds), "--seed0", str(seed0)]
            argv += ["--jobs", str(jobs)]
            if limit is not None:
                argv += ["--trials", str(limit)]
            if without:
                argv += ["--without", ",".join(without)]
            out = subprocess.run(
                argv, cwd=path, env=env, capture_output=True, text=True, check=True
            ).stdout
            runs[name].append(json.loads(out))
            total = runs[name][-1]["s_total"]
            print(f"[robot_trials] round {i + 1}/{rounds} {name}: {total} s", file=sys.stderr)
    doc: dict[str, Any] = {
        "rounds": rounds, "seeds": seeds, "seed0": seed0, "jobs": jobs, "trees": {},
    }  # fmt: skip
    doc["trials"] = runs[order[0][0]][0]["trials"]
    for name, rs in runs.items():
        doc["trees"][name] = {
            "path": str(trees[name]),
            "s_total_median": statistics.median(r["s_total"] for r in rs),
            "s_total_best": min(r["s_total"] for r in rs),
            "s_per_trial_median": statistics.median(r["s_per_trial_median"] for r in rs),
            "rows_sha256": sorted({r["rows_sha256"] for r in rs}),
        }
    first = doc["trees"][order[0][0]]["s_total_median"]
    doc["speedup_over_" + order[0][0]] = {
        name: round(first / t["s_total_median"], 3) for name, t in doc["trees"].items()
    }
    digests = {d for t in doc["trees"].values() for d in t["rows_sha256"]}
    doc["same_rows"] = len(digests) == 1
    return doc


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--json", action="store_true", help="print the JSON only")
    ap.add_argument("--seeds", type=int, default=1, help="seeds, 15 trials each (1)")
    ap.add_argument("--seed0", type=int, default=0)
    ap.add_argument("--trials", type=int, help="only the first N trials")
    ap.add_argument("--tree", action="append", default=[], metavar="NAME=PATH")
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--jobs", type=int, default=1, help="worker processes (1: this one)")
    ap.add_argument("--parts", action="store_true", help="where the time goes (one job)")
    ap.add_argument(
        "--without",
        default="",
        metavar="KEYS",
        help="row keys the digest leaves out (a change that only adds columns)",
    )
    args = ap.parse_args(argv)
    without = tuple(k for k in args.without.split(",") if k)
    counts = (args.seeds, args.rounds, args.jobs, 1 if args.trials is None else args.trials)
    if min(counts) < 1:
        print("robot_trials: --seeds, --rounds, --jobs and --trials must be at least 1",
              file=sys.stderr)  # fmt: skip
        return 2
    if args.parts and (args.jobs > 1 or args.tree):
        print("robot_trials: --parts times this process: not with --jobs or --tree",
              file=sys.stderr)  # fmt: skip
        return 2
    if not args.tree:
        doc = measure(args.seeds, args.seed0, args.trials, args.jobs, args.parts, without)
        print(json.dumps(doc, indent=None if args.json else 1))
        return 0
    trees: dict[str, Path] = {}
    for item in args.tree:
        name, sep, path = item.partition("=")
        root = Path(path).resolve()
        if not sep or not name or not (root / "bt").is_dir():
            print(f"robot_trials: --tree {item!r}: expected NAME=PATH of a checkout",
                  file=sys.stderr)  # fmt: skip
            return 2
        trees[name] = root
    doc = compare(trees, args.rounds, args.seeds, args.seed0, args.trials, args.jobs, without)
    print(json.dumps(doc, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
