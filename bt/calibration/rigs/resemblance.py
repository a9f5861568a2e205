"""How much each object looks like another of its class to the instance operator, measured.

The instance-level ``features`` operator tells siblings apart by the code pattern of their
labels (:mod:`robot.bullet.labels`), and two codes drawn from two names can be close: then the
operator, looking for one, says "yes" to the other from most sides, in every view of it, in
every world. That is a property of the pair, not of a view, and the grid backend must know it
to make PyBullet's mistakes (DESIGN 7).

:func:`resemblance_records` measures it in the studio: for every ordered pair (target, other) of
a class's names, the target's instance matcher (:func:`robot.vision.instances.match_blobs`, as
a mission's scene runs it) on each of ``other``'s studio views (:func:`instance_views`: its
own label, :data:`INSTANCE_DISTANCES_M` x ``INSTANCE_YAWS`` yaws), counted per reference
distance where it scores at least 0.5. Each name's views are rendered once and matched
against every model of the class. :func:`bt.calibration.fit.model.fit_resemblance` turns the counts
into the sensing model's ``resemblance`` section.
"""

from __future__ import annotations

import multiprocessing
from collections.abc import Callable, Mapping, Sequence
from typing import Any

import numpy as np

from robot.bullet.camera import CameraConfig
from robot.bullet.studio import INSTANCE_DISTANCES_M, _studio, instance_model, instance_views
from robot.vision.appearance import to_hsv
from robot.vision.instances import InstanceConfig, class_blobs, match_blobs

THRESHOLD = 0.5  # the operator's "detected" (its score's threshold)


def resemblance_records(
    names_by_class: Mapping[str, Sequence[str]],
    camera: CameraConfig | None = None,
    progress: Callable[[int, int], None] | None = None,
    jobs: int = 1,
) -> list[dict[str, Any]]:
    """One record per ordered pair of distinct names of a class: ``target``, ``other``,
    ``cls``, and per reference distance the views of ``other`` and those the target's
    matcher said "detected" on (``distances_m``, ``views``, ``positives``). ``jobs`` worker
    processes share the classes (the records are the same whatever their number)."""
    cam = camera or CameraConfig()
    tasks = [(cls, sorted(set(names)), cam) for cls, names in sorted(names_by_class.items())]
    total = sum(len(names) for _, names, _ in tasks)
    done = 0
    out: list[dict[str, Any]] = []

    def take(records: list[dict[str, Any]], n_names: int) -> None:
        nonlocal done
        out.extend(records)
        done += n_names
        if progress is not None:
            progress(done, total)

    if jobs <= 1:
        for task in tasks:
            take(_class_records(task), len(task[1]))
    else:
        ctx = multiprocessing.get_context("spawn")  # PyBullet clients do not survive a fork
        with ctx.Pool(min(jobs, len(tasks))) as pool:
            for task, records in zip(tasks, pool.imap(_class_records, tasks)):
                take(records, len(task[1]))
    out.sort(key=lambda r: (r["cls"], r["target"], r["other"]))
    return out


def _class_records(task: tuple[str, list[str], CameraConfig]) -> list[dict[str, Any]]:
    """:func:`resemblance_records` of one class: each name's views rendered once, matched
    against every other name's model."""
    cls, names, cam = task
    cfg = InstanceConfig()
    models = {n: instance_model(n, cls, cam) for n in names}
    out: list[dict[str, Any]] = []
    for other in names:
        views = instance_views(_studio(cam), other, cls)
        per_view = len(views) // len(INSTANCE_DISTANCES_M)
        hits = {t: [0] * len(INSTANCE_DISTANCES_M) for t in names if t != other}
        for i, view in enumerate(views):
            hsv = to_hsv(view.rgb)
            grey = np.ascontiguousarray(hsv[..., 2])
            blobs = class_blobs(hsv, view.depth_m, models[other].hist, cfg)
            for t, counts in hits.items():
                counts[i // per_view] += match_blobs(grey, blobs, models[t], cfg) >= THRESHOLD
        for t, counts in hits.items():
            out.append({
                "target": t,
                "other": other,
                "cls": cls,
                "distances_m": list(INSTANCE_DISTANCES_M),
                "views": [per_view] * len(INSTANCE_DISTANCES_M),
                "positives": counts,
            })  # fmt: skip
    return out


__all__ = ["THRESHOLD", "resemblance_records"]
