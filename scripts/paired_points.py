"""Two points of one experiment's run compared trial by trial: the paired differences
docs/EXPERIMENTS.md quotes ("+0.008 [+0.003, +0.012] paired by seed").

    python scripts/paired_points.py TRIALS A B [--within N] [--json]

``TRIALS`` is a run's ``trials.csv`` (or ``.csv.gz``), or its folder. ``A`` and ``B`` name points
(``bayesian``, ``0.9``) or, in H3, strategies: ``paper`` takes ``paper/present`` and
``paper/absent`` together, each paired with the same case of ``B``. Trials are paired on
(case, seed, target); every point of an experiment runs the same trials. Prints, for B − A,
the mean difference in success and in time units with 95% intervals (normal, over pairs), and
how many pairs only one of the two solved. ``--within N`` scores a trial by its claim's error
instead (merging's CDF): a success is a claim within N cells of the target.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any

from bt.experiments.report import mean_ci95, read_trials, trial_key


def _key(row: dict[str, Any], name: str) -> tuple[str, str, str] | None:
    point = str(row["point"])
    if point == name:
        return ("", *trial_key(row))
    head, _, case = point.partition("/")
    if case and head == name:
        return (case, *trial_key(row))
    return None


def _within(row: dict[str, Any], cells: float) -> bool:
    error = row.get("error_cells")
    return error not in (None, "") and float(error) <= cells


def paired_points(
    rows: list[dict[str, Any]], a: str, b: str, within: float | None = None
) -> dict[str, Any]:
    """B − A over the trials both points ran (module docstring)."""
    if within is not None:
        rows = [{**r, "success": _within(r, within)} for r in rows]
    ka = {k: r for r in rows if (k := _key(r, a)) is not None}
    kb = {k: r for r in rows if (k := _key(r, b)) is not None}
    both = sorted(set(ka) & set(kb))
    if not both:
        raise ValueError(f"no trials pair point {a!r} with point {b!r}")
    succ = [float(kb[k]["success"]) - float(ka[k]["success"]) for k in both]
    timed = [
        kb[k]["time_units"] - ka[k]["time_units"]
        for k in both
        if ka[k]["time_units"] is not None and kb[k]["time_units"] is not None
    ]
    return {
        "a": a,
        "b": b,
        "pairs": len(both),
        "success": [sum(ka[k]["success"] for k in both), sum(kb[k]["success"] for k in both)],
        "success_diff": round(sum(succ) / len(succ), 5),
        "success_diff_ci95": mean_ci95(succ),
        "only_a_solved": sum(d < 0 for d in succ),
        "only_b_solved": sum(d > 0 for d in succ),
        "time_diff": round(sum(timed) / len(timed), 3) if timed else None,
        "time_diff_ci95": mean_ci95(timed),
    }


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("trials", type=Path)
    ap.add_argument("a")
    ap.add_argument("b")
    ap.add_argument("--within", type=float, help="success: a claim within N cells")
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args(argv)
    path = args.trials
    if path.is_dir():
        path = next((p for p in (path / "trials.csv", path / "trials.csv.gz") if p.exists()), path)
    if not path.is_file():
        print(f"{args.trials}: no trials.csv", file=sys.stderr)
        return 2
    try:
        doc = paired_points(read_trials(path), args.a, args.b, args.within)
    except ValueError as exc:
        print(f"{path}: {exc}", file=sys.stderr)
        return 2
    if args.json:
        print(json.dumps(doc, indent=2))
        return 0
    a, b = doc["a"], doc["b"]
    s, t = doc["success_diff_ci95"], doc["time_diff_ci95"]
    print(f"{doc['pairs']} pairs; successes {a} {doc['success'][0]}, {b} {doc['success'][1]}")
    print(
        f"success {b} - {a}: {doc['success_diff']:+.4f} [{s[0]:+.4f}, {s[1]:+.4f}] "
        f"(only {a} solved {doc['only_a_solved']}, only {b} {doc['only_b_solved']})"
    )
    if t is not None:
        print(f"time {b} - {a}: {doc['time_diff']:+.2f} [{t[0]:+.2f}, {t[1]:+.2f}] units")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
