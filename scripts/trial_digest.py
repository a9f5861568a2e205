"""A digest of the experiments' first trials, wall times left out: a change meant to make
trials faster, not different, must leave it as it was.

    python scripts/trial_digest.py [--seeds 12] [--experiments h1-combined,...] [--out FILE]
        [--jobs 1] [--alone]

Runs the first ``--seeds`` seeds (from 0) of every point of each experiment (default: the
five grid ones, h1-asp included), as ``asppomdp experiment`` would run them, and prints
``{"trials": n, "sha256": ...}`` of their rows as JSON lines (sorted keys, in spec order)
without ``wall_s``, ``planning_s_per_decision`` and ``same_as``; ``--out`` keeps the lines, for a
``diff`` against another tree's. The trials run as an experiment runs them (H2's thresholds a
group, a mission's row taken for every threshold it stands for; H3's existence strategies of a
seed one mission, watched to each strategy's ending: bt/experiments/trials.py);
``--without KEYS`` leaves those row keys out too, so a change that only adds columns can show
that every trial's other columns are as they were. ``--alone`` runs every trial by itself, so
the two digests agree when that reuse is exact. Run it on the tree before the change and on the
tree after: the same digest says every trial ended the same way, trial for trial. The default,
``--seeds 12``, runs 516 trials.
"""

from __future__ import annotations

import argparse
import hashlib
import json
import sys
from pathlib import Path

from bt.experiments import EXPERIMENTS
from bt.experiments.trials import digest_line, execute, run_pool, run_trial

GRID = ("h1-combined", "h2-human", "h3-absent", "merging", "h1-asp")


def digest_lines(
    names: list[str],
    seeds: int,
    jobs: int = 1,
    alone: bool = False,
    without: tuple[str, ...] = (),
) -> list[str]:
    """One JSON line a trial, every point of each experiment for seeds ``0..seeds-1``; the
    keys ``without`` left out of each row too."""
    specs = [s for name in names for s in EXPERIMENTS[name].specs(seeds, 0)]
    if alone:
        rows = run_pool(run_trial, specs, jobs, lambda _row: None)
    else:
        rows = execute(specs, jobs, "local", lambda _spec, _row: None)
    return [digest_line({k: v for k, v in r.items() if k not in without}) for r in rows]


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=12, help="seeds a point, from 0 (12)")
    ap.add_argument("--experiments", default=",".join(GRID), help="comma-separated names")
    ap.add_argument("--out", type=Path, help="write the rows here, one JSON line each")
    ap.add_argument("--jobs", type=int, default=1)
    ap.add_argument("--alone", action="store_true", help="run every trial by itself")
    ap.add_argument(
        "--without",
        default="",
        metavar="KEYS",
        help="comma-separated row keys to leave out (a change that only adds columns)",
    )
    args = ap.parse_args(argv)
    names = [n for n in args.experiments.split(",") if n]
    unknown = [n for n in names if n not in EXPERIMENTS]
    if unknown or args.seeds < 1:
        what = f"unknown experiment {unknown[0]!r}" if unknown else "--seeds must be at least 1"
        print(f"trial_digest: {what}", file=sys.stderr)
        return 2
    without = tuple(k for k in args.without.split(",") if k)
    lines = digest_lines(names, args.seeds, args.jobs, args.alone, without)
    text = "".join(line + "\n" for line in lines)
    if args.out is not None:
        args.out.write_text(text, encoding="utf-8")
    sha = hashlib.sha256(text.encode("utf-8")).hexdigest()
    print(json.dumps({"trials": len(lines), "sha256": sha, "experiments": names}))
    return 0


if __name__ == "__main__":
    sys.exit(main())
