"""The PyBullet window on a virtual display (Debian's xvfb): stdout stays clean for --json."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys

import pytest

from tests.conftest import REPO

# one worker runs these: xvfb-run -a picks its display number by looking for a free one, and two
# started at once can pick the same
pytestmark = pytest.mark.xdist_group("xvfb")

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


@pytest.mark.slow
@needs_xvfb
def test_gui_screenshot_script_grabs_the_window(tmp_path):
    """scripts/gui_screenshot.py starts its own virtual display, runs a few GUI ticks and saves
    the window: a PNG of the asked width that is not one flat colour."""
    import cv2

    png = tmp_path / "gui.png"
    done = subprocess.run(
        [sys.executable, "scripts/gui_screenshot.py", "--scenario", "apartment", "--tick", "3",
         "--out", str(png), "--width-px", "400"],
        capture_output=True, text=True, cwd=REPO, timeout=300, check=False,
        env={k: v for k, v in os.environ.items() if k != "DISPLAY"},
    )  # fmt: skip
    assert done.returncode == 0, done.stderr
    doc = json.loads(done.stdout)
    assert doc["png"] == str(png) and doc["tick"] == 3
    image = cv2.imread(str(png))
    assert image.shape[1] == 400
    assert image.reshape(-1, 3).std(axis=0).max() > 10  # walls, floor and sky, not a blank
