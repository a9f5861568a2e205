"""Benchmark: the bullet backend's physics, rendering, vision and driving speed.

On the bundled office (world seed 7, fifty objects), DIRECT mode:

- ``steps_per_s``: physics steps per wall-clock second while the robot drives (controller
  included);
- ``render_ms``: one RGB + depth + segmentation render (TinyRenderer) at the camera's
  ``image_px`` (width, height), mean;
- ``ops_ms_per_scene``: every operator (colour, shape, features) on every region (3x3) of one
  scene for the target (features instance-level, for the target's name), mean over
  scenes; aim <= 20 ms;
- ``recognise_ms_per_scene``: ``seen_objects`` (the image-only recogniser), mean over scenes,
  instance models fitted beforehand;
- ``drive_sim_to_wall``: simulated seconds per wall second over whole navigations; aim >= 10;
- ``ops_ms``: the per-operator split (mean per region), the basis of the calibration's fixed
  operator costs.

    python benchmarks/bullet.py --json
"""

from __future__ import annotations

import argparse
import json
import time

import numpy as np

from robot.bullet.backend import BulletBackend
from robot.bullet.camera import render
from robot.scenario.load import load_scenario
from robot.scenario.worlds import build_world
from robot.vision.operators import OPERATORS

GOALS = [(4, 3), (4, 11), (10, 3), (10, 11), (0, 0)]
LOOKS = [(3, 3), (5, 4), (9, 3), (11, 10), (4, 10)]


def measure(repeats: int) -> dict[str, object]:
    world = build_world(load_scenario("office"), np.random.default_rng(7))
    target = world.target
    with BulletBackend(world) as backend:
        backend.model(target.cls)  # fit (or load) the appearance models outside the timing
        backend.instance(target.name, target.cls)
        for name, cls in backend.candidates:
            backend.model(cls)
            backend.instance(name, cls)
        steps, sim0, t0 = 0, backend.sim.sim_time_s, time.perf_counter()
        for goal in GOALS:
            nav = backend.navigate(goal)
            while nav.step().state == "running":
                pass
        wall = time.perf_counter() - t0
        sim = backend.sim.sim_time_s - sim0
        steps = round(sim / backend.sim.config.time_step_s)
        cam = backend.robot.world_from_camera()
        t0 = time.perf_counter()
        for _ in range(repeats):
            render(backend.sim.client, cam, backend.camera)
        render_ms = (time.perf_counter() - t0) / repeats * 1e3
        per_op = {op: 0.0 for op in OPERATORS}
        scene_ms, rec_ms = [], []
        for look in LOOKS:
            scene = backend.observe(look)
            t0 = time.perf_counter()
            for region in range(9):
                for op in OPERATORS:
                    t1 = time.perf_counter()
                    scene.apply(op, region, target.cls, target.name)
                    per_op[op] += time.perf_counter() - t1
            scene_ms.append((time.perf_counter() - t0) * 1e3)
            t0 = time.perf_counter()
            scene.seen_objects()
            rec_ms.append((time.perf_counter() - t0) * 1e3)
    n = len(LOOKS) * 9
    return {
        "steps_per_s": round(steps / wall),
        "render_ms": round(render_ms, 2),
        "image_px": [backend.camera.width_px, backend.camera.height_px],
        "ops_ms_per_scene": round(float(np.mean(scene_ms)), 2),
        "recognise_ms_per_scene": round(float(np.mean(rec_ms)), 2),
        "drive_sim_to_wall": round(sim / wall, 1),
        "ops_ms": {op: round(t / n * 1e3, 3) for op, t in per_op.items()},
        "sim_s": round(sim, 1),
        "wall_s": round(wall, 2),
    }


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--json", action="store_true", help="print one JSON document")
    ap.add_argument("--repeats", type=int, default=20, help="renders to time")
    args = ap.parse_args()
    result = measure(args.repeats)
    if args.json:
        print(json.dumps(result, indent=2))
    else:
        for k, v in result.items():
            print(f"{k}: {v}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
