"""Navigation under physics: an A* path on the grid, followed by wheel-velocity control.

The path is planned on the believed map (every door open except those of ``avoid_rooms``, and
minus the cells found blocked earlier), with diagonal steps split into two straight ones so the
robot keeps to the cell-centre lines, clear of objects standing in cell quadrants. The robot
drives from waypoint to waypoint, turning in place when the heading error is large; nothing
ever resets its pose.

Discoveries on the way:

- *closed door*: when the next door cell on the path is within ``door_probe_m``, a range ray
  towards it (a bumper-height laser, in effect) that hits a door leaf ends the navigation as
  ``blocked`` with the door's room;
- *obstacle*: no progress (displacement or turn) over ``stuck_window_s`` means the robot is
  stuck; a ray fan ahead finds the cell of what stops it, the cell is marked blocked, the robot
  backs off and replans; after ``max_replans`` it gives up as ``stuck``;
- *no path*: when the cells remembered as blocked shut every way out, they are forgotten (the
  "clear the costmap" recovery of ROS navigation: obstacles met once may have been passed
  badly, not be walls) and the path is planned again; with none on the floor plan itself the
  navigation is ``unreachable``.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass, field

import numpy as np
import numpy.typing as npt

from asppomdp.grid import Cell, astar
from robot.backend import NavState, NavStatus, Pose2D
from robot.bullet.robot import DiffDriveRobot
from robot.bullet.world import BulletWorld
from robot.floorplan import FloorPlan


@dataclass(frozen=True)
class NavConfig:
    """Controller gains, tolerances and time budgets (SI units)."""

    step_s: float = 0.25
    max_speed_m_s: float = 0.6
    max_turn_rad_s: float = 3.0
    accel_m_s2: float = 1.5
    turn_gain: float = 4.0
    turn_in_place_rad: float = 0.3
    corner_tol_m: float = 0.05
    pass_tol_m: float = 0.25
    goal_tol_m: float = 0.06
    door_probe_m: float = 1.0
    probe_height_m: float = 0.3
    stuck_window_s: float = 1.5
    stuck_progress_m: float = 0.04
    stuck_turn_rad: float = 0.2
    backoff_s: float = 0.8
    backoff_speed_m_s: float = 0.2
    max_replans: int = 4
    time_budget_s_per_m: float = 6.0
    time_budget_min_s: float = 20.0


def wrap_angle(a: float) -> float:
    return (a + math.pi) % (2 * math.pi) - math.pi


def split_diagonals(path: list[Cell], passable: npt.NDArray[np.bool_]) -> list[Cell]:
    """Replace each diagonal step by two straight ones through a free orthogonal neighbour."""
    out = path[:1]
    for a, b in itertools.pairwise(path):
        if a[0] != b[0] and a[1] != b[1]:
            via = (a[0], b[1]) if passable[a[0], b[1]] else (b[0], a[1])
            out.append(via)
        out.append(b)
    return out


def corner_flags(path: list[Cell]) -> list[bool]:
    """Whether the path turns at each cell (the last cell counts as a corner)."""
    flags = []
    for i in range(len(path)):
        if i == 0 or i == len(path) - 1:
            flags.append(True)
            continue
        d0 = (path[i][0] - path[i - 1][0], path[i][1] - path[i - 1][1])
        d1 = (path[i + 1][0] - path[i][0], path[i + 1][1] - path[i][1])
        flags.append(d0 != d1)
    return flags


@dataclass
class _Progress:
    t0_s: float
    x: float
    y: float
    yaw: float


@dataclass
class BulletNavigation:
    """One navigation to ``goal``; :meth:`step` advances ``config.step_s`` of simulated time."""

    world: BulletWorld
    robot: DiffDriveRobot
    goal: Cell
    avoid_rooms: frozenset[str]
    blocked_cells: set[Cell]  # shared with the backend: what navigation has learnt
    config: NavConfig = field(default_factory=NavConfig)

    def __post_init__(self) -> None:
        self.plan: FloorPlan = self.world.floorplan
        self.path_length_m = 0.0
        self.replans = 0
        self.cleared_blocked = False  # the remembered blocked cells were forgotten to get out
        self.status: NavStatus | None = None
        self.v_cmd = 0.0
        self.backoff_until_s = -1.0
        self.t_start_s = self.world.sim_time_s
        self.budget_s = self.config.time_budget_min_s
        self._last_xy = self._xy()
        self._progress = self._progress_mark()
        self._replan()

    # -- planning ------------------------------------------------------------------------
    def believed_passable(self) -> npt.NDArray[np.bool_]:
        plan = self.plan.with_doors({d.cell: True for d in self.plan.doors})
        passable = plan.passable_with(self.avoid_rooms).copy()
        for cell in self.blocked_cells:
            passable[cell] = False
        return passable

    def _replan(self) -> None:
        passable = self.believed_passable()
        start = self.plan.xy_to_cell(*self._xy())
        passable[start] = True  # wherever the robot stands, it may leave
        path = astar(passable, start, self.goal)
        if path is None and self.blocked_cells:
            self.blocked_cells.clear()
            self.cleared_blocked = True
            passable = self.believed_passable()
            passable[start] = True
            path = astar(passable, start, self.goal)
        if path is None:
            self._finish("unreachable", f"no path from {start} to {self.goal}")
            return
        path = split_diagonals(path, passable)
        self.path = path
        self.corners = corner_flags(path)
        # Start at the first waypoint unless the robot is already on its cell centre.
        self.index = 1 if len(path) > 1 and self._dist_to(path[0]) < self.config.pass_tol_m else 0
        length_m = len(path) * self.plan.cell_size_m
        elapsed = self.world.sim_time_s - self.t_start_s
        self.budget_s = max(
            self.budget_s,
            elapsed + self.config.time_budget_min_s + self.config.time_budget_s_per_m * length_m,
        )

    # -- helpers -------------------------------------------------------------------------
    def _xy(self) -> tuple[float, float]:
        pose = self.robot.pose()
        return pose.x, pose.y

    def _dist_to(self, cell: Cell) -> float:
        x, y = self._xy()
        cx, cy = self.plan.cell_center_xy(cell)
        return math.hypot(cx - x, cy - y)

    def _progress_mark(self) -> _Progress:
        pose = self.robot.pose()
        return _Progress(self.world.sim_time_s, pose.x, pose.y, pose.yaw)

    def _finish(self, state: NavState, message: str = "", room: str | None = None) -> NavStatus:
        self.robot.command(0.0, 0.0)
        self.v_cmd = 0.0
        cell = self.plan.xy_to_cell(*self._xy())
        self.status = NavStatus(state, cell, self.path_length_m, room, message)
        return self.status

    def _running(self) -> NavStatus:
        cell = self.plan.xy_to_cell(*self._xy())
        return NavStatus("running", cell, self.path_length_m)

    # -- discoveries ---------------------------------------------------------------------
    def _closed_door_ahead(self) -> str | None:
        """The room behind a door leaf the range ray hits on the way to the next door cell."""
        doors = {d.cell: d for d in self.plan.doors}
        for cell in self.path[self.index : self.index + 3]:
            if cell not in doors:
                continue
            if self._dist_to(cell) > self.config.door_probe_m + self.plan.cell_size_m / 2:
                return None
            x, y = self._xy()
            cx, cy = self.plan.cell_center_xy(cell)
            # Probe only from in front of the door, so a leaf folded open is never in the way.
            lateral = abs(x - cx) if self.world.door_axis_is_y(cell) else abs(y - cy)
            if lateral > 0.25 * self.plan.cell_size_m:
                return None
            h = self.config.probe_height_m
            hit = self.world.ray_test((x, y, h), (cx, cy, h))
            if hit is not None and hit[0] in self.world.door_leaves:
                return doors[cell].room
            return None
        return None

    def _obstacle_cell(self, pose: Pose2D) -> Cell:
        """The cell of whatever a fan of rays ahead hits first (else the next waypoint)."""
        best: tuple[float, Cell] | None = None
        for da in (-0.5, -0.25, 0.0, 0.25, 0.5):
            a = pose.yaw + da
            d = np.array([math.cos(a), math.sin(a), 0.0])
            start = np.array([pose.x, pose.y, 0.06])
            hit = self.world.ray_test(start, start + 0.6 * d)
            if hit is None or hit[0] == self.robot.body:
                continue
            point = hit[1] + 0.05 * d
            dist = float(np.linalg.norm(hit[1][:2] - start[:2]))
            if best is None or dist < best[0]:
                best = (dist, self.plan.xy_to_cell(float(point[0]), float(point[1])))
        if best is not None:
            return best[1]
        return self.path[min(self.index, len(self.path) - 1)]

    def _check_stuck(self, pose: Pose2D) -> None:
        cfg = self.config
        mark = self._progress
        if self.world.sim_time_s - mark.t0_s < cfg.stuck_window_s:
            return
        moved = math.hypot(pose.x - mark.x, pose.y - mark.y)
        turned = abs(wrap_angle(pose.yaw - mark.yaw))
        self._progress = self._progress_mark()
        if moved >= cfg.stuck_progress_m or turned >= cfg.stuck_turn_rad:
            return
        self.replans += 1
        if self.replans > cfg.max_replans:
            self._finish("stuck", f"no progress after {cfg.max_replans} replans")
            return
        cell = self._obstacle_cell(pose)
        if cell == self.goal:
            self._finish("stuck", f"goal {self.goal} is blocked by an obstacle")
            return
        if not self.plan.walls[cell]:
            self.blocked_cells.add(cell)
        self.backoff_until_s = self.world.sim_time_s + cfg.backoff_s

    # -- control -------------------------------------------------------------------------
    def _control(self, pose: Pose2D, dt: float) -> None:
        cfg = self.config
        if self.backoff_until_s > 0:
            # Reverse for backoff_s, and on until out of a blocked cell (for at most 3x that).
            t = self.world.sim_time_s
            in_blocked = self.plan.xy_to_cell(pose.x, pose.y) in self.blocked_cells
            limit = self.backoff_until_s + 2 * cfg.backoff_s
            if t < self.backoff_until_s or (in_blocked and t < limit):
                self.v_cmd = -cfg.backoff_speed_m_s
                self.robot.command(self.v_cmd, 0.0)
                return
            self.backoff_until_s = -1.0
            self.v_cmd = 0.0
            self._replan()
            self._progress = self._progress_mark()
            if self.status is not None:
                return
        wp = self.path[self.index]
        cx, cy = self.plan.cell_center_xy(wp)
        dist = math.hypot(cx - pose.x, cy - pose.y)
        last = self.index == len(self.path) - 1
        tol = (
            cfg.goal_tol_m
            if last
            else (cfg.corner_tol_m if self.corners[self.index] else cfg.pass_tol_m)
        )
        if dist < tol:
            if last:
                self._finish("arrived", f"at {self.goal}")
                return
            self.index += 1
            return self._control(pose, dt)
        err = wrap_angle(math.atan2(cy - pose.y, cx - pose.x) - pose.yaw)
        # min(max(...)): np.clip's floats, without its cost per call (this runs every step)
        omega = min(max(cfg.turn_gain * err, -cfg.max_turn_rad_s), cfg.max_turn_rad_s)
        if abs(err) > cfg.turn_in_place_rad:
            v_target = 0.0
        else:
            slow = 1.2 * dist + 0.04 if (last or self.corners[self.index]) else cfg.max_speed_m_s
            v_target = min(cfg.max_speed_m_s, slow) * math.cos(err)
        step = cfg.accel_m_s2 * dt
        self.v_cmd = min(max(v_target, self.v_cmd - step), self.v_cmd + step)
        self.robot.command(self.v_cmd, omega)

    def step(self) -> NavStatus:
        """Advance up to ``config.step_s`` of simulated time; return where things stand."""
        if self.status is not None:
            return self.status
        dt = self.world.config.time_step_s
        n = max(1, round(self.config.step_s / dt))
        pose = self.robot.pose()
        for i in range(n):
            if i % 6 == 0 and self.backoff_until_s < 0:
                room = self._closed_door_ahead()
                if room is not None:
                    return self._finish("blocked", f"closed door of {room}", room)
                self._check_stuck(pose)
            if self.status is None:
                self._control(pose, dt)
            if self.status is not None:
                self.world.step(12)  # let the wheels stop before reporting
                return self._final_status()
            self.world.step(1)
            pose = self.robot.pose()  # the next control step's too: nothing moves in between
            x, y = pose.x, pose.y
            self.path_length_m += math.hypot(x - self._last_xy[0], y - self._last_xy[1])
            self._last_xy = (x, y)
        if self.world.sim_time_s - self.t_start_s > self.budget_s:
            return self._finish("stuck", f"time budget of {self.budget_s:.0f} s used up")
        return self._running()

    def _final_status(self) -> NavStatus:
        assert self.status is not None
        x, y = self._xy()
        self.path_length_m += math.hypot(x - self._last_xy[0], y - self._last_xy[1])
        self._last_xy = (x, y)
        s = self.status
        self.status = NavStatus(
            s.state, self.plan.xy_to_cell(x, y), self.path_length_m, s.blocked_room, s.message
        )
        return self.status

    def cancel(self) -> None:
        if self.status is None:
            self._finish("stuck", "cancelled")
