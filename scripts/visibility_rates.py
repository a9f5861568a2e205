"""How much of the target the camera saw decides what the operators say: calibration's views.

Calibration's records hold, for every view with the target in it, the target's rendered pixel
count (``target_px``) beside every operator's answer on the target's region. Within each
distance bin the views are cut at the quartiles of ``target_px`` (fewer pixels: cut by the
image's edge or hidden behind nearer objects) and each operator's positive rate is given per
quarter, with the share of those regions that also hold siblings of the target.

    python scripts/visibility_rates.py \
        benchmarks/results/calibration/sensing_default.records.jsonl.gz

Prints JSON. The sensing model's rates are by region state, distance and bearing only, so
they average over how much of the target is in view; the grid backend samples each view from
that average afresh, while in PyBullet a target hidden from one viewpoint stays hidden from it
(docs/EXPERIMENTS.md, "The grid against PyBullet").
"""

from __future__ import annotations

import argparse
import gzip
import itertools
import json
import sys
from pathlib import Path

from bt.experiments.report import wilson

DISTANCE_BINS_M = ((0.0, 1.5), (1.5, 2.5), (2.5, 99.0))


def target_looks(path: Path) -> list[dict]:
    """One row per calibration view whose target's region is labelled ``target``."""
    rows = []
    with gzip.open(path, "rt", encoding="utf-8") as fh:
        for line in fh:
            d = json.loads(line)
            if "meta" in d or not d.get("target_present") or d.get("target_region", -1) < 0:
                continue
            region = d["regions"][d["target_region"]]
            if region["state"] != "target":
                continue
            rows.append({
                "distance_m": d["target_distance_m"],
                "target_px": d["target_px"],
                "ops": region["ops"],
                "siblings": bool(region["siblings"]),
            })  # fmt: skip
    return rows


def _share(flags: list[bool]) -> dict:
    k, n = sum(flags), len(flags)
    return {"rate": round(k / n, 3), "ci95": [round(x, 3) for x in wilson(k, n)]}


def quarters(rows: list[dict]) -> dict:
    out: dict = {}
    for lo, hi in DISTANCE_BINS_M:
        sub = sorted((r for r in rows if lo <= r["distance_m"] < hi), key=lambda r: r["target_px"])
        if len(sub) < 8:
            continue
        n = len(sub)
        cuts = [0, n // 4, n // 2, 3 * n // 4, n]
        label = f"{lo:g}-{hi:g} m" if hi < 99 else f"{lo:g}+ m"
        out[label] = []
        for a, b in itertools.pairwise(cuts):
            part = sub[a:b]
            out[label].append({
                "target_px": [part[0]["target_px"], part[-1]["target_px"]],
                "views": len(part),
                "with_siblings": round(sum(r["siblings"] for r in part) / len(part), 3),
                **{op: _share([r["ops"][op] for r in part]) for op in part[0]["ops"]},
            })  # fmt: skip
    return out


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("records", type=Path)
    args = ap.parse_args(argv)
    if not args.records.is_file():
        print(f"{args.records}: no such records file", file=sys.stderr)
        return 2
    rows = target_looks(args.records)
    print(json.dumps({"records": str(args.records), "views": len(rows),
                      "by_distance": quarters(rows)}, indent=1))  # fmt: skip
    return 0


if __name__ == "__main__":
    sys.exit(main())
