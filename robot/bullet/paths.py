"""Where the robot's and the objects' models are installed: the package data of
``asppomdp.urdf`` (the repository's ``urdf/`` folder, which pyproject.toml maps to that package).
Both :mod:`robot.bullet.assets` (the run-time search) and :mod:`robot.bullet.models` (which
writes the models there) use it, so neither imports the other for it."""

from __future__ import annotations

import importlib.resources
from pathlib import Path


def packaged_urdf_dir() -> Path:
    """The installed ``asppomdp.urdf`` package's folder (in an editable install, the
    repository's ``urdf/``).

    Where ``asppomdp`` is imported from a source checkout's own folder rather than from the
    installed distribution (``python -m pytest`` or ``python -m asppomdp`` run in the
    repository, which puts it first on the path), there is no ``asppomdp/urdf``: only the
    installed package maps that folder in. The checkout's top-level ``urdf/`` is then the
    same folder."""
    try:
        return Path(str(importlib.resources.files("asppomdp.urdf")))
    except ModuleNotFoundError:
        import asppomdp

        return Path(asppomdp.__file__).resolve().parents[1] / "urdf"
