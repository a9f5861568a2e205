"""Run a mission from Python: for a notebook or a script of one's own.

    from asppomdp.api import run_mission

    outcome = run_mission("office", sim="grid", seed=3)
    print(outcome["target"], outcome["outcome"], outcome["time_units"])

:func:`run_mission` returns the outcome document ``asppomdp run --json`` prints (DESIGN 9), and
raises :class:`asppomdp.errors.AspPomdpError` where the command would exit with status 2.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path
from typing import Any

from asppomdp.errors import AspPomdpError


def run_mission(
    scenario: str | Path = "office",
    *,
    sim: str = "bullet",
    seed: int | None = None,
    target: str | None = None,
    out: str | Path | None = None,
    **settings: Any,
) -> dict[str, Any]:
    """One mission on ``scenario`` (a bundled name or a file), its outcome document.

    ``sim`` is ``"bullet"`` (PyBullet) or ``"grid"``; ``seed`` defaults to the scenario's;
    ``target`` is an object's name or ``absent:CLASS``. With ``out`` the run's folder is
    written there as ``asppomdp run --out`` writes it. ``settings`` are
    :class:`bt.runner.RunOptions` fields (``policy``, ``merge``, ``existence``,
    ``knowledge_fraction``, ``time_limit_units``, ``entropy_threshold``, ``kb_path``, ...)."""
    from bt.runner import SIMS, RunOptions, build_run, run_to_folder
    from robot.scenario.load import load_scenario

    names = {f.name for f in dataclasses.fields(RunOptions)} - {"sim", "seed", "target"}
    unknown = sorted(set(settings) - names)
    if unknown:
        raise AspPomdpError(
            f"run_mission: unknown setting {unknown[0]!r} (known: {', '.join(sorted(names))})"
        )
    if sim not in SIMS:
        raise AspPomdpError(f"run_mission: sim {sim!r} is not one of {', '.join(SIMS)}")
    opts = RunOptions(sim=sim, seed=seed, target=target, **settings)
    run = build_run(load_scenario(scenario), opts)
    return run_to_folder(run, Path(out) if out is not None else None)


__all__ = ["run_mission"]
