"""The six experiments of DESIGN 10: their points, trial settings and paper figures.

- ``h1-asp``: ASP-only room accuracy (top-1, top-2) against knowledge 0-100% (Fig. 4a).
- ``h1-combined``: ASP+POMDP localization accuracy against knowledge, limit 100 (Fig. 4b).
- ``merging``: localization-error CDF of the four mergers at 20% knowledge plus periodic
  additions (Fig. 5a).
- ``h2-human``: accuracy and time against the entropy threshold for asking (Fig. 5b).
- ``h3-absent``: target present or absent 50/50, with and without existence tracking (Fig. 6).
- ``robot-baselines``: PyBullet, time of POMDP-only and heuristic relative to ours (§4.1).
- ``planning``: the flat VS-POMDP against ASP room planning (``--planner asp``) on the office
  and generated floors of 10, 20 and 30 rooms (not the paper's: its future work).
- ``multi-target``: one joint mission for 1, 2, 3 or 5 targets against one mission a target in
  turn (``sequential``), on the same worlds, starts and targets (not the paper's).

Humans are away in H1, merging and H3 (the paper evaluates them in H2 only); existence
tracking is off except in H3, as the paper says for H1 and H2.
"""

from __future__ import annotations

import tempfile
from collections.abc import Callable
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any, get_args

from asppomdp.names import MergeName
from bt.experiments.trials import TrialSpec

KNOWLEDGE_LEVELS = tuple(round(0.1 * i, 1) for i in range(11))
ENTROPY_THRESHOLDS = tuple(round(0.1 * i, 1) for i in range(11))
MERGERS: tuple[str, ...] = get_args(MergeName)


@dataclass(frozen=True)
class Experiment:
    name: str
    what: str
    paper: str
    x_label: str
    points: Callable[[TrialSpec], list[tuple[str, TrialSpec]]]
    default_trials: int = 5000
    scenario: str = "office"
    sim: str = "grid"
    targets: tuple[str, ...] = field(default_factory=tuple)
    # one of the paper's six, which `experiment all` runs
    in_all: bool = True

    def specs(
        self,
        trials: int,
        seed0: int,
        scenario: str | None = None,
        targets: tuple[str, ...] | None = None,
    ) -> list[TrialSpec]:
        """Every trial of every point; trial ``i`` of each point uses seed ``seed0 + i``.

        ``targets`` replaces the experiment's fixed targets (those name objects of the bundled
        office, so another scenario without ``targets`` draws one per trial).
        """
        base = TrialSpec(self.name, "", scenario or self.scenario, seed0, sim=self.sim)
        fixed = targets if targets is not None else self.targets
        if scenario not in (None, self.scenario) and targets is None:
            fixed = ()
        out = []
        for label, point in self.points(base):
            points_targets = fixed or (point.target,)
            for target in points_targets:
                for i in range(trials):
                    out.append(replace(point, point=label, seed=seed0 + i, target=target))
        return out


def _h1_asp(base: TrialSpec) -> list[tuple[str, TrialSpec]]:
    return [(f"{k:.1f}", replace(base, mode="asp", knowledge_fraction=k)) for k in KNOWLEDGE_LEVELS]


def _h1_combined(base: TrialSpec) -> list[tuple[str, TrialSpec]]:
    common = replace(base, human_presence_prob=0.0, existence="off", time_limit_units=100.0)
    return [(f"{k:.1f}", replace(common, knowledge_fraction=k)) for k in KNOWLEDGE_LEVELS]


def _merging(base: TrialSpec) -> list[tuple[str, TrialSpec]]:
    common = replace(
        base,
        human_presence_prob=0.0,
        existence="off",
        knowledge_fraction=0.2,
        knowledge_additions_every=4,
        time_limit_units=100.0,
    )
    return [(m, replace(common, merge=m)) for m in MERGERS]


def _h2_human(base: TrialSpec) -> list[tuple[str, TrialSpec]]:
    # the paper's asking rule: whenever a human is near and the entropy is above the threshold
    # (the re-ask rule would hide what the threshold costs)
    common = replace(
        base, human_presence_prob=0.5, existence="off", knowledge_fraction=0.2,
        time_limit_units=100.0, reask_tv=None,
    )  # fmt: skip
    return [(f"{h:.1f}", replace(common, entropy_threshold=h)) for h in ENTROPY_THRESHOLDS]


def h3_point(existence: str, present: bool) -> str:
    """An H3 point's label: the existence strategy and the case, ``paper/absent``."""
    return f"{existence}/{'present' if present else 'absent'}"


def h3_strategy(label: str) -> str:
    """The existence strategy of an H3 point's label (:func:`h3_point`), ``paper``."""
    return label.partition("/")[0]


def _h3_absent(base: TrialSpec) -> list[tuple[str, TrialSpec]]:
    # the KB is fixed during H3 trials; the baseline without existence tracking claims "absent"
    # when the time limit passes without a find, as the paper's does
    common = replace(
        base, human_presence_prob=0.0, knowledge_fraction=0.5, time_limit_units=100.0,
        fixed_kb=True,
    )  # fmt: skip
    points = []
    for existence in ("paper", "exact", "off"):
        for present in (True, False):
            label = h3_point(existence, present)
            target = "*" if present else "absent:*"
            spec = replace(
                common, existence=existence, target=target, absent_at_time_limit=existence == "off"
            )
            points.append((label, spec))
    return points


# The paper's robot baselines' time over ours (§4.1: "≈ 1.6 times", "≈ 2.4 for the heuristic")
ROBOT_PAPER_RATIOS = {"ours": 1.0, "pomdp-only": 1.6, "heuristic": 2.4}


def _robot_baselines(base: TrialSpec) -> list[tuple[str, TrialSpec]]:
    # the paper's robot trials had no time limit; max_steps still bounds a mission.  Both
    # baselines act on the POMDP's beliefs alone: the paper finds the heuristic slower than
    # POMDP beliefs alone (2.4x against 1.6x); given the ASP prior, the greedy choices we
    # measured took 1.05-1.60x our time, without it 1.71-2.84x (docs/EXPERIMENTS.md, robot
    # baselines; scripts/heuristic_readings.py)
    common = replace(base, human_presence_prob=0.0, existence="off", time_limit_units=1e9)
    return [
        ("ours", replace(common, policy="info-gain", merge="bayesian")),
        ("pomdp-only", replace(common, policy="info-gain", merge="none")),
        ("heuristic", replace(common, policy="heuristic", merge="none")),
    ]


# the planning experiment's floors: rooms -> (rows, cols, objects); 30 rooms as the issue's
PLANNING_FLOORS = {10: (30, 30, 20), 20: (45, 45, 30), 30: (60, 60, 40)}
PLANNING_CASES = ("knowledge", "no-knowledge", "absent")
PLANNERS = ("none", "asp")


def planning_scenario(rooms: int) -> str:
    """The path of the generated floor of ``rooms`` rooms (seed 0), written once to the
    temporary folder: the same arguments give the same file (robot.scenario.generate)."""
    from robot.scenario.generate import GenerateRequest, generate_scenario

    rows, cols, objects = PLANNING_FLOORS[rooms]
    text = generate_scenario(GenerateRequest(rooms, (rows, cols), objects, seed=0))
    folder = Path(tempfile.gettempdir()) / "asppomdp-planning"
    folder.mkdir(exist_ok=True)
    path = folder / f"generated-{rows}x{cols}-{rooms}rooms-{objects}objects-0.toml"
    if not path.exists() or path.read_text(encoding="utf-8") != text:
        path.write_text(text, encoding="utf-8")
    return str(path)


def planning_point(world: str, case: str, planner: str) -> str:
    return f"{world}/{case}/{planner}"


def _planning(base: TrialSpec) -> list[tuple[str, TrialSpec]]:
    # humans away, so the planners differ in nothing else; existence tracked (the paper's
    # equations), so an absent target can be declared absent
    common = replace(base, human_presence_prob=0.0, existence="paper")
    worlds = [("office", base.scenario)]
    worlds += [(f"{n}-rooms", planning_scenario(n)) for n in PLANNING_FLOORS]
    out = []
    for world, scenario in worlds:
        for case in PLANNING_CASES:
            spec = replace(common, scenario=scenario)
            if case == "no-knowledge":
                spec = replace(spec, knowledge_fraction=0.0)
            if case == "absent":
                spec = replace(spec, target="absent:*")
            out += [(planning_point(world, case, p), replace(spec, planner=p)) for p in PLANNERS]
    return out


# the multi-target experiment's target counts and searches
TARGET_COUNTS = (1, 2, 3, 5)
SEARCHES = ("joint", "sequential")


def multi_target_point(n: int, search: str) -> str:
    return f"{n}/{search}"


def _multi_target(base: TrialSpec) -> list[tuple[str, TrialSpec]]:
    # humans away, so the searches differ in nothing else; no time limit, as a sequential
    # search's missions would each have their own (max_steps still bounds a mission)
    common = replace(base, human_presence_prob=0.0, time_limit_units=1e9)
    out = []
    for n in TARGET_COUNTS:
        spec = replace(common, target="*" if n == 1 else f"*{n}")
        out.append((multi_target_point(n, "joint"), spec))
        out.append((multi_target_point(n, "sequential"), replace(spec, mode="sequential")))
    return out


EXPERIMENTS: dict[str, Experiment] = {
    e.name: e
    for e in (
        Experiment(
            "h1-asp", "ASP-only room accuracy vs knowledge", "100%: ~1.0; 50%: 0.7 top-1, "
            "0.95 top-2", "knowledge in the KB", _h1_asp,
        ),
        Experiment(
            "h1-combined", "ASP+POMDP localization accuracy vs knowledge (limit 100)",
            "100%: 0.96", "knowledge in the KB", _h1_combined,
        ),
        Experiment(
            "merging", "localization error CDF by merging strategy (20% knowledge + additions)",
            "Bayesian: >80% of trials <= 5 cells", "localization error (cells)", _merging,
        ),
        Experiment(
            "h2-human", "accuracy and time vs entropy threshold for asking a human",
            "flat optimum over a wide range", "normalized entropy threshold", _h2_human,
        ),
        Experiment(
            "h3-absent", "target present or absent 50/50, with and without existence tracking",
            "90% of trials within 75 units", "time units", _h3_absent,
        ),
        Experiment(
            "robot-baselines", "PyBullet: time of POMDP-only and heuristic relative to ours",
            f"~{ROBOT_PAPER_RATIOS['pomdp-only']}x and ~{ROBOT_PAPER_RATIOS['heuristic']}x",
            "strategy", _robot_baselines, default_trials=30, sim="bullet",
            targets=("printer3", "laptop2", "router4", "camera1", "monitor5"),
        ),
        Experiment(
            "planning", "flat VS-POMDP against ASP room planning (--planner asp)",
            "not in the paper (its future work)", "world / case", _planning,
            default_trials=100, in_all=False,
        ),
        Experiment(
            "multi-target", "several targets: one joint mission against one mission a target",
            "not in the paper (pomdp_py's multi-object search)", "targets / search",
            _multi_target, default_trials=200, in_all=False,
        ),
    )
}  # fmt: skip


def describe() -> list[dict[str, Any]]:
    return [
        {"name": e.name, "what": e.what, "paper": e.paper, "default_trials": e.default_trials}
        for e in EXPERIMENTS.values()
    ]
