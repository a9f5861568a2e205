"""Fixtures of the robot tests: the PyBullet photo studio, one per test module."""

from __future__ import annotations

import pytest

from robot.bullet.studio import Studio


@pytest.fixture(scope="module")
def studio():
    s = Studio()
    yield s
    s.close()
