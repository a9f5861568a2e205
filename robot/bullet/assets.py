"""Where the robot URDF and the object models are found at run time.

Search order for the ``urdf`` folder: ``$ASPPOMDP_URDF_DIR``; the installed package data
(:func:`robot.bullet.paths.packaged_urdf_dir`: the repository's ``urdf/`` in a source checkout
or an editable install). Object models missing from that folder
(for classes outside the ten office classes, say) are written on first use into a per-user
cache, ``$XDG_CACHE_HOME/asppomdp/models`` (or ``~/.cache/...``), by :mod:`robot.bullet.models`.
"""

from __future__ import annotations

import os
from functools import cache
from pathlib import Path

from asppomdp.errors import AspPomdpError
from robot.bullet.paths import packaged_urdf_dir
from robot.world import model_variant

ROBOT_URDF = "robot.urdf"


@cache
def urdf_dir() -> Path:
    """The first folder holding ``robot.urdf`` in the search order above."""
    candidates = []
    if env := os.environ.get("ASPPOMDP_URDF_DIR"):
        candidates.append(Path(env))
    candidates.append(packaged_urdf_dir())
    for c in candidates:
        if (c / ROBOT_URDF).is_file():
            return c
    raise AspPomdpError(
        f"robot URDF not found: looked for {ROBOT_URDF} in " + ", ".join(map(str, candidates))
    )


def robot_urdf_path() -> Path:
    return urdf_dir() / ROBOT_URDF


def cache_dir() -> Path:
    """The per-user cache of built models and fitted appearance models."""
    base = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(base) / "asppomdp"


def _cache_dir() -> Path:
    return cache_dir() / "models"


def variant_of(name: str) -> int:
    """The model variant an object instance uses, a stable function of its name."""
    return model_variant(name)


@cache
def object_urdf_path(cls: str, variant: int) -> Path:
    """The URDF of ``cls`` variant ``variant``, building it into the cache if it is missing."""
    stem = f"{cls}_{variant}.urdf"
    for d in (urdf_dir() / "objects", _cache_dir()):
        if (d / stem).is_file():
            return d / stem
    from robot.bullet.models import make_model, write_model  # trimesh, only to build one

    return write_model(make_model(cls, variant), _cache_dir())
