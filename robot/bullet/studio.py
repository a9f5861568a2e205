"""A photo studio: an empty walled hall, the robot standing still, objects put at known places.

Used to fit the per-class appearance models (renders of each class's models at a reference
distance, turned through several yaws) and the per-instance models (renders of one named object,
wearing its label, at a few reference distances and yaws). Positions are given relative to the
robot: ``distance_m`` from the camera's foot point on the floor and ``bearing_rad`` from the
camera's heading, counter-clockwise.
"""

from __future__ import annotations

import hashlib
import math
import pickle
from functools import cache
from pathlib import Path

from asppomdp.files import write_atomic
from robot.backend import Pose2D
from robot.bullet import labels as labels_module
from robot.bullet.assets import cache_dir, object_urdf_path, variant_of
from robot.bullet.camera import CameraConfig, CameraImage, render
from robot.bullet.models import VARIANTS
from robot.bullet.robot import DiffDriveRobot
from robot.bullet.world import BulletWorld
from robot.floorplan import FloorPlan
from robot.vision import appearance as appearance_module
from robot.vision import instances as instances_module
from robot.vision.appearance import AppearanceModel, View, fit_appearance
from robot.vision.instances import InstanceModel, fit_instance

STUDIO_ROWS = 14
STUDIO_COLS = 13
REFERENCE_DISTANCE_M = 1.5
VIEW_YAWS_PER_VARIANT = 8
INSTANCE_DISTANCES_M = (1.0, 1.6, 2.2)
INSTANCE_YAWS = 12
MODEL_FORMAT = 2  # bump when the appearance features change, to refit cached models


class Studio:
    def __init__(self, camera: CameraConfig | None = None) -> None:
        self.camera = camera or CameraConfig()
        plan = FloorPlan(tuple("." * STUDIO_COLS for _ in range(STUDIO_ROWS)), 1.0, {})
        self.world = BulletWorld(plan)
        x, y = plan.cell_center_xy((STUDIO_ROWS - 2, STUDIO_COLS // 2))
        self.robot = DiffDriveRobot(self.world.client, Pose2D(x, y, math.pi / 2))
        self.world.step(60)
        self.world_from_camera = self.robot.world_from_camera()
        pos = self.world_from_camera.position
        fwd = self.world_from_camera.rotation[:, 0]
        self.foot_xy = pos[:2]
        self.heading = math.atan2(fwd[1], fwd[0])

    def xy_at(self, distance_m: float, bearing_rad: float) -> tuple[float, float]:
        a = self.heading + bearing_rad
        return (
            float(self.foot_xy[0] + distance_m * math.cos(a)),
            float(self.foot_xy[1] + distance_m * math.sin(a)),
        )

    def place(
        self,
        cls: str,
        variant: int,
        distance_m: float,
        bearing_rad: float,
        yaw_rad: float,
        name: str | None = None,
    ) -> int:
        """Put down ``cls`` variant ``variant`` wearing ``name``'s label (default: a studio name
        of the class and variant), through the same loader as a mission's world."""
        x, y = self.xy_at(distance_m, bearing_rad)
        label = f"{cls}-studio-{variant}" if name is None else name
        return self.world.load_object(label, cls, variant, (x, y), yaw_rad)

    def remove(self, body: int) -> None:
        self.world.client.removeBody(body)

    def render(self) -> CameraImage:
        return render(self.world.client, self.world_from_camera, self.camera)

    def close(self) -> None:
        self.world.close()


def class_views(studio: Studio, cls: str) -> list[View]:
    """Renders of every variant of ``cls`` at the reference distance, straight ahead."""
    views = []
    for v in range(VARIANTS):
        for k in range(VIEW_YAWS_PER_VARIANT):
            yaw = 2 * math.pi * (k + v / VARIANTS) / VIEW_YAWS_PER_VARIANT
            # A made-up name per view: the class model sees many labels and learns none.
            body = studio.place(cls, v, REFERENCE_DISTANCE_M, 0.0, yaw, f"{cls}-view-{v}-{k}")
            img = studio.render()
            studio.remove(body)
            views.append(View(img.rgb, img.body == body, img.depth_m))
    return views


def instance_views(studio: Studio, name: str, cls: str) -> list[View]:
    """Renders of object ``name`` (its variant, its label) at each reference distance, turned
    through ``INSTANCE_YAWS`` yaws."""
    variant = variant_of(name)
    views = []
    for d in INSTANCE_DISTANCES_M:
        for k in range(INSTANCE_YAWS):
            yaw = 2 * math.pi * (k + 0.5 * (d == INSTANCE_DISTANCES_M[1])) / INSTANCE_YAWS
            body = studio.place(cls, variant, d, 0.0, yaw, name)
            img = studio.render()
            studio.remove(body)
            views.append(View(img.rgb, img.body == body, img.depth_m))
    return views


@cache
def _studio(camera: CameraConfig) -> Studio:
    return Studio(camera)


def _model_cache_path(cls: str, camera: CameraConfig) -> Path:
    """Cache file for ``cls``: keyed by its model files, the camera and the feature code."""
    h = hashlib.sha256(f"{MODEL_FORMAT}|{camera}|{VIEW_YAWS_PER_VARIANT}".encode())
    for v in range(VARIANTS):
        urdf = object_urdf_path(cls, v)
        for f in sorted(urdf.parent.glob(f"{urdf.stem}*")):
            h.update(f.read_bytes())
    for mod in (appearance_module,):
        h.update(Path(mod.__file__ or "").read_bytes())
    return cache_dir() / "appearance" / f"{cls}-{h.hexdigest()[:16]}.pkl"


@cache
def appearance_model(cls: str, camera: CameraConfig | None = None) -> AppearanceModel:
    """The appearance model of ``cls`` for ``camera``: fitted from studio renders once, then
    kept in memory and in the user cache (a pure function of the models, camera and code)."""
    cam = camera or CameraConfig()
    path = _model_cache_path(cls, cam)
    cached = _read_cached(path, AppearanceModel, cls=cls)
    if isinstance(cached, AppearanceModel):
        return cached
    model = fit_appearance(cls, class_views(_studio(cam), cls))
    write_atomic(path, pickle.dumps(model))
    return model


def _read_cached(path: Path, kind: type, **fields: str) -> object | None:
    if not path.is_file():
        return None
    try:
        model = pickle.loads(path.read_bytes())
    except (pickle.UnpicklingError, EOFError, AttributeError, ImportError):
        return None
    ok = isinstance(model, kind) and all(getattr(model, k) == v for k, v in fields.items())
    return model if ok else None


def _instance_cache_path(name: str, cls: str, camera: CameraConfig) -> Path:
    """Cache file for instance ``name``: keyed by its name, class, model files, camera, views
    and the label and matching code."""
    h = hashlib.sha256(
        f"{MODEL_FORMAT}|{name}|{cls}|{camera}|{INSTANCE_DISTANCES_M}|{INSTANCE_YAWS}".encode()
    )
    h.update(_model_cache_path(cls, camera).name.encode())
    for mod in (instances_module, labels_module):
        h.update(Path(mod.__file__ or "").read_bytes())
    safe = "".join(ch if ch.isalnum() or ch in "_-." else "_" for ch in name)[:40]
    return cache_dir() / "instances" / f"{safe}-{h.hexdigest()[:16]}.pkl"


@cache
def instance_model(name: str, cls: str, camera: CameraConfig | None = None) -> InstanceModel:
    """The instance model of object ``name`` of class ``cls`` (any name, present or made up):
    fitted from its studio renders once, then kept in memory and in the user cache."""
    cam = camera or CameraConfig()
    path = _instance_cache_path(name, cls, cam)
    cached = _read_cached(path, InstanceModel, name=name, cls=cls)
    if isinstance(cached, InstanceModel):
        return cached
    hist = appearance_model(cls, cam).hist
    views = instance_views(_studio(cam), name, cls)
    model = fit_instance(name, cls, hist, views, INSTANCE_DISTANCES_M)
    write_atomic(path, pickle.dumps(model))
    return model


def appearance_models(
    classes: list[str], camera: CameraConfig | None = None
) -> dict[str, AppearanceModel]:
    return {c: appearance_model(c, camera) for c in classes}


__all__ = [
    "Studio",
    "appearance_model",
    "appearance_models",
    "class_views",
    "instance_model",
    "instance_views",
]
