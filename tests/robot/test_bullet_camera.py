"""The bullet camera and scene: segmentation, cell projection, seen objects (DIRECT mode)."""

from __future__ import annotations

import numpy as np

from robot.bullet.backend import BulletBackend
from robot.bullet.camera import decode_segmentation, project_points
from robot.world import PlacedObject
from tests.robot.bullet_worlds import small_world

PRINTER = PlacedObject("printer1", "printer", (4, 5), "lab", slot=2)
LAPTOP = PlacedObject("laptop1", "laptop", (4, 5), "lab", slot=1)


def test_decode_segmentation_splits_body_and_link_bits():
    """Body ids come from the low 24 bits and link indices from the high bits, background -1."""
    seg = np.array([[-1, 5 + (0 << 24), 7 + (3 << 24)]], dtype=np.int32)
    body, link = decode_segmentation(seg)
    assert body.tolist() == [[-1, 5, 7]]
    assert link.tolist() == [[-1, -1, 2]]


def test_camera_sees_placed_object_where_it_should():
    """After turning to face the object's cell, the segmentation holds the printer's body id at
    the pixel its position projects to, and the colour operator finds it in its cell's region."""
    world = small_world(objects=(PRINTER, LAPTOP), start=(4, 3), target="laptop1")
    with BulletBackend(world) as backend:
        scene = backend.observe(PRINTER.cell)
        img = scene.image
        body = backend.sim.object_body[PRINTER.name]
        mask = img.body == body
        assert mask.sum() > 200

        x, y = backend.floorplan.cell_center_xy(PRINTER.cell)
        dx, dy = PRINTER.offset_xy(1.0)
        uv, depth = project_points(
            np.array([[x + dx, y + dy, 0.07]]), img.world_from_camera, img.config
        )
        u, v = uv[0].round().astype(int)
        assert img.body[v, u] == body
        assert depth.shape == (1,)
        assert 1.0 < float(depth[0]) < 2.5
        assert abs(np.median(img.depth_m[mask]) - depth[0]) < 0.25
        region = scene.region_of_cells(np.array([PRINTER.cell]))[0]
        assert region >= 0
        assert scene.apply("colour", int(region), "printer").detected
        # The robot's own links never appear in its camera.
        assert not (img.body == backend.robot.body).any()


def test_region_of_cells_hides_cells_behind_walls_and_out_of_view():
    """Cells behind the room's wall, behind the robot, or beyond range project to -1."""
    world = small_world(start=(4, 3))
    with BulletBackend(world) as backend:
        scene = backend.observe((4, 5))  # facing east, inside the room
        regions = scene.region_of_cells(np.array([(4, 5), (4, 8), (4, 2), (0, 4)]))
        assert regions[0] >= 0
        assert regions[1] == -1  # the far hallway, behind the east wall
        assert regions[2] == -1  # behind the robot
        assert regions[3] == -1  # beyond the north wall


def test_seen_objects_lists_visible_non_targets_only():
    """Seen objects are recognised from the image: the visible printer is listed, the target
    laptop is not."""
    world = small_world(objects=(PRINTER, LAPTOP), start=(4, 3), target="laptop1")
    with BulletBackend(world) as backend:
        scene = backend.observe(PRINTER.cell)
        seen = scene.seen_objects()
        assert [s.name for s in seen] == ["printer1"]
        assert seen[0].cell == PRINTER.cell and 0.0 < seen[0].confidence <= 1.0
        assert (scene.image.body == backend.sim.object_body["laptop1"]).any()


def test_observe_turns_under_physics_to_face_cell():
    """Observing a cell behind the robot turns it in place to face it, without moving away."""
    with BulletBackend(small_world(start=(4, 4))) as backend:
        before = backend.robot_pose()
        backend.observe((4, 2))
        after = backend.robot_pose()
        assert abs(abs(after.yaw) - np.pi) < 0.05
        assert np.hypot(after.x - before.x, after.y - before.y) < 0.05
