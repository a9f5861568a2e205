"""Office-object models made with trimesh: one look per class, a few varied instances each.

Every class has a saturated *body* colour (its own hue, 36° apart around the wheel) and a dark
grey *trim* (screens, lenses, keys, stands), and a silhouette of its own (an open laptop, a
tower, a monitor on a stand, a flat keyboard, ...). Variant ``v`` of a class scales each part by
a few per cent and shifts the hue by a few degrees, drawn from a generator seeded by
``(class, v)``, so the models are the same on every machine.

Models stay under about 0.33 m tall, tag included, so that from 1.2 to 2.5 m an object's tag is
in the same image region as its body (the camera is 0.485 m high, pitched 15 degrees down).
Footprints stay within ``MAX_FOOTPRINT_M`` square so an object standing in a cell quadrant leaves
the cell-centre lines free for the robot (objects sit 0.25 m off the centre of a 1 m cell).

Every model also carries a *label tag*: a box of body colour, ``TAG_WIDTH_M`` square and
``TAG_HEIGHT_M`` tall, of one size on every class, resting on top of whatever lies under its
footprint (it is centred on the model's). Round its four sides runs the label band (4 mm proud),
one face a side, with texture coordinates that show the whole two-row label on each face, read
left to right from outside, so it is seen from every yaw and its cells are as large in the image
for a keyboard as for a printer. The band is white in the URDF; the instance's own code pattern
is a texture put on it at load time (:mod:`robot.bullet.labels`), so one model file serves every
instance of the variant.

A model is written as one URDF per variant (``<cls>_<v>.urdf``) with one OBJ per colour
(``<cls>_<v>_body.obj``, ``<cls>_<v>_trim.obj``, ``<cls>_<v>_label.obj``, the last with ``vt``
texture coordinates) and a box collision shape. Classes that are not
in :data:`CLASS_STYLES` get a box-and-trim model with a hue drawn from the class name.

Run ``python -m robot.bullet.models [--out DIR]`` to (re)write the committed ``urdf/objects``.
"""

from __future__ import annotations

import argparse
import colorsys
import zlib
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import trimesh

from asppomdp.files import write_atomic
from robot.bullet.paths import packaged_urdf_dir
from robot.world import MODEL_VARIANTS

MAX_FOOTPRINT_M = 0.22
VARIANTS = MODEL_VARIANTS
TRIM_RGBA = (0.18, 0.18, 0.2, 1.0)
LABEL_RGBA = (1.0, 1.0, 1.0, 1.0)  # the texture's colours show unchanged
LABEL_ROWS = 2
LABEL_COLS = 5
LABEL_PROUD_M = 0.004
# One tag size for every class: 2 x 5 cells of 2.8 x 4 cm, about 4 px a cell at 2 m.
TAG_WIDTH_M = 0.14
TAG_HEIGHT_M = 0.08
ROLES = ("body", "trim", "label")

Part = tuple[trimesh.Trimesh, str]  # mesh, "body" or "trim"


def _box(ext: tuple[float, float, float], at: tuple[float, float, float]) -> trimesh.Trimesh:
    m = trimesh.creation.box(extents=ext)
    m.apply_translation(at)
    return m


def _cyl(r: float, h: float, at: tuple[float, float, float], axis: str = "z") -> trimesh.Trimesh:
    m = trimesh.creation.cylinder(radius=r, height=h, sections=20)
    if axis == "x":
        m.apply_transform(trimesh.transformations.rotation_matrix(np.pi / 2, [0, 1, 0]))
    m.apply_translation(at)
    return m


def _laptop(s: np.ndarray) -> list[Part]:
    w, d = 0.22 * s[0], 0.16 * s[1]
    screen = _box((0.012, w, 0.15 * s[2]), (0.0, 0.0, 0.075 * s[2]))
    screen.apply_transform(trimesh.transformations.rotation_matrix(-0.25, [0, 1, 0]))
    screen.apply_translation((-d / 2 + 0.01, 0.0, 0.02))
    face = _box((0.004, w * 0.85, 0.12 * s[2]), (0.009, 0.0, 0.075 * s[2]))
    face.apply_transform(trimesh.transformations.rotation_matrix(-0.25, [0, 1, 0]))
    face.apply_translation((-d / 2 + 0.01, 0.0, 0.02))
    return [(_box((d, w, 0.02), (0, 0, 0.01)), "body"), (screen, "body"), (face, "trim")]


def _desktop(s: np.ndarray) -> list[Part]:
    d, w, h = 0.2 * s[0], 0.1 * s[1], 0.24 * s[2]
    return [
        (_box((d, w, h), (0, 0, h / 2)), "body"),
        (_box((0.01, w * 0.7, h * 0.25), (d / 2, 0, h * 0.75)), "trim"),
        (_box((0.01, w * 0.5, 0.02), (d / 2, 0, h * 0.4)), "trim"),
    ]


def _monitor(s: np.ndarray) -> list[Part]:
    w, h = 0.22 * s[1], 0.15 * s[2]
    return [
        (_box((0.1, 0.12, 0.012), (0, 0, 0.006)), "trim"),
        (_box((0.03, 0.03, 0.06), (-0.02, 0, 0.04)), "trim"),
        (_box((0.025, w, h), (0, 0, 0.06 + h / 2)), "body"),
        (_box((0.004, w * 0.88, h * 0.82), (0.014, 0, 0.06 + h / 2)), "trim"),
    ]


def _keyboard(s: np.ndarray) -> list[Part]:
    d, w = 0.09 * s[0], 0.22 * s[1]
    parts: list[Part] = [(_box((d, w, 0.025), (0, 0, 0.0125)), "body")]
    for i, x in enumerate(np.linspace(-d / 3, d / 3, 3)):
        parts.append((_box((d / 5, w * (0.8 - 0.1 * i), 0.01), (x, 0, 0.03)), "trim"))
    return parts


def _printer(s: np.ndarray) -> list[Part]:
    d, w, h = 0.18 * s[0], 0.22 * s[1], 0.14 * s[2]
    return [
        (_box((d, w, h), (0, 0, h / 2)), "body"),
        (_box((d * 0.5, w * 0.7, 0.012), (d * 0.2, 0, h + 0.006)), "trim"),
        (_box((0.01, w * 0.6, h * 0.2), (d / 2, 0, h * 0.3)), "trim"),
    ]


def _scanner(s: np.ndarray) -> list[Part]:
    d, w, h = 0.16 * s[0], 0.22 * s[1], 0.05 * s[2]
    return [
        (_box((d, w, h), (0, 0, h / 2)), "body"),
        (_box((d * 0.9, w * 0.95, 0.015), (0, 0, h + 0.0075)), "trim"),
    ]


def _projector(s: np.ndarray) -> list[Part]:
    d, w, h = 0.16 * s[0], 0.18 * s[1], 0.08 * s[2]
    return [
        (_box((d, w, h), (-0.02, 0, h / 2 + 0.01)), "body"),
        (_cyl(0.035, 0.04, (d / 2, w * 0.2, h / 2 + 0.01), axis="x"), "trim"),
        (_box((d * 0.8, w * 0.8, 0.01), (-0.02, 0, 0.005)), "trim"),
    ]


def _camera(s: np.ndarray) -> list[Part]:
    z = 0.12 * s[2]
    return [
        (_cyl(0.012, z, (0, 0, z / 2)), "trim"),
        (_cyl(0.07, 0.01, (0, 0, 0.005)), "trim"),
        (_box((0.07, 0.12 * s[1], 0.08), (0, 0, z + 0.04)), "body"),
        (_cyl(0.03, 0.05, (0.06, 0, z + 0.04), axis="x"), "trim"),
    ]


def _phone(s: np.ndarray) -> list[Part]:
    d, w = 0.16 * s[0], 0.18 * s[1]
    base = _box((d, w, 0.06), (0, 0, 0.03))
    return [
        (base, "body"),
        (_box((0.05, w * 0.95, 0.035), (-d / 4, 0, 0.078)), "trim"),
        (_box((d * 0.4, w * 0.4, 0.01), (d / 4, 0, 0.065)), "trim"),
    ]


def _router(s: np.ndarray) -> list[Part]:
    d, w, h = 0.13 * s[0], 0.2 * s[1], 0.04 * s[2]
    parts: list[Part] = [(_box((d, w, h), (0, 0, h / 2)), "body")]
    for y in (-w * 0.45, w * 0.45):  # clear of the label tag
        parts.append((_cyl(0.008, 0.16, (-d / 2 + 0.01, y, h + 0.08)), "trim"))
    return parts


def _generic(s: np.ndarray) -> list[Part]:
    d, w, h = 0.16 * s[0], 0.16 * s[1], 0.16 * s[2]
    return [
        (_box((d, w, h), (0, 0, h / 2)), "body"),
        (_box((0.01, w * 0.6, h * 0.4), (d / 2, 0, h * 0.6)), "trim"),
    ]


@dataclass(frozen=True)
class ClassStyle:
    """How a class looks: the hue of its body colour (degrees) and its part builder."""

    hue_deg: float
    build: Callable[[np.ndarray], list[Part]]


CLASS_STYLES: dict[str, ClassStyle] = {
    "laptop": ClassStyle(0.0, _laptop),
    "desktop": ClassStyle(36.0, _desktop),
    "monitor": ClassStyle(72.0, _monitor),
    "keyboard": ClassStyle(108.0, _keyboard),
    "printer": ClassStyle(144.0, _printer),
    "scanner": ClassStyle(180.0, _scanner),
    "projector": ClassStyle(216.0, _projector),
    "camera": ClassStyle(252.0, _camera),
    "phone": ClassStyle(288.0, _phone),
    "router": ClassStyle(324.0, _router),
}


def style_of(cls: str) -> ClassStyle:
    """The style of ``cls``; an unknown class gets a generic box with a hue from its name."""
    if cls in CLASS_STYLES:
        return CLASS_STYLES[cls]
    return ClassStyle(float(zlib.crc32(cls.encode()) % 360), _generic)


@dataclass(frozen=True)
class ObjectModel:
    """A built model: meshes by colour role, their colours and the collision box."""

    cls: str
    variant: int
    meshes: dict[str, trimesh.Trimesh]
    rgba: dict[str, tuple[float, float, float, float]]
    box_extents_m: tuple[float, float, float]
    box_center_m: tuple[float, float, float]
    mass_kg: float
    label_rows: int = LABEL_ROWS
    label_cols: int = LABEL_COLS


def label_band(lo: np.ndarray, hi: np.ndarray) -> trimesh.Trimesh:
    """A four-sided band round the box ``lo``..``hi`` (``LABEL_PROUD_M`` proud, full height),
    one quad a side, each with UVs spanning the whole label."""
    z0, z1 = float(lo[2]), float(hi[2])
    x0, y0 = lo[0] - LABEL_PROUD_M, lo[1] - LABEL_PROUD_M
    x1, y1 = hi[0] + LABEL_PROUD_M, hi[1] + LABEL_PROUD_M
    corners = [(x1, y0), (x1, y1), (x0, y1), (x0, y0)]  # counter-clockwise from above
    verts, uv, faces = [], [], []
    for k in range(4):
        (ax, ay), (bx, by) = corners[k], corners[(k + 1) % 4]
        verts += [(ax, ay, z0), (bx, by, z0), (bx, by, z1), (ax, ay, z1)]
        uv += [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)]
        b = 4 * k
        faces += [(b, b + 1, b + 2), (b, b + 2, b + 3)]
    mesh = trimesh.Trimesh(np.array(verts), np.array(faces), process=False)
    mesh.visual = trimesh.visual.TextureVisuals(uv=np.array(uv))
    return mesh


def label_tag(parts: list[Part]) -> tuple[trimesh.Trimesh, trimesh.Trimesh]:
    """The tag's body-colour box and its label band, centred on the origin's vertical and
    resting on the highest part whose footprint it overlaps (so nothing hides its band)."""
    half = TAG_WIDTH_M / 2 + LABEL_PROUD_M
    under = [
        m.bounds[1][2]
        for m, _ in parts
        if (m.bounds[:, :2].min(axis=0) < half).all()
        and (m.bounds[:, :2].max(axis=0) > -half).all()
    ]
    z0 = float(max(under, default=0.0))
    core = _box((TAG_WIDTH_M, TAG_WIDTH_M, TAG_HEIGHT_M), (0.0, 0.0, z0 + TAG_HEIGHT_M / 2))
    return core, label_band(*core.bounds)


def _merged(meshes: list[trimesh.Trimesh]) -> trimesh.Trimesh:
    """``meshes`` as one mesh (trimesh types a concatenation as any geometry, paths included)."""
    mesh = trimesh.util.concatenate(meshes)
    assert isinstance(mesh, trimesh.Trimesh)
    return mesh


def make_model(cls: str, variant: int) -> ObjectModel:
    """Build variant ``variant`` of class ``cls`` (deterministic in both)."""
    style = style_of(cls)
    rng = np.random.default_rng([zlib.crc32(cls.encode()), variant])
    scale = 1.0 + (rng.uniform(-0.08, 0.08, size=3) if variant else np.zeros(3))
    hue = (style.hue_deg + (rng.uniform(-4.0, 4.0) if variant else 0.0)) % 360.0
    parts = style.build(scale)
    lo, hi = trimesh.util.concatenate([m for m, _ in parts]).bounds
    # Centre the footprint on the origin, feet on z = 0, and keep it inside the bound; the tag
    # is added after, at its one size.
    shift = np.array([-(lo[0] + hi[0]) / 2, -(lo[1] + hi[1]) / 2, -lo[2]])
    fit = min(1.0, MAX_FOOTPRINT_M / max(hi[0] - lo[0], hi[1] - lo[1]))
    xf = trimesh.transformations.scale_matrix(fit) @ trimesh.transformations.translation_matrix(
        shift
    )
    for m, _ in parts:
        m.apply_transform(xf)
    core, label = label_tag(parts)
    parts.append((core, "body"))
    meshes = {
        role: _merged([m for m, r in parts if r == role])
        for role in ("body", "trim")
        if any(r == role for _, r in parts)
    }
    meshes["label"] = label
    lo, hi = trimesh.util.concatenate(list(meshes.values())).bounds
    r, g, b = colorsys.hsv_to_rgb(hue / 360.0, 0.85, 0.9)
    ex, ey, ez = (float(v) for v in hi - lo)
    cx, cy, cz = (float(v) for v in (lo + hi) / 2)
    ext = (ex, ey, ez)
    return ObjectModel(
        cls=cls,
        variant=variant,
        meshes=meshes,
        rgba={"body": (r, g, b, 1.0), "trim": TRIM_RGBA, "label": LABEL_RGBA},
        box_extents_m=ext,
        box_center_m=(cx, cy, cz),
        mass_kg=round(float(600.0 * np.prod(ext) + 0.3), 3),
    )


def label_shape_index(model: ObjectModel) -> int:
    """Index of the label among the link's visual shapes (URDF visual order)."""
    return list(model.meshes).index("label")


def _label_obj_text(mesh: trimesh.Trimesh) -> str:
    """OBJ text of the label band with one ``vt`` and ``vn`` per vertex (pybullet reads them)."""
    assert isinstance(mesh.visual, trimesh.visual.TextureVisuals)  # the band has UVs (label_band)
    uv = mesh.visual.uv
    normals = mesh.vertex_normals
    lines = ["# label band: written by robot.bullet.models"]
    lines += [f"v {x:.5f} {y:.5f} {z:.5f}" for x, y, z in mesh.vertices]
    lines += [f"vt {u:.5f} {v:.5f}" for u, v in uv]
    lines += [f"vn {x:.5f} {y:.5f} {z:.5f}" for x, y, z in normals]
    lines += ["f " + " ".join(f"{i + 1}/{i + 1}/{i + 1}" for i in f) for f in mesh.faces]
    return "\n".join(lines) + "\n"


def _urdf_text(model: ObjectModel, stem: str) -> str:
    ex, ey, ez = model.box_extents_m
    cx, cy, cz = model.box_center_m
    m = model.mass_kg
    ixx, iyy, izz = (m / 12 * (ey**2 + ez**2), m / 12 * (ex**2 + ez**2), m / 12 * (ex**2 + ey**2))
    rgba = {role: " ".join(f"{c:.4f}" for c in model.rgba[role]) for role in model.meshes}
    visuals = "".join(
        f"""
    <visual>
      <geometry><mesh filename="{stem}_{role}.obj"/></geometry>
      <material name="{stem}_{role}"><color rgba="{rgba[role]}"/></material>
    </visual>"""
        for role in model.meshes
    )
    return f"""<?xml version="1.0"?>
<!-- {model.cls} variant {model.variant}: written by robot.bullet.models; do not edit. -->
<robot name="{stem}">
  <link name="base_link">
    <inertial>
      <origin xyz="{cx:.4f} {cy:.4f} {cz:.4f}"/>
      <mass value="{m}"/>
      <inertia ixx="{ixx:.6f}" ixy="0" ixz="0" iyy="{iyy:.6f}" iyz="0" izz="{izz:.6f}"/>
    </inertial>{visuals}
    <collision>
      <origin xyz="{cx:.4f} {cy:.4f} {cz:.4f}"/>
      <geometry><box size="{ex:.4f} {ey:.4f} {ez:.4f}"/></geometry>
    </collision>
  </link>
</robot>
"""


def write_model(model: ObjectModel, out_dir: Path) -> Path:
    """Write ``model`` as URDF + OBJ files into ``out_dir``; return the URDF path."""
    out_dir.mkdir(parents=True, exist_ok=True)
    stem = f"{model.cls}_{model.variant}"
    for role, mesh in model.meshes.items():
        if role == "label":
            text = _label_obj_text(mesh)
        else:
            text = trimesh.exchange.obj.export_obj(
                mesh, include_normals=True, include_color=False, include_texture=False, digits=5
            )
        write_atomic(out_dir / f"{stem}_{role}.obj", text)
    # the URDF last: once it is there, the meshes it names are whole
    return write_atomic(out_dir / f"{stem}.urdf", _urdf_text(model, stem))


def write_models(out_dir: Path, classes: list[str] | None = None) -> list[Path]:
    """Write every variant of ``classes`` (default: the styled classes) into ``out_dir``."""
    names = list(CLASS_STYLES) if classes is None else classes
    return [write_model(make_model(c, v), out_dir) for c in names for v in range(VARIANTS)]


def main() -> int:
    ap = argparse.ArgumentParser(description="write the office-object URDF and OBJ models")
    ap.add_argument("--out", type=Path, default=packaged_urdf_dir() / "objects")
    args = ap.parse_args()
    paths = write_models(args.out)
    print(f"wrote {len(paths)} models to {args.out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
