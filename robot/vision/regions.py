"""Image regions: an image split into a ``(rows, cols)`` grid, indexed row-major."""

from __future__ import annotations

import numpy as np
import numpy.typing as npt


def region_boxes(height_px: int, width_px: int, shape: tuple[int, int]) -> npt.NDArray[np.int64]:
    """``(R, 4)`` boxes ``(row0, row1, col0, col1)`` (half-open) of the regions, row-major."""
    rr = np.linspace(0, height_px, shape[0] + 1).round().astype(np.int64)
    cc = np.linspace(0, width_px, shape[1] + 1).round().astype(np.int64)
    r0, c0 = np.meshgrid(rr[:-1], cc[:-1], indexing="ij")
    r1, c1 = np.meshgrid(rr[1:], cc[1:], indexing="ij")
    return np.stack([r0.ravel(), r1.ravel(), c0.ravel(), c1.ravel()], axis=1)


def padded_box(
    box: npt.NDArray[np.int64], height_px: int, width_px: int, pad_frac: float
) -> tuple[int, int, int, int]:
    """``box`` grown by ``pad_frac`` of its size on every side, clipped to the image."""
    r0, r1, c0, c1 = (int(v) for v in box)
    pr, pc = round((r1 - r0) * pad_frac), round((c1 - c0) * pad_frac)
    return max(0, r0 - pr), min(height_px, r1 + pr), max(0, c0 - pc), min(width_px, c1 + pc)


def region_of_pixels(
    uv: npt.NDArray[np.float64], height_px: int, width_px: int, shape: tuple[int, int]
) -> npt.NDArray[np.int64]:
    """Region index of each ``(u, v)`` pixel (column, row), ``-1`` outside the image."""
    uv = np.atleast_2d(uv)
    inside = (uv[:, 0] >= 0) & (uv[:, 0] < width_px) & (uv[:, 1] >= 0) & (uv[:, 1] < height_px)
    col = np.clip((uv[:, 0] * shape[1] / width_px).astype(np.int64), 0, shape[1] - 1)
    row = np.clip((uv[:, 1] * shape[0] / height_px).astype(np.int64), 0, shape[0] - 1)
    return np.where(inside, row * shape[1] + col, -1)
