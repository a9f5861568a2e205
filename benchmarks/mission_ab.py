"""Grid mission throughput of several source trees, alternated: each tree's own
``benchmarks/mission.py`` in a fresh process, round after round, so a shared machine's slow
spells fall on every tree alike. Prints JSON: per tree the median over rounds of missions a
second (and its best round, the median seconds a mission, the success shares seen), and each
tree's median rate over the first tree's.

    python benchmarks/mission_ab.py --tree base=/path/to/old/checkout --tree main=. \\
        [--rounds 5] [--grid-trials 40]

Make a tree of an older commit with ``git worktree add /tmp/old COMMIT``. Issue 9's figures
(80ece4a, the session's start and main) were measured this way.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
from pathlib import Path
from typing import Any


def run_tree(path: Path, trials: int) -> dict[str, Any]:
    """One run of ``path``'s own benchmarks/mission.py (its code first on the import path)."""
    env = {**os.environ, "PYTHONPATH": str(path)}
    out = subprocess.run(
        [sys.executable, "benchmarks/mission.py", "--json", "--no-bullet",
         "--grid-trials", str(trials)],
        cwd=path, env=env, capture_output=True, text=True, check=True,
    ).stdout  # fmt: skip
    grid: dict[str, Any] = json.loads(out)["grid"]
    return grid


def compare(trees: dict[str, Path], rounds: int, trials: int) -> dict[str, Any]:
    runs: dict[str, list[dict[str, Any]]] = {name: [] for name in trees}
    order = list(trees.items())
    for i in range(rounds):
        for name, path in order if i % 2 == 0 else order[::-1]:
            runs[name].append(run_tree(path, trials))
            rate = runs[name][-1]["missions_per_s"]
            print(f"[mission_ab] round {i + 1}/{rounds} {name}: {rate} missions/s", file=sys.stderr)
    doc: dict[str, Any] = {"rounds": rounds, "grid_trials": trials, "trees": {}}
    for name, rs in runs.items():
        doc["trees"][name] = {
            "path": str(trees[name]),
            "missions_per_s_median": statistics.median(r["missions_per_s"] for r in rs),
            "missions_per_s_best": max(r["missions_per_s"] for r in rs),
            "s_per_mission_median": statistics.median(r["s_per_mission_median"] for r in rs),
            "success": sorted({r["success"] for r in rs}),
        }
    first = doc["trees"][order[0][0]]["missions_per_s_median"]
    doc["ratio_to_" + order[0][0]] = {
        name: round(t["missions_per_s_median"] / first, 3) for name, t in doc["trees"].items()
    }
    return doc


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--tree", action="append", default=[], metavar="NAME=PATH", required=True)
    ap.add_argument("--rounds", type=int, default=5)
    ap.add_argument("--grid-trials", type=int, default=40)
    args = ap.parse_args(argv)
    trees: dict[str, Path] = {}
    for item in args.tree:
        name, sep, path = item.partition("=")
        root = Path(path).resolve()
        if not sep or not name or not (root / "benchmarks" / "mission.py").is_file():
            print(f"mission_ab: --tree {item!r}: expected NAME=PATH of a checkout with "
                  "benchmarks/mission.py", file=sys.stderr)  # fmt: skip
            return 2
        trees[name] = root
    if args.rounds < 1 or args.grid_trials < 1:
        print("mission_ab: --rounds and --grid-trials must be at least 1", file=sys.stderr)
        return 2
    print(json.dumps(compare(trees, args.rounds, args.grid_trials), indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
