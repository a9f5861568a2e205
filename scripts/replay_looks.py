"""Is it the view or the robot? Mission looks at the target, rendered again by hand.

Reads a ``scripts/look_fit.py --sim bullet`` run (its ``--out`` directory, or a kept
``NAME.json`` beside ``NAME.looks.csv.gz``), and for every look at the target stands the
robot at the look's recorded pose by hand, level on its wheels, as calibration stands it
(:func:`bt.calibration.fit.looks.replay_looks`), renders the view again and applies each operator
the
mission applied to the target's region. The answers are set side by side, look by look:
where the mission missed and the rig matched, the difference is how the robot stood after
driving there, not what the view holds. With ``--attitude`` the robot is tilted to the
camera pitch each look recorded (the driven robot rocks on its casters as it stops), so the
rig's image is the mission's own but for the physics of getting there.

    python scripts/replay_looks.py benchmarks/results/look-fit/bullet-ours-seeds6-11.json \\
        --trials 30 --jobs 2 --out benchmarks/results/look-fit/replay-seeds6-11.json
    python scripts/replay_looks.py benchmarks/results/look-fit/bullet-ours-seeds0-11.json \\
        --trials 12 --attitude --jobs 2 \\
        --out benchmarks/results/look-fit/replay-attitude-seeds0-11.json

``--trials`` and ``--seed`` must select the run's own trials (as ``look_fit.py`` was given
them). Writes the summary (JSON, printed too), the rows (``.csv.gz``) and a plot (``.png``)
beside it; progress on stderr.
"""

from __future__ import annotations

import argparse
import csv
import functools
import gzip
import json
import sys
import time
from collections import defaultdict
from pathlib import Path
from typing import Any

from bt.calibration.fit.looks import binned, replay_looks
from bt.calibration.fit.model import OBLIQUE_EDGES_DEG, VISIBLE_FRACTION_EDGES
from bt.experiments import EXPERIMENTS
from bt.experiments.trials import progress_lines, run_pool

DISTANCE_BANDS_M = (0.0, 1.5, 2.5, 10.0)
SIDE_EDGES = (0, 1, 2, 3, 4)  # robot.occlusion.facing_side: bins "0-1" (side 0) to "3-4" (side 3)


def read_looks(path: Path) -> list[dict[str, Any]]:
    """``look_fit.py``'s rows (its ``looks.csv.gz``), with the pose and answers typed."""
    with gzip.open(path, "rt", newline="", encoding="utf-8") as f:
        rows = list(csv.DictReader(f))
    for r in rows:
        r["pose"] = [float(v) for v in r["pose"].split()]
        r["detected"] = r["detected"] == "True"
        for k in ("distance_m", "p_model", "visible_fraction", "oblique_deg", "camera_pitch_deg"):
            r[k] = float(r[k]) if r.get(k) not in (None, "") else None
    return rows


def summary_of(rows: list[dict[str, Any]]) -> dict[str, Any]:
    """Per operator (and per band of distance, of the share seen and of obliqueness): the
    looks, the mission's and the rig's positives, and the looks they disagree on."""

    def cell(part: list[dict[str, Any]]) -> dict[str, Any]:
        mission = sum(r["detected"] for r in part)
        rig = sum(r["rig_detected"] for r in part)
        return {
            "looks": len(part),
            "mission": mission,
            "rig": rig,
            "rig_only": sum(r["rig_detected"] and not r["detected"] for r in part),
            "mission_only": sum(r["detected"] and not r["rig_detected"] for r in part),
            "same_region": sum(int(r["rig_target_region"]) == int(r["region"]) for r in part),
        }

    out: dict[str, Any] = {}
    for op in sorted({r["operator"] for r in rows}):
        mine = [r for r in rows if r["operator"] == op]
        groups = {
            "by_distance": binned(mine, "distance_m", DISTANCE_BANDS_M),
            "by_visible": binned(mine, "visible_fraction", VISIBLE_FRACTION_EDGES),
            "by_oblique": binned(mine, "oblique_deg", OBLIQUE_EDGES_DEG),
            "by_side": binned(mine, "target_side", SIDE_EDGES),
        }
        out[op] = {
            **cell(mine),
            **{g: {k: cell(v) for k, v in parts.items()} for g, parts in groups.items() if parts},
        }
    return out


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("run", type=Path, help="a look_fit.py --out directory (or its kept JSON)")
    ap.add_argument("--trials", type=int, required=True, help="as look_fit.py was given")
    ap.add_argument("--seed", type=int, default=0, help="as look_fit.py was given")
    ap.add_argument("--jobs", type=int, default=1)
    ap.add_argument(
        "--attitude",
        action="store_true",
        help="tilt the robot to the camera pitch each look recorded (PyBullet runs), not level",
    )
    ap.add_argument("--out", type=Path, required=True, help="the summary's JSON file")
    args = ap.parse_args(argv)
    if args.run.suffix == ".json":  # a run kept as NAME.json beside NAME.looks.csv.gz
        meta, looks = args.run, args.run.with_suffix(".looks.csv.gz")
    else:
        meta, looks = args.run / "look_fit.json", args.run / "looks.csv.gz"
    for path in (looks, meta):
        if not path.is_file():
            print(f"{path}: no such file (a look_fit.py --out directory?)", file=sys.stderr)
            return 2
    experiment = json.loads(meta.read_text(encoding="utf-8"))["experiment"]
    rows = [r for r in read_looks(looks) if r["state"] == "target"]
    specs = {(s.point, str(s.seed), s.target): s
             for s in EXPERIMENTS[experiment].specs(args.trials, args.seed)}  # fmt: skip
    by_trial: dict[tuple[str, str, str], list[dict[str, Any]]] = defaultdict(list)
    for r in rows:
        by_trial[(r["point"], r["seed"], r["target"])].append(r)
    missing = sorted(k for k in by_trial if k not in specs)
    if missing:
        print(f"--trials {args.trials}: no such trials {missing[:3]}", file=sys.stderr)
        return 2
    tasks = [(specs[k], v) for k, v in sorted(by_trial.items())]
    t0 = time.perf_counter()
    out: list[dict[str, Any]] = []
    replay = functools.partial(replay_looks, attitude=args.attitude)
    for part in run_pool(replay, tasks, args.jobs, progress_lines("replay", len(tasks))):
        out.extend(part)
    doc = {
        "run": str(args.run),
        "experiment": experiment,
        "attitude": "recorded pitch" if args.attitude else "level",
        "trials": len(tasks),
        "rows": len(out),
        "wall_s": round(time.perf_counter() - t0, 1),
        "rig_camera": {
            k: sorted({r[f"rig_camera_{k}"] for r in out})[:5]
            for k in ("height_m", "pitch_deg", "roll_deg")
        },
        "operators": summary_of(out),
    }
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps(doc, indent=1) + "\n", encoding="utf-8")
    with gzip.open(args.out.with_suffix(".csv.gz"), "wt", newline="", encoding="utf-8") as f:
        w = csv.DictWriter(f, fieldnames=list(out[0]) if out else [])
        w.writeheader()
        for r in out:
            w.writerow({k: " ".join(map(str, v)) if isinstance(v, list) else v
                        for k, v in r.items()})  # fmt: skip
    _plot(out, args.out.with_suffix(".png"))
    print(json.dumps(doc, indent=1))
    return 0


def _plot(rows: list[dict[str, Any]], path: Path) -> None:
    """Per operator, the mission's and the rig's positives on the same looks, where the two
    images put the target's cell in the same region and where they do not."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    ops = sorted({r["operator"] for r in rows})
    fig, axes = plt.subplots(1, max(1, len(ops)), figsize=(4.2 * max(1, len(ops)), 3.8),
                             squeeze=False)  # fmt: skip
    for ax, op in zip(axes[0], ops):
        mine = [r for r in rows if r["operator"] == op]
        groups = [
            ("same region", [r for r in mine if int(r["rig_target_region"]) == int(r["region"])]),
            ("other region", [r for r in mine if int(r["rig_target_region"]) != int(r["region"])]),
        ]
        x = np.arange(len(groups))
        looks = [len(g) for _, g in groups]
        ax.bar(x - 0.2, [sum(r["detected"] for r in g) for _, g in groups], 0.4, label="mission")
        ax.bar(x + 0.2, [sum(r["rig_detected"] for r in g) for _, g in groups], 0.4,
               label="rig (stood by hand)")  # fmt: skip
        ax.plot(x, looks, "k_", markersize=30, label="looks")
        ax.set_xticks(x)
        ax.set_xticklabels([f"{name}\n({n} looks)" for (name, _), n in zip(groups, looks)])
        ax.set_title(f"{op} on the target")
        ax.set_ylabel("positives")
        ax.legend(fontsize=8)
    fig.suptitle("mission looks rendered again at the same pose")
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


if __name__ == "__main__":
    sys.exit(main())
