"""Navigation under physics on the bullet backend (DIRECT mode)."""

from __future__ import annotations

import math

import pytest

from robot.bullet.backend import BulletBackend
from robot.world import PlacedObject
from tests.robot.bullet_worlds import small_world

ROOM_CENTRE = (4, 4)


def drive(backend: BulletBackend, goal, avoid=frozenset(), max_steps: int = 600):
    nav = backend.navigate(goal, avoid)
    for _ in range(max_steps):
        status = nav.step()
        if status.state != "running":
            return nav, status
    raise AssertionError(f"navigation to {goal} still running after {max_steps} steps")


def test_drives_from_hallway_through_door_to_room_centre():
    """The robot drives from the hallway through the open door and stops within 0.3 m of the
    room centre, having covered at least the straight-line distance."""
    world = small_world(objects=(PlacedObject("printer1", "printer", (3, 3), "lab", slot=0),))
    with BulletBackend(world) as backend:
        start = backend.robot_pose()
        _, status = drive(backend, ROOM_CENTRE)
        pose = backend.robot_pose()
        gx, gy = backend.floorplan.cell_center_xy(ROOM_CENTRE)
        assert status.state == "arrived"
        assert status.cell == ROOM_CENTRE == backend.robot_cell()
        assert math.hypot(pose.x - gx, pose.y - gy) < 0.3
        assert status.path_length_m >= math.hypot(gx - start.x, gy - start.y)


def test_closed_door_is_reported_blocked_then_room_unreachable():
    """A closed door stops the robot with its room named; avoiding that room, the goal inside
    is unreachable at once."""
    with BulletBackend(small_world(door="=")) as backend:
        _, status = drive(backend, ROOM_CENTRE)
        assert status.state == "blocked"
        assert status.blocked_room == "lab"
        assert backend.robot_cell()[0] <= 1  # stopped in the hallway, before the door
        _, again = drive(backend, ROOM_CENTRE, avoid=frozenset({"lab"}))
        assert again.state == "unreachable"


def test_open_door_leaf_does_not_block():
    """An open door's folded leaf is not mistaken for a closed door."""
    with BulletBackend(small_world(door="+"), start_yaw_rad=-math.pi / 2) as backend:
        _, status = drive(backend, (3, 4))
        assert status.state == "arrived"


@pytest.mark.slow
def test_box_dropped_in_path_is_detected_and_driven_around():
    """A heavy box dropped on the hallway path makes the robot stuck; it marks the cell,
    backs off, replans around the box and arrives."""
    with BulletBackend(small_world(start=(0, 1))) as backend:
        bx, by = backend.floorplan.cell_center_xy((0, 4))
        box = backend.sim.add_box((0.2, 0.2, 0.2), (bx, by, 0.5), mass_kg=40.0)
        backend.sim.step(120)  # let it fall and settle
        nav, status = drive(backend, (0, 7))
        assert status.state == "arrived"
        assert nav.replans >= 1
        assert (0, 4) in backend.blocked_cells
        pos, _ = backend.sim.client.getBasePositionAndOrientation(box)
        assert math.hypot(pos[0] - bx, pos[1] - by) < 0.2  # driven around, not pushed away


def test_cancel_stops_navigation():
    """Cancelling a navigation ends it; later steps return the same final status."""
    with BulletBackend(small_world()) as backend:
        nav = backend.navigate((7, 7))
        assert nav.step().state == "running"
        nav.cancel()
        assert nav.step().state == "stuck"
        assert nav.step().message == "cancelled"


def test_blocked_cells_that_shut_the_robot_in_are_forgotten():
    """Cells remembered as blocked all round the robot do not trap it: navigation forgets them
    (a costmap-clearing recovery) and drives out, instead of reporting unreachable forever."""
    world = small_world(start=(0, 4))
    with BulletBackend(world) as backend:
        backend.blocked_cells.update({(0, 3), (0, 5), (1, 3), (1, 4), (1, 5)})
        nav, status = drive(backend, (0, 7))
        assert nav.cleared_blocked and status.state == "arrived"
        assert not backend.blocked_cells


def test_the_room_is_open_as_its_door_leaf_stands_now():
    """What a simulated human knows of a room's doors is the world's state now: a door shut
    during the mission makes the room closed, opening it again makes it open."""
    world = small_world(door="+")
    with BulletBackend(world) as backend:
        assert backend.is_room_open("lab")
        (door,) = world.floorplan.doors_of("lab")
        backend.sim.set_door(door.cell, False)
        assert not backend.is_room_open("lab")
        backend.sim.set_door(door.cell, True)
        assert backend.is_room_open("lab")
    with BulletBackend(small_world(door="=")) as backend:  # built shut
        assert not backend.is_room_open("lab")


def test_a_door_opened_by_a_human_lets_the_robot_in():
    """``set_door`` (a simulated human asked to open a room's door) swings a door built shut
    open: the room is open and the robot drives through to its centre."""
    with BulletBackend(small_world(door="=")) as backend:
        backend.set_door("lab", True)
        assert backend.is_room_open("lab")
        _, status = drive(backend, ROOM_CENTRE)
        assert status.state == "arrived"
