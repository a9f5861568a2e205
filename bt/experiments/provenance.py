"""What made a run: the package version, the source commit, and each scenario's sensing model
(its file and a hash of its text), recorded in every summary a run writes (DESIGN 10)."""

from __future__ import annotations

import hashlib
import subprocess
from pathlib import Path
from typing import Any

import bt
from asppomdp import __version__
from pomdp.sensing import sensing_model_text
from robot.scenario.load import load_scenario

SOURCE = Path(bt.__file__).resolve().parents[1]


def _git(*args: str) -> str | None:
    try:
        out = subprocess.run(
            ["git", "-C", str(SOURCE), *args], capture_output=True, text=True, timeout=10
        )
    except (OSError, subprocess.TimeoutExpired):
        return None
    return out.stdout.strip() if out.returncode == 0 else None


def source_commit() -> dict[str, Any]:
    """The commit of the source tree the code runs from, and whether it has changes beside it
    (``None`` for both outside a git checkout, an installed wheel say)."""
    commit = _git("rev-parse", "HEAD")
    if commit is None:
        return {"commit": None, "dirty": None}
    status = _git("status", "--porcelain", "--untracked-files=no")
    return {"commit": commit, "dirty": bool(status) if status is not None else None}


def sensing_model_of(scenario: str) -> dict[str, str]:
    """The sensing model ``scenario`` names: its file (as the scenario gives it) and the SHA-256
    of its text."""
    label, text = sensing_model_text(load_scenario(scenario).sensing_model)
    return {"file": label, "sha256": hashlib.sha256(text.encode("utf-8")).hexdigest()}


def provenance(scenarios: list[str]) -> dict[str, Any]:
    """The ``provenance`` record of a run over ``scenarios``."""
    return {
        "version": __version__,
        **source_commit(),
        "sensing_models": {s: sensing_model_of(s) for s in sorted(set(scenarios))},
    }
