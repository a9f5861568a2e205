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
against every model of the class. :func:`pomdp.calibration.fit_resemblance` turns the counts
into the sensing model's ``resemblance`` section.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from typing import Any

import numpy as np

from robot.bullet.camera import CameraConfig
from robot.bullet.studio import INSTANCE_DISTANCES_M, _studio, instance_model, instance_views
from robot.vision.appearance import to_hsv
from robot.vision.instances import InstanceConfig, class_blobs, match_blobs

RESEMBLANCE_THRESHOLD = 0.5  # the operator's "detected" (its score's threshold)


def resemblance_records(
    names_by_class: Mapping[str, Sequence[str]],
    camera: CameraConfig | None = None,
    progress: Callable[[int, int], None] | None = None,
) -> list[dict[str, Any]]:
    """One record per ordered pair of distinct names of a class: ``target``, ``other``,
    ``cls``, and per reference distance the views of ``other`` and those the target's
    matcher said "detected" on (``distances_m``, ``views``, ``positives``)."""
    cam = camera or CameraConfig()
    cfg = InstanceConfig()
    total = sum(len(v) for v in names_by_class.values())
    done = 0
    out: list[dict[str, Any]] = []
    for cls, names in sorted(names_by_class.items()):
        names = sorted(set(names))
        models = {n: instance_model(n, cls, cam) for n in names}
        hist = next(iter(models.values())).hist if models else None
        for other in names:
            views = instance_views(_studio(cam), other, cls)
            per_view = len(views) // len(INSTANCE_DISTANCES_M)
            hits: dict[str, list[int]] = {t: [0] * len(INSTANCE_DISTANCES_M) for t in names}
            for i, view in enumerate(views):
                hsv = to_hsv(view.rgb)
                grey = np.ascontiguousarray(hsv[..., 2])
                assert hist is not None
                blobs = class_blobs(hsv, view.depth_m, hist, cfg)
                for t in names:
                    if t != other:
                        score = match_blobs(grey, blobs, models[t], cfg)
                        hits[t][i // per_view] += score >= RESEMBLANCE_THRESHOLD
            for t in names:
                if t != other:
                    out.append({
                        "target": t,
                        "other": other,
                        "cls": cls,
                        "distances_m": list(INSTANCE_DISTANCES_M),
                        "views": [per_view] * len(INSTANCE_DISTANCES_M),
                        "positives": hits[t],
                    })  # fmt: skip
            done += 1
            if progress is not None:
                progress(done, total)
    out.sort(key=lambda r: (r["cls"], r["target"], r["other"]))
    return out


__all__ = ["RESEMBLANCE_THRESHOLD", "resemblance_records"]
