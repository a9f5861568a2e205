"""Instance labels: a black/white code pattern per object, drawn from its name.

An object's label is a ``rows x cols`` grid of black cells and cells of the model's own body
colour, drawn from a generator seeded by ``crc32(name)``. Black and body colour rather than
black and white: the colour operator's hue back-projection sees only the class's hue, and the
shape operator's silhouette (saturated or dark pixels) has no holes where white cells would
read as floor. Drawn from the name: any name, bundled or user class, present or made-up, has
one, and it is the same on every machine. Every row holds both colours. The grid is written as a
PNG (``LABEL_CELL_PX`` texels a cell) into the user cache, ``<cache>/labels``, and put on the
band round the model's label tag (:func:`robot.bullet.models.label_tag`, one size on every
class) with ``changeVisualShape``; TinyRenderer shows it in ``DIRECT`` mode.
"""

from __future__ import annotations

import re
import zlib
from functools import cache
from pathlib import Path

import cv2
import numpy as np
import numpy.typing as npt
from pybullet_utils.bullet_client import BulletClient

from asppomdp.files import write_atomic
from robot.bullet.assets import cache_dir
from robot.bullet.models import ObjectModel, label_shape_index, make_model

LABEL_CELL_PX = 8
LABEL_FORMAT = 1  # bump when the pattern rule changes


def label_code(name: str, rows: int, cols: int) -> npt.NDArray[np.uint8]:
    """The ``(rows, cols)`` 0/1 code of ``name`` (1 is body colour); every row has both colours."""
    rng = np.random.default_rng(zlib.crc32(name.encode()))
    code = rng.integers(0, 2, size=(rows, cols), dtype=np.uint8)
    for r in range(rows):
        if code[r].min() == code[r].max():
            code[r, int(rng.integers(cols))] ^= 1
    return code


def label_image(
    name: str, rows: int, cols: int, rgb: tuple[float, float, float]
) -> npt.NDArray[np.uint8]:
    """The RGB label texture of ``name``: ``LABEL_CELL_PX`` texels a cell, black or ``rgb``."""
    code = label_code(name, rows, cols)
    cells = np.kron(code, np.ones((LABEL_CELL_PX, LABEL_CELL_PX), np.uint8))
    colour = np.round(np.asarray(rgb, dtype=np.float64) * 255).astype(np.uint8)
    return (cells[..., None] * colour[None, None, :]).astype(np.uint8)


def label_texture_path(name: str, model: ObjectModel) -> Path:
    """The cached PNG of ``name``'s label on ``model``, written on first use."""
    rows, cols = model.label_rows, model.label_cols
    rgb = model.rgba["body"][:3]
    safe = re.sub(r"[^A-Za-z0-9_.-]", "_", name)[:40]
    key = zlib.crc32(f"{LABEL_FORMAT}|{name}|{rows}|{cols}|{rgb}".encode())
    path = cache_dir() / "labels" / f"{safe}-{key:08x}.png"
    if not path.is_file():
        img = label_image(name, rows, cols, rgb)
        ok, png = cv2.imencode(".png", cv2.cvtColor(img, cv2.COLOR_RGB2BGR))
        if not ok:  # pragma: no cover - OpenCV encodes any uint8 image as PNG
            raise RuntimeError(f"OpenCV could not encode the label of {name!r}")
        write_atomic(path, png.tobytes())
    return path


@cache
def model_of(cls: str, variant: int) -> ObjectModel:
    return make_model(cls, variant)


class LabelTextures:
    """The label textures loaded into one client, by path (a texture is loaded once)."""

    def __init__(self, client: BulletClient) -> None:
        self.client = client
        self._ids: dict[Path, int] = {}

    def apply(self, body: int, name: str, cls: str, variant: int) -> None:
        """Put ``name``'s label on ``body``, a loaded model of ``cls`` variant ``variant``."""
        model = model_of(cls, variant)
        path = label_texture_path(name, model)
        if path not in self._ids:
            self._ids[path] = int(self.client.loadTexture(str(path)))
        self.client.changeVisualShape(
            body, -1, shapeIndex=label_shape_index(model), textureUniqueId=self._ids[path]
        )
