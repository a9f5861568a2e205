"""One camera view as the SP-POMDP sees it: regions, cell projection, operators, seen objects.

``region_of_cells`` projects cell centres, raised to ``object_height_m``, through the camera;
a cell counts as seen when it projects inside the image, lies within ``range_m`` and the
rendered depth at its pixel is not much nearer than the cell (a wall in between hides it).
``seen_objects`` reads the segmentation mask: each non-target object with at least
``min_seen_px`` pixels, with confidence ``min(1, px / full_px) * exp(-max(0, d - 2) / 2)`` for
its median depth ``d`` in metres.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, field

import numpy as np
import numpy.typing as npt

from robot.backend import OperatorResult, SeenObject
from robot.bullet.camera import CameraImage, project_points
from robot.floorplan import FloorPlan
from robot.vision.appearance import AppearanceModel
from robot.vision.operators import OperatorConfig, RegionView, apply_operator
from robot.vision.regions import padded_box, region_boxes, region_of_pixels
from robot.world import PlacedObject


@dataclass(frozen=True)
class SceneConfig:
    regions_shape: tuple[int, int] = (3, 3)
    object_height_m: float = 0.1
    region_pad_frac: float = 0.2
    occlusion_slack_cells: float = 0.75
    min_seen_px: int = 20
    full_px: int = 150


@dataclass
class BulletScene:
    image: CameraImage
    floorplan: FloorPlan
    objects_by_body: Mapping[int, PlacedObject]
    hidden_names: frozenset[str]
    models: Callable[[str], AppearanceModel]
    config: SceneConfig = field(default_factory=SceneConfig)
    operator_config: OperatorConfig = field(default_factory=OperatorConfig)

    def __post_init__(self) -> None:
        h, w = self.image.rgb.shape[:2]
        self._boxes = region_boxes(h, w, self.config.regions_shape)
        self._views: dict[int, RegionView] = {}

    @property
    def regions_shape(self) -> tuple[int, int]:
        return self.config.regions_shape

    def region_box(self, region: int) -> tuple[int, int, int, int]:
        """The padded pixel box ``(row0, row1, col0, col1)`` operators see for ``region``."""
        h, w = self.image.rgb.shape[:2]
        return padded_box(self._boxes[region], h, w, self.config.region_pad_frac)

    def region_of_cells(self, cells: npt.NDArray[np.int64]) -> npt.NDArray[np.int64]:
        """Region index (row-major) of each ``(row, col)`` cell in the image, or -1 if unseen."""
        cells = np.atleast_2d(np.asarray(cells, dtype=np.int64))
        if cells.size == 0:
            return np.zeros(0, dtype=np.int64)
        s = self.floorplan.cell_size_m
        rows = self.floorplan.shape[0]
        pts = np.stack(
            [
                (cells[:, 1] + 0.5) * s,
                (rows - cells[:, 0] - 0.5) * s,
                np.full(len(cells), self.config.object_height_m),
            ],
            axis=1,
        )
        cam = self.image.config
        uv, depth = project_points(pts, self.image.world_from_camera, cam)
        h, w = self.image.rgb.shape[:2]
        region = region_of_pixels(uv, h, w, self.config.regions_shape)
        eye = self.image.world_from_camera.position
        in_range = np.linalg.norm(pts[:, :2] - eye[:2], axis=1) <= cam.range_m
        ok = (region >= 0) & (depth > cam.near_m) & in_range
        ui = np.clip(np.nan_to_num(uv[:, 0]).astype(np.int64), 0, w - 1)
        vi = np.clip(np.nan_to_num(uv[:, 1]).astype(np.int64), 0, h - 1)
        rendered = self.image.depth_m[vi, ui]
        visible = rendered >= depth - self.config.occlusion_slack_cells * s
        return np.where(ok & visible, region, -1)

    def _view(self, region: int) -> RegionView:
        if region not in self._views:
            r0, r1, c0, c1 = self.region_box(region)
            self._views[region] = RegionView.of(
                self.image.rgb[r0:r1, c0:c1], self.image.depth_m[r0:r1, c0:c1]
            )
        return self._views[region]

    def apply(
        self, operator: str, region: int, target_class: str, target_name: str | None = None
    ) -> OperatorResult:
        """Run ``operator`` for ``target_class`` on image region ``region`` (the operators are
        class-level here, so ``target_name`` is accepted and not yet used)."""
        n = self._boxes.shape[0]
        if not 0 <= region < n:
            raise ValueError(f"region {region} outside 0..{n - 1}")
        return apply_operator(
            operator, self._view(region), self.models(target_class), self.operator_config
        )

    def seen_objects(self) -> list[SeenObject]:
        """Non-target objects in view (from the segmentation mask), by name."""
        body = self.image.body
        fg = body >= 0
        ids = body[fg]
        if ids.size == 0:
            return []
        counts = np.bincount(ids)
        out = []
        for b in np.flatnonzero(counts >= self.config.min_seen_px):
            obj = self.objects_by_body.get(int(b))
            if obj is None or obj.name in self.hidden_names:
                continue
            d = float(np.median(self.image.depth_m[body == b]))
            conf = min(1.0, counts[b] / self.config.full_px) * np.exp(-max(0.0, d - 2.0) / 2.0)
            out.append(SeenObject(obj.name, obj.cls, obj.cell, float(conf)))
        return sorted(out, key=lambda o: o.name)
