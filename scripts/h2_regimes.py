"""H2 in several regimes: where the paper's shape (both extremes of the entropy threshold cost
time, a wide flat optimum between) appears, and where the curve is monotone.

The h2-human experiment's trials (20% knowledge, humans near half the time, limit 100), run for
a few thresholds under variations of what a question costs and what it is worth:

* ``paper``: the experiment as shipped: the paper's asking rule, a question costs 2 units,
  answers right 70% of the time, "I do not know" 20%, wrong 10%;
* ``cheap``: a question costs 0.5 units;
* ``reliable``: answers right 95% of the time, "I do not know" 5%;
* ``reask``: the re-ask rule (a "where" question answered is asked again only once the room
  belief moved by TV > 0.3);
* ``no-knowledge``: the KB knows no object's room (0%), so an answer is worth more.

    python scripts/h2_regimes.py --trials 30 --jobs 2 --out docs/figures/h2_regimes

Writes ``h2_regimes.json`` (per regime and threshold the mean time, success and questions, and
both extremes' paired cost over the fastest threshold between them), ``h2_regimes.trials.csv``
and ``h2_regimes.png`` (mean time and success against the threshold, one line per regime) into
``--out``; progress on stderr.
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
import time
from dataclasses import replace
from pathlib import Path

from bt.experiments.report import mean_ci95, write_csv
from bt.experiments.trials import progress_lines, run_pool

THRESHOLDS = (0.0, 0.3, 0.6, 0.8, 0.9, 1.0)
REGIMES = ("paper", "cheap", "reliable", "reask", "no-knowledge")


def _trial(job: tuple[str, float, int]) -> dict:
    regime, threshold, seed = job
    from bt.experiments import EXPERIMENTS
    from bt.runner import RunOptions, build_run, run_mission
    from pomdp.human import HumanRates, SimulatedHuman
    from pomdp.vs_pomdp import TimeModel
    from robot.scenario.load import load_scenario

    base = next(s for s in EXPERIMENTS["h2-human"].specs(1, seed) if s.point == "0.0")
    opts = RunOptions(
        sim="grid",
        seed=seed,
        target=base.target,
        existence=base.existence,
        knowledge_fraction=0.0 if regime == "no-knowledge" else base.knowledge_fraction,
        entropy_threshold=threshold,
        time_limit_units=base.time_limit_units,
        human_presence_prob=base.human_presence_prob,
        random_start=True,
        reask_tv=0.3 if regime == "reask" else None,
    )
    run = build_run(load_scenario(base.scenario), opts)
    m = run.mission
    if regime == "cheap":
        m.time_model = replace(m.time_model, question_units=0.5)
    if regime == "reliable":
        m.asking.human = SimulatedHuman(HumanRates(0.95, 0.05, 0.0), m.streams.human, m.plan.rooms)
    assert isinstance(m.time_model, TimeModel)
    doc = run_mission(run)
    return {
        "regime": regime,
        "threshold": threshold,
        "seed": seed,
        "success": bool(doc["success"]),
        "time_units": float(doc["time_units"]),
        "human_queries": int(doc["human_queries"]),
    }


def _extremes_paired(rows: list[dict], regime: str) -> dict:
    """Both extremes of the threshold against the regime's fastest one in between, paired by
    seed (the thresholds share worlds, starts and humans): the mean time each costs over it
    with its 95% interval."""
    times = {h: {x["seed"]: x["time_units"] for x in rows
                 if x["regime"] == regime and x["threshold"] == h} for h in THRESHOLDS}  # fmt: skip
    best = min(THRESHOLDS[1:-1], key=lambda h: statistics.fmean(times[h].values()))
    out: dict = {"best": f"{best:.1f}"}
    for h in (THRESHOLDS[0], THRESHOLDS[-1]):
        diff = [times[h][k] - times[best][k] for k in sorted(times[h].keys() & times[best].keys())]
        out[f"{h:.1f}"] = {"time_diff": round(statistics.fmean(diff), 3),
                           "time_diff_ci95": mean_ci95(diff)}  # fmt: skip
    return out


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--trials", type=int, default=30)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--out", default="docs/figures/h2_regimes")
    args = ap.parse_args(argv)
    jobs = [(r, h, args.seed + i) for r in REGIMES for h in THRESHOLDS for i in range(args.trials)]
    t0 = time.perf_counter()
    rows = run_pool(_trial, jobs, args.jobs, progress_lines("h2-regimes", len(jobs)))
    summary: dict = {"trials": args.trials, "seed0": args.seed, "regimes": {}}
    for r in REGIMES:
        summary["regimes"][r] = {}
        for h in THRESHOLDS:
            rs = [x for x in rows if x["regime"] == r and x["threshold"] == h]
            t = [x["time_units"] for x in rs]
            summary["regimes"][r][f"{h:.1f}"] = {
                "time_units_mean": round(statistics.fmean(t), 3),
                "time_units_sem": round(statistics.stdev(t) / len(t) ** 0.5, 3),
                "success": round(sum(x["success"] for x in rs) / len(rs), 3),
                "human_queries_mean": round(statistics.fmean(x["human_queries"] for x in rs), 2),
            }
        summary["regimes"][r]["paired"] = _extremes_paired(rows, r)
    summary["wall_s"] = round(time.perf_counter() - t0, 1)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    (out / "h2_regimes.json").write_text(json.dumps(summary, indent=2) + "\n")
    write_csv(out / "h2_regimes.trials.csv", rows)
    _plot(summary, out / "h2_regimes.png")
    print(json.dumps(summary, indent=2))
    return 0


def _plot(summary: dict, path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (a, b) = plt.subplots(1, 2, figsize=(10, 3.8))
    for r, regime in summary["regimes"].items():
        pts = {h: p for h, p in regime.items() if h != "paired"}
        hs = [float(h) for h in pts]
        means = [p["time_units_mean"] for p in pts.values()]
        half = [1.96 * p["time_units_sem"] for p in pts.values()]
        a.errorbar(hs, means, yerr=half, label=r, capsize=2)
        b.plot(hs, [p["success"] for p in pts.values()], marker="o", label=r)
    a.set_xlabel("entropy threshold")
    a.set_ylabel("mean time (units), 95% CI")
    b.set_xlabel("entropy threshold")
    b.set_ylabel("success")
    a.legend(fontsize=8)
    fig.suptitle(f"H2 by regime ({summary['trials']} trials a point)")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


if __name__ == "__main__":
    sys.exit(main())
