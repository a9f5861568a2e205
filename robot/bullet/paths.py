"""Where the robot's and the objects' models are installed: the package data of
``asppomdp.urdf`` (the repository's ``urdf/`` folder, which pyproject.toml maps to that package).
Both :mod:`robot.bullet.assets` (the run-time search) and :mod:`robot.bullet.models` (which
writes the models there) use it, so neither imports the other for it."""

from __future__ import annotations

import importlib.resources
from pathlib import Path


def packaged_urdf_dir() -> Path:
    """The installed ``asppomdp.urdf`` package's folder (in a source checkout or an editable
    install, the repository's ``urdf/``)."""
    return Path(str(importlib.resources.files("asppomdp.urdf")))
