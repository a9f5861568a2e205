"""The PyBullet window on a virtual display (Debian's xvfb): stdout stays clean for --json."""

from __future__ import annotations

import json
import shutil
import subprocess
import sys

import pytest

from tests.conftest import REPO

XVFB_RUN = shutil.which("xvfb-run")
needs_xvfb = pytest.mark.skipif(
    XVFB_RUN is None,
    reason="no xvfb-run on PATH (Debian's xvfb; .ci/run installs it when it runs as root with "
    "apt-get): the GUI tests need a virtual display",
)

_WORLD_SCRIPT = """
import json, pybullet as p
from robot.bullet.world import BulletWorld
from tests.robot.bullet_worlds import small_plan
world = BulletWorld(small_plan(), gui=True)
method = world.client.getConnectionInfo()["connectionMethod"]
world.step(10)
print("printed while the window was open")
world.close()
print(json.dumps({"gui": method == p.GUI}))
"""


def _xvfb(args: list[str], timeout_s: float) -> subprocess.CompletedProcess[str]:
    assert XVFB_RUN is not None
    return subprocess.run(
        [XVFB_RUN, "-a", "-s", "-screen 0 1024x768x24", *args],
        capture_output=True,
        text=True,
        cwd=REPO,
        timeout=timeout_s,
        check=False,
    )


@needs_xvfb
def test_gui_world_keeps_stdout_clean():
    """A GUI world's log lines (its threads print until disconnect) go to stderr, not stdout;
    after close, stdout is stdout again."""
    done = _xvfb([sys.executable, "-c", _WORLD_SCRIPT], 120)
    assert done.returncode == 0, done.stderr
    assert json.loads(done.stdout) == {"gui": True}, done.stdout
    # what PyBullet's GUI printed, and what Python printed while it was open, went to stderr
    assert "stopping threads" in done.stderr
    assert "printed while the window was open" in done.stderr


@pytest.mark.slow
@needs_xvfb
def test_run_gui_json_is_one_json_document():
    """`asppomdp run --gui --json` under Xvfb prints one JSON document and nothing else (a
    short mission: a time limit of 2 units)."""
    argv = ["run", "apartment", "--gui", "--json", "--no-artifacts", "--time-limit", "2"]
    done = _xvfb([sys.executable, "-m", "asppomdp", *argv], 300)
    assert done.returncode == 0, done.stderr
    doc = json.loads(done.stdout)
    assert doc["sim"] == "bullet" and doc["outcome"] in ("found", "absent", "timeout")
    assert doc["ticks"] > 1
    assert "stopping threads" in done.stderr  # the window was open: its lines went to stderr
