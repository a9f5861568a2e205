"""The robot's URDF and the office classes' object models (``objects/``).

Installed as the package data of ``asppomdp.urdf`` (pyproject.toml maps that package to this
folder) and read through :mod:`importlib.resources` (:func:`robot.bullet.paths.packaged_urdf_dir`).
Rewrite ``objects/`` with ``python -m robot.bullet.models``."""
