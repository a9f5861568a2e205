"""The robot baselines' heuristic under several readings of "a heuristic policy that makes
greedy action choices" (paper §4.1), on the grid backend with the robot-baselines protocol.

Three action choices, each on two beliefs: the POMDP's alone (as the experiment's heuristic
and POMDP-only baselines) and merged with the ASP prior (``+asp``, as ours):

- ``heuristic``: the nearest cell whose belief is within 10% of the highest, from its nearest
  viewpoint (the experiment's);
- ``greedy``: the look of most immediate entropy reduction, the paper's VS reward, whatever
  the drive costs;
- ``greedy-detection``: the look most likely to detect the target, whatever the drive costs.

``ours`` and ``pomdp-only`` are the experiment's. Each time ratio is over the trials that both
that strategy and ours localized (as the experiment computes it). Prints JSON.

    python scripts/heuristic_readings.py [--trials 30] [--jobs 2] [--out FILE]
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import statistics
import sys
from pathlib import Path

from bt.experiments import EXPERIMENTS
from bt.experiments.trials import TrialSpec, progress_lines, run_options, run_pool, run_trial

# point -> (policy, merge); greedy-detection's reward is set on the mission (see _run)
READINGS: dict[str, tuple[str, str]] = {
    "heuristic": ("heuristic", "none"),
    "heuristic+asp": ("heuristic", "bayesian"),
    "greedy": ("greedy", "none"),
    "greedy+asp": ("greedy", "bayesian"),
    "greedy-detection": ("greedy", "none"),
    "greedy-detection+asp": ("greedy", "bayesian"),
}


def _greedy_detection(spec: TrialSpec) -> dict:
    """A trial whose VS policy is greedy on the detection probability (a policy option the
    trial spec does not carry, so it is set on the mission after the run is built)."""
    from bt.runner import build_run, run_mission
    from pomdp.policies import make_policy
    from robot.scenario.load import load_scenario

    run = build_run(load_scenario(spec.scenario), run_options(spec))
    run.mission.policy = make_policy("greedy", run.mission.streams.policy, reward="detection")
    doc = run_mission(run)
    return {**dataclasses.asdict(spec), "success": doc["success"], "time_units": doc["time_units"],
            "target": doc["target"]}  # fmt: skip


def _run(spec: TrialSpec) -> dict:
    return _greedy_detection(spec) if spec.point.startswith("greedy-detection") else run_trial(spec)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--trials", type=int, default=30, help="trials a target (default 30)")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--out", type=Path)
    args = ap.parse_args()
    exp = EXPERIMENTS["robot-baselines"]
    specs = [dataclasses.replace(s, sim="grid") for s in exp.specs(args.trials, 0)]
    base = [s for s in specs if s.point == "heuristic"]
    specs = [s for s in specs if s.point != "heuristic"]
    for point, (policy, merge) in READINGS.items():
        specs += [dataclasses.replace(s, point=point, policy=policy, merge=merge) for s in base]
    rows = run_pool(_run, specs, args.jobs, progress_lines("readings", len(specs)))
    by: dict[str, dict] = {}
    for r in rows:
        by.setdefault(r["point"], {})[(r["seed"], r["target"])] = r
    ours = by["ours"]
    doc: dict = {"sim": "grid", "trials_a_target": args.trials, "targets": list(exp.targets)}
    for point, got in by.items():
        both = [k for k in ours if ours[k]["success"] and got[k]["success"]]
        mean = statistics.fmean
        doc[point] = {
            "success": round(sum(r["success"] for r in got.values()) / len(got), 3),
            "both_solved": len(both),
            "time_ratio_vs_ours": round(mean(got[k]["time_units"] for k in both)
                                        / mean(ours[k]["time_units"] for k in both), 3),
        }  # fmt: skip
    text = json.dumps(doc, indent=2)
    print(text)
    if args.out:
        args.out.write_text(text + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
