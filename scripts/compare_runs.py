"""Two runs of one experiment, trial by trial: the grid against PyBullet on the same trials.

    python scripts/compare_runs.py A B [--json]

``A`` and ``B`` are run folders (``asppomdp experiment NAME --out DIR``, each holding its
``trials.csv``) or trials files (``.csv`` or ``.csv.gz``, as in docs/figures/runs). Trials are
paired on (point, seed, target); for example

    asppomdp experiment h1-combined --trials 20 --out runs/h1-grid
    asppomdp experiment h1-combined --trials 20 --sim bullet --out runs/h1-bullet
    python scripts/compare_runs.py runs/h1-grid runs/h1-bullet

prints, per point, each run's successes, the trials both score alike, each run's mean time and
the mean paired difference (B - A) with its 95% interval.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from bt.experiments.report import paired_runs, read_trials


def _trials(path: Path) -> Path:
    return path / "trials.csv" if path.is_dir() else path


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("a", type=Path)
    ap.add_argument("b", type=Path)
    ap.add_argument("--json", action="store_true", help="print one JSON document")
    args = ap.parse_args(argv)
    for p in (args.a, args.b):
        if not _trials(p).is_file():
            print(f"{p}: no trials.csv there", file=sys.stderr)
            return 2
    doc = paired_runs(read_trials(_trials(args.a)), read_trials(_trials(args.b)))
    if args.json:
        print(json.dumps(doc, indent=2))
        return 0
    print("| point | trials | successes A / B | both alike | mean time A / B | B - A (95%) |")
    print("| --- | --- | --- | --- | --- | --- |")
    for label, p in doc["points"].items():
        ta, tb = p["time_units_mean"]
        ci = p["time_diff_ci95"]
        diff = "–" if p["time_diff_mean"] is None else f"{p['time_diff_mean']:+.1f}"
        if ci is not None:
            diff += f" [{ci[0]:+.1f}, {ci[1]:+.1f}]"
        times = "–" if ta is None or tb is None else f"{ta:.1f} / {tb:.1f}"
        print(f"| {label} | {p['trials']} | {p['success'][0]} / {p['success'][1]} | "
              f"{p['success_agree']} | {times} | {diff} |")  # fmt: skip
    print(f"\n{doc['success_agree']} of {doc['trials']} paired trials scored alike; "
          f"unpaired {doc['unpaired'][0]} in A, {doc['unpaired'][1]} in B")  # fmt: skip
    return 0


if __name__ == "__main__":
    sys.exit(main())
