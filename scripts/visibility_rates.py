"""How much of the target the camera saw decides what the operators say: calibration's views.

Calibration's records hold, for every view with the target in it, the target's rendered pixel
count (``target_px``) beside every operator's answer on the target's region. Two cuts of those
views, each with every operator's positive rate (and its Wilson 95% interval):

* ``by_pixels``: within each distance band, the quartiles of ``target_px`` (fewer pixels: cut
  by the image's edge or hidden behind nearer objects);
* ``by_share``: the share of the target's silhouette a camera there sees from where the objects
  stand (:func:`bt.calibration.pipeline.add_visibility`, the computation the sensing model's
  visibility
  is fitted on; the worlds are rebuilt from the records' seeds), in the model's bins, with the
  correlation of that share with the rendered pixels (relative to the whole targets' median in
  each band).

    python scripts/visibility_rates.py \\
        benchmarks/results/calibration/sensing_default.records.jsonl.gz \\
        --out benchmarks/results/visibility-rates-calibration.json

Writes the JSON to ``--out`` and prints the share's table. Rates by region state, distance
and bearing alone average over how much of the target is in view; the grid samples the share's
effect (docs/EXPERIMENTS.md, "The target's visibility").
"""

from __future__ import annotations

import argparse
import itertools
import json
import statistics
import sys
from pathlib import Path

import numpy as np

from bt.experiments.report import wilson

BANDS_M = ((0.0, 1.5), (1.5, 2.5), (2.5, 99.0))


def target_looks(records: list[dict]) -> list[dict]:
    """One row per view whose target's region is labelled ``target``."""
    rows = []
    for d in records:
        t = int(d.get("target_region", -1))
        if not d.get("target_present") or t < 0 or d["regions"][t]["state"] != "target":
            continue
        rows.append({
            "distance_m": d["target_distance_m"],
            "target_px": d["target_px"],
            "share": d.get("target_visible_fraction"),
            "ops": d["regions"][t]["ops"],
            "siblings": bool(d["regions"][t]["siblings"]),
        })  # fmt: skip
    return rows


def _rates(part: list[dict]) -> dict:
    out = {}
    for op in part[0]["ops"]:
        k = sum(r["ops"][op] for r in part)
        out[op] = {"rate": round(k / len(part), 3),
                   "ci95": [round(x, 3) for x in wilson(k, len(part))]}  # fmt: skip
    return out


def _band(lo: float, hi: float) -> str:
    return f"{lo:g}-{hi:g} m" if hi < 99 else f"{lo:g}+ m"


def by_pixels(rows: list[dict]) -> dict:
    out: dict = {}
    for lo, hi in BANDS_M:
        sub = sorted((r for r in rows if lo <= r["distance_m"] < hi), key=lambda r: r["target_px"])
        if len(sub) < 8:
            continue
        n = len(sub)
        cuts = [0, n // 4, n // 2, 3 * n // 4, n]
        out[_band(lo, hi)] = [
            {"target_px": [p[0]["target_px"], p[-1]["target_px"]], "views": len(p),
             "with_siblings": round(sum(r["siblings"] for r in p) / len(p), 3), **_rates(p)}
            for p in (sub[a:b] for a, b in itertools.pairwise(cuts))
        ]  # fmt: skip
    return out


def by_share(rows: list[dict], edges: tuple[float, ...]) -> dict:
    from pomdp.sensing import bin_at

    rows = [r for r in rows if r["share"] is not None]
    parts: list[list[dict]] = [[] for _ in range(len(edges) - 1)]
    for r in rows:
        parts[bin_at(edges, r["share"])].append(r)
    bins = [
        {"share": [lo, hi], "views": len(part), **_rates(part)}
        for (lo, hi), part in zip(itertools.pairwise(edges), parts)
        if part
    ]
    rel = []
    for lo, hi in BANDS_M:
        band = [r for r in rows if lo <= r["distance_m"] < hi]
        whole = [r["target_px"] for r in band if r["share"] >= 0.999]
        if len(whole) >= 5:
            ref = statistics.median(whole)
            rel += [(r["share"], r["target_px"] / ref) for r in band]
    corr = float(np.corrcoef(np.array(rel).T)[0, 1]) if len(rel) > 2 else None
    return {"bins": bins, "pixels_correlation": None if corr is None else round(corr, 3)}


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("records", type=Path)
    ap.add_argument("--out", type=Path, required=True, help="the JSON document")
    args = ap.parse_args(argv)
    from asppomdp.errors import AspPomdpError
    from bt.calibration.fit.model import VISIBLE_FRACTION_EDGES
    from bt.calibration.pipeline import add_visibility, read_records

    try:
        records, meta = read_records(args.records)
    except AspPomdpError as exc:
        print(exc, file=sys.stderr)
        return 2
    add_visibility(records, meta)
    rows = target_looks(records)
    share = by_share(rows, VISIBLE_FRACTION_EDGES)
    doc = {"records": str(args.records), "views": len(rows), "by_pixels": by_pixels(rows),
           "by_share": share}  # fmt: skip
    args.out.write_text(json.dumps(doc, indent=1) + "\n", encoding="utf-8")
    print(f"{len(rows)} views of the target; operators' rates by the share of it seen:")
    for b in share["bins"]:
        rates = ", ".join(f"{op} {b[op]['rate']:.3f}" for op in b if op not in ("share", "views"))
        print(f"  {b['share'][0]:g}-{b['share'][1]:g}: {b['views']} views, {rates}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
