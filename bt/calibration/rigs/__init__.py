"""Rendering: PyBullet rigs that photograph objects and record what the camera recognises.

Nothing here imports :mod:`pomdp`: the rigs measure, :mod:`bt.calibration.fit` models."""
