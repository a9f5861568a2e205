"""Can the grid know how much of the target a view shows? Geometry against calibration's renders.

For every calibration view with the target in its region, rebuild the view's world (the
records' world seeds), stand each object's box where PyBullet stands it (its cell quadrant,
its model's extents, its yaw) and compute the share of the target's silhouette the camera sees
(:func:`robot.occlusion.visible_fraction`: inside the image, not behind a nearer box). Prints
JSON: the operators' positive rates on the target by bin of that share, and how the share
tracks the rendered target pixels (``target_px``, relative to the views of the same distance
bin whose target is fully visible).

    python scripts/visibility_geometry.py \\
        benchmarks/results/calibration/sensing_default.records.jsonl.gz
"""

from __future__ import annotations

import argparse
import gzip
import json
import math
import statistics
import sys
from functools import cache
from pathlib import Path

import numpy as np

from bt.experiments.report import wilson
from robot.occlusion import Box, Camera, object_boxes, visible_fraction

BINS = ((0.0, 0.25), (0.25, 0.5), (0.5, 0.75), (0.75, 0.999), (0.999, 1.01))


@cache
def _extents(cls: str, variant: int) -> tuple[float, float, float]:
    from robot.bullet.models import make_model

    return make_model(cls, variant).box_extents_m


def boxes_of(world) -> dict[str, Box]:
    """Each object's box as PyBullet stands it, from its model's own extents."""
    return object_boxes(world.objects, world.floorplan, _extents)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("records", type=Path)
    args = ap.parse_args(argv)
    if not args.records.is_file():
        print(f"{args.records}: no such records file", file=sys.stderr)
        return 2
    from robot.generator import build_world
    from robot.scenario import load_scenario

    worlds: dict[int, tuple] = {}
    rows = []
    with gzip.open(args.records, "rt", encoding="utf-8") as fh:
        meta = json.loads(fh.readline())["meta"]
        cam_cfg = meta["camera"]
        scen = load_scenario(meta["scenario"])
        for line in fh:
            d = json.loads(line)
            if not d.get("target_present") or d.get("target_region", -1) < 0:
                continue
            region = d["regions"][d["target_region"]]
            if region["state"] != "target":
                continue
            ws = d["world_seed"]
            if ws not in worlds:
                world = build_world(scen, np.random.default_rng(ws), knowledge_fraction=0.0)
                worlds[ws] = (world, boxes_of(world))
            world, boxes = worlds[ws]
            plan = world.floorplan
            vx, vy = plan.cell_center_xy(tuple(d["viewpoint"]))
            lx, ly = plan.cell_center_xy(tuple(d["look_at"]))
            w, h = cam_cfg["width_px"], cam_cfg["height_px"]
            hfov = cam_cfg["horizontal_fov_deg"]
            vfov = math.degrees(2 * math.atan(math.tan(math.radians(hfov / 2)) * h / w))
            cam = Camera(vx, vy, math.atan2(ly - vy, lx - vx), cam_cfg["height_m"],
                         cam_cfg["pitch_deg"], hfov, vfov)  # fmt: skip
            others = [b for n, b in boxes.items() if n != d["target"]]
            frac = visible_fraction(cam, boxes[d["target"]], others)
            rows.append({"fraction": frac, "distance_m": d["target_distance_m"],
                         "px": d["target_px"], "ops": region["ops"]})  # fmt: skip
    by_bin = []
    for lo, hi in BINS:
        part = [r for r in rows if lo <= r["fraction"] < hi]
        if not part:
            continue
        entry: dict = {"fraction": [lo, min(hi, 1.0)], "views": len(part)}
        for op in part[0]["ops"]:
            k = sum(r["ops"][op] for r in part)
            entry[op] = {"rate": round(k / len(part), 3),
                         "ci95": [round(x, 3) for x in wilson(k, len(part))]}  # fmt: skip
        by_bin.append(entry)
    # rendered pixels against the views of the same distance band with the target whole
    rel = []
    for lo, hi in ((0.0, 1.5), (1.5, 2.5), (2.5, 99.0)):
        band = [r for r in rows if lo <= r["distance_m"] < hi]
        whole = [r["px"] for r in band if r["fraction"] >= 0.999]
        if len(whole) < 5:
            continue
        ref = statistics.median(whole)
        rel += [(r["fraction"], r["px"] / ref) for r in band]
    corr = float(np.corrcoef(np.array(rel).T)[0, 1]) if len(rel) > 2 else None
    print(json.dumps({"records": str(args.records), "views": len(rows),
                      "by_visible_fraction": by_bin,
                      "pixels_vs_fraction_correlation": None if corr is None else round(corr, 3)},
                     indent=1))  # fmt: skip
    return 0


if __name__ == "__main__":
    sys.exit(main())
