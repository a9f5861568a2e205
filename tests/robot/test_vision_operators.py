"""The OpenCV operators on studio renders: each finds its class at 1.5 m, nothing when empty."""

from __future__ import annotations

import math

import numpy as np
import pytest

from robot.bullet.models import CLASS_STYLES
from robot.bullet.studio import appearance_model, instance_model
from robot.vision.operators import OPERATOR_LEVELS, OPERATORS, RegionView, apply_operator
from robot.vision.regions import padded_box, region_boxes, region_of_pixels

CLASSES = list(CLASS_STYLES)


def region_view(img, region: int) -> RegionView:
    h, w = img.rgb.shape[:2]
    r0, r1, c0, c1 = padded_box(region_boxes(h, w, (3, 3))[region], h, w, 0.2)
    return RegionView.of(img.rgb[r0:r1, c0:c1], img.depth_m[r0:r1, c0:c1])


def test_region_boxes_tile_the_image():
    """The 3x3 regions cover every pixel exactly once, and pixels map back to their region."""
    boxes = region_boxes(240, 320, (3, 3))
    cover = np.zeros((240, 320), int)
    for r0, r1, c0, c1 in boxes:
        cover[r0:r1, c0:c1] += 1
    assert (cover == 1).all()
    uv = np.array([[0.0, 0.0], [319.0, 239.0], [160.0, 120.0], [-1.0, 5.0]])
    assert region_of_pixels(uv, 240, 320, (3, 3)).tolist() == [0, 8, 4, -1]


@pytest.mark.parametrize("cls", CLASSES)
def test_each_operator_detects_its_class_at_1_5_m(studio, cls):
    """In clear view at 1.5 m (a yaw not among the model's views), every operator fires: the
    class-level ones for the class, the instance-level one for the placed object's name."""
    name = f"{cls}-studio-2"
    body = studio.place(cls, 2, 1.5, 0.05, studio.heading + 2.1)
    img = studio.render()
    studio.remove(body)
    ys, xs = np.nonzero(img.body == body)
    h, w = img.rgb.shape[:2]
    region = int(region_of_pixels(np.array([[xs.mean(), ys.mean()]]), h, w, (3, 3))[0])
    view = region_view(img, region)
    model = appearance_model(cls)
    for op in OPERATORS:
        instance = instance_model(name, cls) if OPERATOR_LEVELS[op] == "instance" else None
        result = apply_operator(op, view, model, None, instance)
        assert result.detected, (op, result)
        assert 0.5 <= result.score <= 1.0


def test_operators_report_nothing_in_an_empty_scene(studio):
    """No operator fires for any class on any region of an empty hall."""
    img = studio.render()
    for region in range(9):
        view = region_view(img, region)
        for cls in CLASSES:
            for op in OPERATORS:
                assert not apply_operator(op, view, appearance_model(cls)).detected


def test_colour_operator_rejects_other_classes(studio):
    """The colour operator for the laptop stays silent on a printer in clear view."""
    body = studio.place("printer", 0, 1.5, 0.0, math.pi)
    img = studio.render()
    studio.remove(body)
    result = apply_operator("colour", region_view(img, 4), appearance_model("laptop"))
    assert not result.detected
    assert apply_operator("colour", region_view(img, 4), appearance_model("printer")).detected


def test_unknown_operator_is_an_error():
    """Asking for an operator that does not exist raises ValueError naming it."""
    view = RegionView.of(np.zeros((10, 10, 3), np.uint8), np.ones((10, 10), np.float32))
    with pytest.raises(ValueError, match="sift"):
        apply_operator("sift", view, appearance_model("laptop"))
