"""How much of a box a camera sees: the frame's edges and boxes in front."""

from __future__ import annotations

import math

import numpy as np
import pytest

from robot.occlusion import (
    DEFAULT_BOX_M,
    Box,
    Camera,
    blocked,
    face_points,
    facing_side,
    in_field_of_view,
    label_obliqueness,
    object_boxes,
    occluders,
    target_view,
    visible_fraction,
)

CAM = Camera(0.0, 0.0, 0.0)  # at the origin, facing +x
TARGET = Box(2.0, 0.0, 0.1, 0.1, 0.3)


def test_a_box_in_plain_view_is_all_seen_and_one_behind_the_camera_not_at_all():
    assert visible_fraction(CAM, TARGET, []) == 1.0
    assert visible_fraction(CAM, Box(-2.0, 0.0, 0.1, 0.1, 0.3), []) == 0.0


def test_a_box_on_the_frame_edge_is_seen_in_part():
    """At the horizontal field's half-angle (30 degrees) about half of the face is inside."""
    y = 2.0 * math.tan(math.radians(30.0))
    frac = visible_fraction(CAM, Box(2.0, y, 0.1, 0.1, 0.3), [])
    assert 0.3 < frac < 0.7
    assert visible_fraction(CAM, Box(2.0, 3.0, 0.1, 0.1, 0.3), []) == 0.0


def test_a_taller_box_in_front_hides_the_target_a_flat_one_does_not():
    tall = Box(1.0, 0.0, 0.15, 0.15, 0.4)
    flat = Box(1.0, 0.0, 0.15, 0.15, 0.03)
    aside = Box(1.0, 0.6, 0.15, 0.15, 0.4)
    behind = Box(3.0, 0.0, 0.3, 0.3, 0.6)
    assert visible_fraction(CAM, TARGET, [tall]) == 0.0
    assert visible_fraction(CAM, TARGET, [flat]) > 0.7
    assert visible_fraction(CAM, TARGET, [aside, behind]) == 1.0
    half = Box(1.0, 0.05, 0.05, 0.05, 0.4)  # halfway: the sight lines to the target's left half
    assert 0.2 < visible_fraction(CAM, TARGET, [half]) < 0.8


def test_the_face_is_square_to_the_sight_line_and_the_slab_test_agrees_with_a_dense_march():
    cam = Camera(0.3, -0.2, 0.4)
    box = Box(2.2, 1.1, 0.12, 0.08, 0.25)
    pts = face_points(cam, box)
    assert pts.shape == (35, 3) and in_field_of_view(cam, pts).all()
    across = pts[:, :2] - [box.x, box.y]
    sight = np.array([box.x - cam.x, box.y - cam.y])
    assert np.allclose(across @ sight, 0.0, atol=1e-9)
    rng = np.random.default_rng(0)
    boxes = [Box(*rng.uniform([0.8, -0.5], [1.8, 1.5]), 0.1, 0.1, rng.uniform(0.05, 0.5))
             for _ in range(6)]  # fmt: skip
    eye = np.array([cam.x, cam.y, cam.height_m])
    t = np.linspace(0.0, 1.0, 2001)[1:-1]
    for p, hit in zip(pts, blocked(cam, pts, boxes)):
        line = eye + t[:, None] * (p - eye)
        inside = any(_marches_through(line, b) for b in boxes)
        assert hit == inside, p


def _marches_through(line: np.ndarray, b: Box) -> bool:
    near = (np.abs(line[:, 0] - b.x) <= b.half_x) & (np.abs(line[:, 1] - b.y) <= b.half_y)
    return bool((near & (line[:, 2] >= 0) & (line[:, 2] <= b.height)).any())


def test_the_default_box_has_the_models_largest_footprint():
    from robot.bullet.models import MAX_FOOTPRINT_M

    assert DEFAULT_BOX_M[0] == DEFAULT_BOX_M[1] == MAX_FOOTPRINT_M


def test_fields_of_view_default_to_the_mission_camera():
    from robot.bullet.camera import CameraConfig

    cfg = CameraConfig()
    assert CAM.horizontal_fov_deg == cfg.horizontal_fov_deg
    assert CAM.vertical_fov_deg == pytest.approx(cfg.vertical_fov_deg, abs=0.05)


@pytest.mark.parametrize(
    ("x", "y", "want"),
    [(2.0, 0.0, 0.0), (0.0, -2.0, 0.0), (2.0, 2.0, 45.0), (-2.0, 2.0, 45.0), (2.0, 1.0, 26.565)],
)
def test_the_labels_obliqueness_is_the_sight_lines_angle_to_the_nearest_face(x, y, want):
    """Square along either axis, onto a corner on either diagonal, and in between; the
    camera's own heading does not enter (the label runs round all four sides)."""
    box = Box(x, y, 0.1, 0.1, 0.3)
    assert label_obliqueness(CAM, box) == pytest.approx(want, abs=1e-3)
    turned = Camera(0.0, 0.0, math.atan2(y, x) + 0.3)
    assert label_obliqueness(turned, box) == pytest.approx(want, abs=1e-3)


@pytest.mark.parametrize(
    ("eye", "yaw", "want"),
    [((3.0, 0.2), 0.0, 0), ((0.1, 2.0), 0.0, 1), ((-2.0, -0.5), 0.0, 2), ((0.0, -4.0), 0.0, 3),
     ((0.1, 2.0), math.pi / 2, 0), ((3.0, 0.2), math.pi / 2, 3), ((3.0, 0.2), -math.pi, 2)],
)  # fmt: skip
def test_the_side_facing_the_camera_turns_with_the_object(eye, yaw, want):
    """Side 0 is the one the object's own +x points out of, counted counter-clockwise; an
    object turned a quarter left shows its side 0 to a camera on the map's +y."""
    assert facing_side(eye, (0.0, 0.0), yaw) == want
    # the object elsewhere, the camera with it: the same side
    assert facing_side((eye[0] + 5.0, eye[1] - 3.0), (5.0, -3.0), yaw) == want


def test_a_target_view_holds_the_share_seen_and_the_obliqueness():
    boxes = {"t": Box(2.0, 2.0, 0.1, 0.1, 0.3), "other": Box(1.0, 1.0, 0.1, 0.1, 0.05)}
    seen = target_view(Camera(0.0, 0.0, math.pi / 4), boxes, "t")
    assert seen is not None and seen.share == 1.0
    assert seen.oblique_deg == pytest.approx(45.0)
    assert target_view(CAM, boxes, "absent") is None


def test_the_objects_in_front_are_those_whose_boxes_hide_part_of_the_target():
    """Looking down a column of the office at the target's quadrant: an object one cell
    nearer on the line of sight hides part of it; one two columns aside, one behind it and a
    flat one in front do not; a target out of the image has none."""
    from robot.scenario.load import load_scenario
    from robot.world import PlacedObject

    plan = load_scenario("office").floorplan

    def obj(name, cell, cls="printer"):
        return PlacedObject(name=name, cls=cls, cell=cell, room="r", slot=0)

    objects = [obj("t", (4, 8)), obj("f", (3, 8)), obj("s", (4, 6)), obj("b", (5, 8)),
               obj("k", (2, 8), "keyboard")]  # fmt: skip
    extents = {"printer": (0.2, 0.2, 0.3), "keyboard": (0.2, 0.2, 0.02)}
    boxes = object_boxes(objects, plan, lambda cls, _v: extents[cls])
    t = boxes["t"]
    x, y = plan.cell_center_xy((1, 8))
    cam = Camera(x + (t.x - plan.cell_center_xy((4, 8))[0]), y, math.atan2(t.y - y, 0.0))
    assert occluders(cam, boxes, "t") == ["f"]
    assert occluders(cam, boxes, "absent") == []
    assert occluders(Camera(cam.x, cam.y, cam.yaw + math.pi), boxes, "t") == []
