"""Where the repository keeps the robot's and the objects' models (a source checkout's
``urdf/``). Both :mod:`robot.bullet.assets` (the run-time search) and :mod:`robot.bullet.models`
(which writes the models there) use it, so neither imports the other for it."""

from __future__ import annotations

from pathlib import Path


def repo_urdf_dir() -> Path:
    """The ``urdf/`` folder next to the ``robot`` package (a source checkout)."""
    return Path(__file__).resolve().parents[2] / "urdf"
