"""The robot's camera: renders RGB, depth and segmentation, and projects map points to pixels.

Frames: ``world_from_camera`` is the pose of ``camera_link`` (REP 103: x forward, z up); the
optical frame (z forward, x right, y down) is only implicit in the pinhole projection. Images
come from ``getCameraImage`` with the TinyRenderer, which works in ``DIRECT`` mode.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt
import pybullet as p
from pybullet_utils.bullet_client import BulletClient

_BODY_BITS = (1 << 24) - 1


@dataclass(frozen=True)
class CameraConfig:
    """Pinhole camera settings; ``range_m`` bounds what the sensing model calls "in view"."""

    width_px: int = 480
    height_px: int = 360
    horizontal_fov_deg: float = 60.0
    near_m: float = 0.05
    far_m: float = 12.0
    range_m: float = 4.0

    @property
    def vertical_fov_deg(self) -> float:
        half = math.radians(self.horizontal_fov_deg) / 2
        return math.degrees(2 * math.atan(math.tan(half) * self.height_px / self.width_px))

    @property
    def focal_px(self) -> float:
        return (self.width_px / 2) / math.tan(math.radians(self.horizontal_fov_deg) / 2)


@dataclass(frozen=True)
class Transform:
    """A rigid transform ``target_from_source``: ``p_target = rotation @ p_source + position``."""

    position: npt.NDArray[np.float64]  # (3,)
    rotation: npt.NDArray[np.float64]  # (3, 3)

    @classmethod
    def from_pybullet(cls, position: tuple[float, ...], quaternion: tuple[float, ...]) -> Transform:
        rot = np.array(p.getMatrixFromQuaternion(quaternion), dtype=np.float64).reshape(3, 3)
        return cls(np.asarray(position, dtype=np.float64), rot)

    def inverse(self) -> Transform:
        rt = self.rotation.T
        return Transform(-rt @ self.position, rt)

    def apply(self, points: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]:
        """Map ``(n, 3)`` points from the source frame to the target frame."""
        return np.asarray(points) @ self.rotation.T + self.position


@dataclass(frozen=True)
class CameraImage:
    """One render. ``rgb`` (h, w, 3) uint8; ``depth_m`` (h, w) metric depth along the optical
    axis; ``body`` / ``link`` (h, w) int32 segmentation (-1 background, link -1 the base)."""

    rgb: npt.NDArray[np.uint8]
    depth_m: npt.NDArray[np.float32]
    body: npt.NDArray[np.int32]
    link: npt.NDArray[np.int32]
    world_from_camera: Transform
    config: CameraConfig


def view_matrix(world_from_camera: Transform) -> list[float]:
    eye = world_from_camera.position
    forward, up = world_from_camera.rotation[:, 0], world_from_camera.rotation[:, 2]
    return list(p.computeViewMatrix(eye.tolist(), (eye + forward).tolist(), up.tolist()))


def projection_matrix(config: CameraConfig) -> list[float]:
    return list(
        p.computeProjectionMatrixFOV(
            config.vertical_fov_deg,
            config.width_px / config.height_px,
            config.near_m,
            config.far_m,
        )
    )


def decode_segmentation(
    seg: npt.NDArray[np.int32],
) -> tuple[npt.NDArray[np.int32], npt.NDArray[np.int32]]:
    """Split PyBullet's ``body + ((link + 1) << 24)`` segmentation into body and link arrays."""
    seg = np.asarray(seg, dtype=np.int32)
    background = seg < 0
    body = np.where(background, -1, seg & _BODY_BITS).astype(np.int32)
    link = np.where(background, -1, (seg >> 24) - 1).astype(np.int32)
    return body, link


def render(client: BulletClient, world_from_camera: Transform, config: CameraConfig) -> CameraImage:
    """Render RGB, depth and segmentation from ``world_from_camera`` (TinyRenderer)."""
    w, h, rgba, zbuf, seg = client.getCameraImage(
        config.width_px,
        config.height_px,
        viewMatrix=view_matrix(world_from_camera),
        projectionMatrix=projection_matrix(config),
        renderer=p.ER_TINY_RENDERER,
        flags=p.ER_SEGMENTATION_MASK_OBJECT_AND_LINKINDEX,
        lightDirection=[0.4, 0.3, 1.0],
        shadow=0,
    )
    rgb = np.asarray(rgba, dtype=np.uint8).reshape(h, w, 4)[:, :, :3].copy()
    z = np.asarray(zbuf, dtype=np.float32).reshape(h, w)
    n, f = config.near_m, config.far_m
    depth = (f * n / (f - (f - n) * z)).astype(np.float32)
    body, link = decode_segmentation(np.asarray(seg, dtype=np.int32).reshape(h, w))
    return CameraImage(rgb, depth, body, link, world_from_camera, config)


def project_points(
    points_world: npt.NDArray[np.float64], world_from_camera: Transform, config: CameraConfig
) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:
    """Pixel ``(u, v)`` (column, row) and depth along the optical axis of ``(n, 3)`` points.

    Points behind the camera get depth <= 0 and meaningless pixels; callers mask them.
    """
    pts_cam = world_from_camera.inverse().apply(np.atleast_2d(points_world))
    depth = pts_cam[:, 0]  # camera_link x is the optical axis
    safe = np.where(depth > 1e-6, depth, 1e-6)
    f = config.focal_px
    u = config.width_px / 2 - f * pts_cam[:, 1] / safe
    v = config.height_px / 2 - f * pts_cam[:, 2] / safe
    return np.stack([u, v], axis=1), depth
