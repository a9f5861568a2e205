"""Run a short mission in the PyBullet window and save a screenshot of it.

    python scripts/gui_screenshot.py [--out docs/pybullet_gui.png] [--scenario office]
                                     [--seed 3] [--tick N] [--width-px 800] [--distance-m 4]

Without a display it starts itself again under ``xvfb-run`` (Debian's ``xvfb``), on a virtual
screen the size of PyBullet's window. The mission is the one ``asppomdp run --gui`` runs, up
to tick ``--tick`` (or its end, if sooner): there PyBullet's camera is put behind the robot
and the screen is grabbed from the X server (Pillow's ``ImageGrab``), downscaled to
``--width-px`` and written as PNG. It prints one JSON document: the PNG, the tick it was taken
at, and the mission's outcome then (``timeout`` when stopped at ``--tick``). Errors exit 2.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import shutil
import subprocess
import sys
import time
from pathlib import Path

SCREEN = (1024, 768)  # PyBullet's window opens at this size


def parse_args(argv: list[str]) -> argparse.Namespace:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--out", default="docs/pybullet_gui.png", help="PNG to write")
    p.add_argument("--scenario", default="office")
    p.add_argument("--seed", type=int, default=3)
    p.add_argument("--tick", type=int, default=50, help="tick to take the screenshot at")
    p.add_argument("--width-px", type=int, default=800, help="width of the saved PNG")
    p.add_argument("--distance-m", type=float, default=3.5, help="the GUI camera's distance")
    return p.parse_args(argv)


def rerun_under_xvfb(argv: list[str]) -> int:
    exe = shutil.which("xvfb-run")
    if exe is None:
        print(
            "gui_screenshot: error: no display and no xvfb-run (Debian's xvfb) to make one",
            file=sys.stderr,
        )
        return 2
    screen = f"-screen 0 {SCREEN[0]}x{SCREEN[1]}x24"
    cmd = [exe, "-a", "-s", screen, sys.executable, str(Path(__file__).resolve()), *argv]
    return subprocess.run(cmd, check=False).returncode


def main(argv: list[str]) -> int:
    if not os.environ.get("DISPLAY"):
        return rerun_under_xvfb(argv)
    args = parse_args(argv)
    import cv2
    import numpy as np
    import pybullet as p
    from PIL import ImageGrab

    from asppomdp.errors import AspPomdpError
    from bt.runner import RunOptions, build_run, run_mission
    from robot.bullet.backend import BulletBackend
    from robot.scenario.load import load_scenario

    out = Path(args.out)
    if not out.parent.is_dir():
        print(f"gui_screenshot: error: {out}: folder {out.parent} does not exist", file=sys.stderr)
        return 2
    try:
        scenario = load_scenario(args.scenario)
        # the mission stops at the screenshot's tick: the rest would only cost time
        opts = RunOptions(sim="bullet", seed=args.seed, gui=True, max_ticks=max(1, args.tick))
        run = build_run(scenario, opts)
    except AspPomdpError as exc:
        print(f"gui_screenshot: error: {exc}", file=sys.stderr)
        return 2
    backend = run.mission.backend
    assert isinstance(backend, BulletBackend)  # sim="bullet"
    client = backend.sim.client
    if client.getConnectionInfo()["connectionMethod"] != p.GUI:
        print("gui_screenshot: error: PyBullet did not open its window", file=sys.stderr)
        return 2
    # the window draws nothing until the screenshot: software OpenGL on a virtual display
    # would slow every physics step down
    client.configureDebugVisualizer(p.COV_ENABLE_RENDERING, 0)
    shot: dict[str, object] = {}

    def grab(mission, ticks: int) -> None:
        if shot or (ticks < args.tick and mission.outcome is None):
            return
        # from behind and above the robot, along its heading (PyBullet's camera yaw 0 looks
        # along +y, the map's north)
        pose = mission.backend.robot_pose()
        client.resetDebugVisualizerCamera(
            cameraDistance=args.distance_m,
            cameraYaw=math.degrees(pose.yaw) - 90.0,
            cameraPitch=-60.0,
            cameraTargetPosition=[pose.x, pose.y, 0.3],
        )
        client.configureDebugVisualizer(p.COV_ENABLE_RENDERING, 1)
        time.sleep(2.0)  # the window redraws in its own thread
        rgb = np.asarray(ImageGrab.grab().convert("RGB"))
        h, w = rgb.shape[:2]
        small = cv2.resize(
            rgb, (args.width_px, round(h * args.width_px / w)), interpolation=cv2.INTER_AREA
        )
        cv2.imwrite(
            str(out), cv2.cvtColor(small, cv2.COLOR_RGB2BGR), [cv2.IMWRITE_PNG_COMPRESSION, 9]
        )
        shot.update(png=str(out), tick=ticks, screen=[w, h])

    doc = run_mission(run, progress=grab)
    if not shot:
        print("gui_screenshot: error: the mission ended before any tick", file=sys.stderr)
        return 2
    json.dump({**shot, "ticks": doc["ticks"], "outcome": doc["outcome"]}, sys.stdout)
    sys.stdout.write("\n")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
