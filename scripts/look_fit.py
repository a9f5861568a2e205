"""Does the grid predict PyBullet's perception where the policy looks?

Runs an experiment's own trials (its first ``--trials`` a point, of ``--point`` only if given)
on ``--sim`` with :class:`bt.calibration.fit.looks.FitRecorder`, and prints, per operator and
region state,
the positives observed against those the grid's sampling model expects on the same looks
(labelled as the grid labels regions, from the robot's pose), with z-scores and per distance
bin. On ``--sim grid`` the two agree up to chance; on ``--sim bullet`` the difference is what
the grid gets wrong about PyBullet on missions' looks.

    python scripts/look_fit.py --experiment robot-baselines --point ours --trials 2 \\
        --sim bullet --jobs 2 --out runs/look-fit-bullet

Writes ``look_fit.json`` (the summary and the trials), ``looks.csv.gz`` (one row per applied
operator) and ``look_fit.png`` (observed against expected rates) into ``--out``; progress on
stderr.
"""

from __future__ import annotations

import argparse
import csv
import gzip
import json
import sys
import time
from pathlib import Path

from bt.calibration.fit.looks import STATES, collect_look_fit, summarise
from bt.experiments import EXPERIMENTS
from bt.experiments.trials import progress_lines


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--experiment", default="robot-baselines", choices=sorted(EXPERIMENTS))
    ap.add_argument("--point", default=None, help="only this point's trials")
    ap.add_argument("--trials", type=int, default=2, help="trials a point (the first ones)")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--only", action="append", default=[], metavar="SEED:TARGET",
                    help="only these trials (repeatable)")  # fmt: skip
    ap.add_argument("--sim", choices=("grid", "bullet"), default="grid")
    ap.add_argument("--jobs", type=int, default=1)
    ap.add_argument("--out", type=Path, required=True)
    args = ap.parse_args(argv)
    specs = [s for s in EXPERIMENTS[args.experiment].specs(args.trials, args.seed)
             if s.mode == "mission" and (args.point is None or s.point == args.point)]  # fmt: skip
    if not specs:
        print(f"--point: {args.experiment} has no point {args.point!r}", file=sys.stderr)
        return 2
    if args.only:
        only = {tuple(x.split(":", 1)) for x in args.only}
        specs = [s for s in specs if (str(s.seed), s.target) in only]
        if len(specs) < len(only):
            print(f"--only: no such trials among the first {args.trials}", file=sys.stderr)
            return 2
    from pomdp.sensing import load_sensing_model
    from robot.scenario.load import load_scenario

    model = load_sensing_model(load_scenario(specs[0].scenario).sensing_model)
    edges = next((o.rates.edges_m for o in model.sp.operators if o.rates is not None), ())
    t0 = time.perf_counter()
    records, trials = collect_look_fit(
        specs, args.sim, args.jobs, progress_lines("look-fit", len(specs))
    )
    summary = {
        "experiment": args.experiment,
        "point": args.point,
        "sim": args.sim,
        "trials": len(trials),
        "looks": sum(t["looks"] for t in trials),
        "success": round(sum(t["success"] for t in trials) / len(trials), 4),
        "decisions_mean": round(sum(t["decisions"] for t in trials) / len(trials), 3),
        "wall_s": round(time.perf_counter() - t0, 1),
        "fit": summarise(records, edges),
    }
    args.out.mkdir(parents=True, exist_ok=True)
    doc = {**summary, "trial_outcomes": trials}
    (args.out / "look_fit.json").write_text(json.dumps(doc, indent=1) + "\n", encoding="utf-8")
    with gzip.open(args.out / "looks.csv.gz", "wt", newline="", encoding="utf-8") as f:
        w = csv.DictWriter(f, fieldnames=list(records[0]) if records else [])
        w.writeheader()
        for r in records:  # lists (names, the pose) space-separated
            w.writerow({k: " ".join(map(str, v)) if isinstance(v, list) else v
                        for k, v in r.items()})  # fmt: skip
    _plot(summary, args.out / "look_fit.png")
    print(json.dumps(summary, indent=2))
    return 0


def _plot(summary: dict, path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    fit = summary["fit"]
    ops = list(fit)
    fig, axes = plt.subplots(1, len(ops), figsize=(4.5 * len(ops), 4), squeeze=False)
    for ax, op in zip(axes[0], ops):
        states = [s for s in STATES if s in fit[op]]
        x = np.arange(len(states))
        obs = [fit[op][s]["observed_rate"] for s in states]
        exp = [fit[op][s]["expected_rate"] for s in states]
        ax.bar(x - 0.2, exp, 0.4, label="grid's model")
        ax.bar(x + 0.2, obs, 0.4, label=f"{summary['sim']}, observed")
        for i, s in enumerate(states):
            ax.annotate(f"n={fit[op][s]['n']}", (x[i], max(obs[i], exp[i])), ha="center",
                        va="bottom", fontsize=8)  # fmt: skip
        ax.set_xticks(x)
        ax.set_xticklabels(states)
        ax.set_title(op)
        ax.set_ylim(0, 1.1)
        ax.set_ylabel("positive rate")
    axes[0][0].legend(loc="upper right")
    fig.suptitle(f"{summary['experiment']} on {summary['sim']}: {summary['looks']} looks, "
                 f"{summary['trials']} trials")  # fmt: skip
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


if __name__ == "__main__":
    sys.exit(main())
