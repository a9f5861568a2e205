"""Sensitivity of the experiments' headline points to the world and the models.

Variants: the class home probability ``p_home`` of the generator (0.95 as shipped, 0.8, 0.6),
the prior's smoothing λ (0.5 as shipped, 0.1, 2.0) and the sensing model (the calibrated one,
and one whose non-target positive rates, every operator's on distractors, other objects and empty
regions, and the scale of resembling siblings' feature matches, are halved). For each, seeded
trials of h1-combined at 0%, 50% and 100% knowledge and of h3-absent with the paper's existence
equations (present and absent targets) and the exact variant (absent targets): the same seeds
and starts in every variant.

    python scripts/sensitivity.py --trials 60 --jobs 2 --out docs/figures/sensitivity

Writes ``sensitivity.json`` and ``sensitivity.png`` into ``--out``; progress on stderr.
"""

from __future__ import annotations

import argparse
import functools
import json
import statistics
import sys
import time
from dataclasses import replace
from pathlib import Path

from bt.experiments.trials import progress_lines, run_pool

VARIANTS = (
    "shipped", "p_home=0.8", "p_home=0.6", "lambda=0.1", "lambda=2.0", "sensing=half-fp",
)  # fmt: skip
POINTS = (
    ("h1-combined", "0.0"), ("h1-combined", "0.5"), ("h1-combined", "1.0"),
    ("h3-absent", "paper/present"), ("h3-absent", "paper/absent"), ("h3-absent", "exact/absent"),
)  # fmt: skip


def _scenario_for(variant: str, work: Path) -> str:
    """The office, or a copy of it with the variant's [generate] or [sensing] setting."""
    from robot.scenario.load import load_scenario

    office = load_scenario("office")
    text = Path(office.source).read_text(encoding="utf-8")
    if variant.startswith("p_home="):
        text = text.replace("p_home = 0.95", f"p_home = {variant.split('=')[1]}")
    elif variant == "sensing=half-fp":
        model = work / "sensing_half_fp.json"
        text = text.replace('model = "default"', f'model = "{model.as_posix()}"')
    else:
        return "office"
    path = work / f"office_{variant.replace('=', '_')}.toml"
    path.write_text(text, encoding="utf-8")
    return str(path)


def _half_fp_model(work: Path) -> None:
    from importlib.resources import files

    doc = json.loads((files("pomdp") / "data" / "sensing_default.json").read_text())
    for op in doc["sp"]["operators"].values():
        op["fpr"] = round(op["fpr"] / 2, 6)
        for state in ("distractor", "other", "empty"):
            op["rates"][state] = [[round(r / 2, 6) for r in row] for row in op["rates"][state]]
    if doc.get("resemblance") is not None:  # the grid's feature matches on resembling siblings
        doc["resemblance"]["scale"] = round(doc["resemblance"]["scale"] / 2, 6)
    (work / "sensing_half_fp.json").write_text(json.dumps(doc, indent=1))


def _trial(job: tuple[str, str, str, str, int]) -> dict:
    variant, scenario, experiment, point, seed = job
    import bt.knowledge
    from bt.experiments import EXPERIMENTS
    from bt.experiments.trials import run_trial
    from reasoning.priors import PriorConfig, compute_prior

    if variant.startswith("lambda="):
        lam = float(variant.split("=")[1])
        prior_with_lambda = functools.partial(compute_prior, config=PriorConfig(smoothing=lam))
        bt.knowledge.compute_prior = prior_with_lambda  # this worker's variant only
    else:
        bt.knowledge.compute_prior = compute_prior
    spec = next(s for s in EXPERIMENTS[experiment].specs(1, seed) if s.point == point)
    row = run_trial(replace(spec, scenario=scenario))
    return {"variant": variant, "experiment": experiment, "point": point, "seed": seed,
            "success": bool(row["success"]), "time_units": float(row["time_units"])}  # fmt: skip


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--trials", type=int, default=60)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--out", default="docs/figures/sensitivity")
    args = ap.parse_args(argv)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    _half_fp_model(out)
    scenarios = {v: _scenario_for(v, out) for v in VARIANTS}
    jobs = [
        (v, scenarios[v], e, p, args.seed + i)
        for v in VARIANTS
        for e, p in POINTS
        for i in range(args.trials)
    ]
    t0 = time.perf_counter()
    rows = run_pool(_trial, jobs, args.jobs, progress_lines("sensitivity", len(jobs)))
    summary: dict = {"trials": args.trials, "seed0": args.seed, "variants": {}}
    for v in VARIANTS:
        summary["variants"][v] = {}
        for e, p in POINTS:
            rs = [r for r in rows if r["variant"] == v and r["experiment"] == e and r["point"] == p]
            t = [r["time_units"] for r in rs]
            summary["variants"][v][f"{e}:{p}"] = {
                "success": round(sum(r["success"] for r in rs) / len(rs), 3),
                "time_units_mean": round(statistics.fmean(t), 2),
                "time_units_sem": round(statistics.stdev(t) / len(t) ** 0.5, 2),
            }
    summary["wall_s"] = round(time.perf_counter() - t0, 1)
    (out / "sensitivity.json").write_text(json.dumps(summary, indent=2) + "\n")
    _plot(summary, out / "sensitivity.png")
    print(json.dumps(summary, indent=2))
    return 0


def _plot(summary: dict, path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    keys = [f"{e}:{p}" for e, p in POINTS]
    fig, (a, b) = plt.subplots(1, 2, figsize=(12, 4))
    width = 0.8 / len(summary["variants"])
    x = np.arange(len(keys))
    for i, (v, pts) in enumerate(summary["variants"].items()):
        a.bar(x + i * width, [pts[k]["success"] for k in keys], width, label=v)
        b.bar(x + i * width, [pts[k]["time_units_mean"] for k in keys], width,
              yerr=[1.96 * pts[k]["time_units_sem"] for k in keys], label=v)  # fmt: skip
    for ax, label in ((a, "success"), (b, "mean time (units), 95% CI")):
        ax.set_xticks(x + 0.4 - width / 2)
        ax.set_xticklabels([k.replace("h1-combined:", "H1 ").replace("h3-absent:", "H3 ")
                            for k in keys], rotation=30, ha="right", fontsize=8)  # fmt: skip
        ax.set_ylabel(label)
    a.legend(fontsize=7)
    fig.suptitle(f"Sensitivity ({summary['trials']} trials a point, same seeds)")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


if __name__ == "__main__":
    sys.exit(main())
