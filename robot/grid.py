"""The fast grid backend: the same robot interface as PyBullet, without rendering.

Motion follows A* paths one cell a step (time comes from path length). Sensing samples the
calibrated models: whoever builds the backend passes a :class:`GridSensing` (the behaviour-tree
layer builds it from ``pomdp``'s sensing model, since ``robot`` never imports ``pomdp``).

- A scene's image regions (``rows x cols``, default 3x3) come with the view: the sensing's
  ``view`` function maps each cell in view to the region it projects into, as the camera's
  pinhole would.
- Operators sample the same context-dependent model the SP-POMDP reasons with (DESIGN 6): the
  backend knows which objects stand in the cells of each region, so a region's *state* is
  ``target`` (the target's cell projects there), ``distractor`` (else an object of the target's
  class), ``other`` (else any object) or ``empty``, at the distance and bearing of the nearest
  such object (the mean of the region's cells, when empty). Operator ``o`` on region ``r`` is
  positive with the calibrated ``p_positive(o, state, distance, bearing)``. An instance-level
  operator looking for a named target, on a region holding its siblings, fires as PyBullet's
  does on a sibling whose label resembles the target's: with the sensing's ``resemblance`` of
  each sibling (at its own distance and bearing) besides the ``distractor`` rate, so a sibling
  that looks like the target is mistaken for it in view after view, and one that does not,
  never (:mod:`pomdp.sensing`). On the target's own region the rate moves with the share of
  the target the view shows and with how square its label faces the camera (the sensing's
  ``visibility``), computed from where the objects truly stand (:mod:`robot.occlusion`: cut
  by the image's edge, behind a nearer object, seen onto a corner), so a target hidden from a
  viewpoint is missed from it look after look, as PyBullet misses it. The answer is drawn
  once per (operator, region) of one view (viewpoint and look-at cell) and repeated if asked
  again, in this scene or a later one from the same view, as one image gives one answer.
- Non-target objects in view are named by the calibrated recogniser: at distance ``d`` an
  object is named right with ``correct(d)``, given a same-class sibling's name with
  ``confused(d)``, and the name comes with the recogniser's ``precision(d)`` as its confidence.
  Without a recogniser model, objects are named right with probability ``p(D|cell)``.
- Doors: paths are planned with every door open except those of ``avoid_rooms``; stepping into a
  door that is closed in the true world ends the navigation ``blocked`` with the door's room.

All randomness comes from the one ``numpy.random.Generator`` passed in.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import numpy.typing as npt

from asppomdp.grid import Cell, astar
from robot.backend import NavState, NavStatus, OperatorResult, Pose2D, SeenObject
from robot.floorplan import range_bearing
from robot.occlusion import TargetView
from robot.world import World

ViewFn = Callable[
    [Cell, Cell],
    tuple[npt.NDArray[np.bool_], npt.NDArray[np.float64], npt.NDArray[np.int64]],
]


RegionObject = tuple[str, float, float]  # (name, distance m, bearing deg)
RegionState = tuple[str, float, float]  # (state, distance m, bearing deg)


@dataclass(frozen=True)
class GridSensing:
    """What the grid backend samples from.

    ``view(viewpoint, look_at)`` returns ``(in_view, p_detect, region)``: HxW arrays of the
    viewed set Λ, of p(D | target in cell) and of the image region of each cell (-1 outside
    Λ) for a camera at ``viewpoint`` facing ``look_at``.
    ``p_positive(operator, region_state, distance_m, bearing_deg)`` is the operator's positive
    rate;
    ``recogniser(distance_m)`` gives ``(correct, confused, precision)`` or is ``None``;
    ``resemblance(target, other, p_target)`` is an ``instance_operators`` operator's rate on
    sibling ``other`` where it fires on ``target`` at ``p_target``, or is ``None``;
    ``target_visible(viewpoint, look_at, name)`` is what a camera there shows of the world's
    target ``name`` (:class:`~robot.occlusion.TargetView`: the share seen and the label's
    obliqueness; None when absent), and ``visibility(operator, p, seen)`` the operator's rate
    ``p`` on the target moved by it; both ``None`` without a visibility model.
    """

    view: ViewFn
    p_positive: Callable[[str, str, float, float], float]
    regions_shape: tuple[int, int] = (3, 3)
    recogniser: Callable[[float], tuple[float, float, float]] | None = None
    resemblance: Callable[[str, str, float], float] | None = None
    instance_operators: frozenset[str] = frozenset()
    target_visible: Callable[[Cell, Cell, str], TargetView | None] | None = None
    visibility: Callable[[str, float, TargetView], float] | None = None

    def rate(
        self,
        operator: str,
        state: str,
        distance_m: float,
        bearing_deg: float,
        siblings: Sequence[RegionObject] = (),
        target_name: str | None = None,
        visible: TargetView | None = None,
    ) -> float:
        """``operator``'s positive rate on a region in ``state`` decided at ``distance_m`` and
        ``bearing_deg``: the calibrated rate, on the target moved by what the view shows of it
        (``visible``), and for an instance-level operator looking for ``target_name`` on a
        sibling's region, each of the region's ``siblings`` (name, distance, bearing)
        resembling the target at its own place besides (module docstring)."""
        p = float(self.p_positive(operator, state, distance_m, bearing_deg))
        if state == "target" and visible is not None and self.visibility is not None:
            p = self.visibility(operator, p, visible)
        if (
            state == "distractor"
            and target_name is not None
            and self.resemblance is not None
            and operator in self.instance_operators
        ):
            miss = 1.0 - p
            for name, d_o, th_o in siblings:
                p_target = float(self.p_positive(operator, "target", d_o, th_o))
                miss *= 1.0 - self.resemblance(target_name, name, p_target)
            p = 1.0 - miss
        return p


def label_regions(
    objects: Sequence[tuple[str, str]],
    object_region: Sequence[int],
    object_distance_m: npt.ArrayLike,
    object_bearing_deg: npt.ArrayLike,
    cell_region: npt.NDArray[np.int64],
    cell_distance_m: npt.NDArray[np.float64],
    cell_bearing_deg: npt.NDArray[np.float64],
    target_name: str,
    target_class: str,
    n_regions: int,
) -> tuple[list[RegionState], list[list[RegionObject]]]:
    """Each image region's state for a target ``target_name`` of ``target_class`` and the
    distance and (absolute) bearing of what decides it, and each region's siblings of the
    target: ``target`` (the target stands there), else ``distractor`` (an object of the class),
    else ``other`` (any object), at the nearest such object; else ``empty``, at the mean of the
    region's cells (2 m ahead without any). ``objects`` are the (name, class) of the objects in
    view, with their regions, distances and bearings; the ``cell_*`` arrays are the viewed
    cells'. The grid samples operators from these states (:meth:`GridScene.apply`), and
    :mod:`bt.calibration.fit.looks` labels any backend's looks with them."""
    rank = {"target": 0, "distractor": 1, "other": 2}
    best: list[tuple[int, float, float]] = [(3, math.inf, 0.0)] * n_regions
    siblings: list[list[RegionObject]] = [[] for _ in range(n_regions)]
    dist = np.asarray(object_distance_m, dtype=float)
    bearing = np.asarray(object_bearing_deg, dtype=float)
    for (name, cls), r, d, th in zip(objects, object_region, dist, bearing):
        if r < 0:
            continue
        if name == target_name:
            kind = "target"
        elif cls == target_class:
            kind = "distractor"
        else:
            kind = "other"
        best[r] = min(best[r], (rank[kind], float(d), float(th)))
        if kind == "distractor":
            siblings[r].append((name, float(d), float(th)))
    names = ("target", "distractor", "other", "empty")
    out: list[RegionState] = []
    for r, (k, d, th) in enumerate(best):
        if k == 3:  # nothing decides it: the region's cells do, on average
            mine = cell_region == r
            d = float(cell_distance_m[mine].mean()) if mine.any() else 2.0
            th = float(cell_bearing_deg[mine].mean()) if mine.any() else 0.0
        out.append((names[k], d, th))
    return out, siblings


class GridNavigation:
    """Drive along an A* path, one cell per :meth:`step`."""

    def __init__(self, backend: GridBackend, goal: Cell, avoid_rooms: frozenset[str]) -> None:
        self._b = backend
        self._goal = goal
        self._driven_m = 0.0
        self._done: NavStatus | None = None
        believed = backend.floorplan.passable.copy()
        for d in backend.floorplan.doors:
            believed[d.cell] = d.room not in avoid_rooms
        path = astar(believed, backend.robot_cell(), goal)
        self._path = path[1:] if path else None
        if path is None:
            self._done = NavStatus("unreachable", backend.robot_cell(), 0.0, message="no path")

    @property
    def goal(self) -> Cell:
        """The cell this drive is heading for."""
        return self._goal

    def step(self) -> NavStatus:
        if self._done is not None:
            return self._done
        assert self._path is not None
        here = self._b.robot_cell()
        if not self._path:
            self._done = NavStatus("arrived", here, self._driven_m)
            return self._done
        nxt = self._path[0]
        door = self._b.door_at(nxt)
        if door is not None and not self._b.is_door_open(nxt):
            self._done = NavStatus(
                "blocked", here, self._driven_m, blocked_room=door, message=f"door of {door} closed"
            )
            return self._done
        self._path.pop(0)
        self._driven_m += self._b.move_to(nxt)
        state: NavState = "arrived" if not self._path else "running"
        status = NavStatus(state, nxt, self._driven_m)
        if state == "arrived":
            self._done = status
        return status

    def cancel(self) -> None:
        self._done = NavStatus("arrived", self._b.robot_cell(), self._driven_m, message="cancelled")


class GridScene:
    """One sampled view: region projection, region states, operator outcomes, named objects."""

    def __init__(self, backend: GridBackend, viewpoint: Cell, look_at: Cell) -> None:
        s = backend.sensing
        self._b = backend
        self._vp = viewpoint
        self._heading = math.atan2(-(look_at[0] - viewpoint[0]), look_at[1] - viewpoint[1])
        self._in_view, self._p, self._regions = s.view(viewpoint, look_at)
        # one view, one image: the same view again gives the same answers and names
        memo = backend.view_memo.setdefault((viewpoint, look_at), {})
        self._memo = memo
        self._look_at = look_at
        self._answers: dict[tuple[str, int, str, str | None], OperatorResult] = memo.setdefault(
            "ops", {}
        )
        # per (target class, target name)
        self._states: dict[tuple[str, str], list[RegionState]] = {}
        self._siblings: dict[tuple[str, str], list[list[RegionObject]]] = {}
        if "seen" not in memo:
            memo["seen"] = self._recognise()
        self._seen: list[SeenObject] = memo["seen"]

    @property
    def regions_shape(self) -> tuple[int, int]:
        return self._b.sensing.regions_shape

    def region_of_cells(self, cells: npt.NDArray[np.int64]) -> npt.NDArray[np.int64]:
        cells = np.asarray(cells, dtype=np.int64).reshape(-1, 2)
        reg = self._regions[cells[:, 0], cells[:, 1]]
        return np.where(self._in_view[cells[:, 0], cells[:, 1]], reg, -1).astype(np.int64)

    def _place(
        self, cells: npt.ArrayLike
    ) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:
        """Distance (m) and absolute bearing (deg) of cells from the camera (0 at its foot)."""
        plan = self._b.floorplan
        dist, bearing = range_bearing(
            plan.cell_center_xy(self._vp), self._heading, plan.cell_centers_xy(cells)
        )
        return dist, np.where(dist > 0, np.abs(bearing), 0.0)

    def target_visible(self, name: str) -> TargetView | None:
        """What this view shows of the target ``name`` (the share seen, the label's
        obliqueness), from where the objects truly stand (None without a visibility model, or
        with the target absent)."""
        key = f"visible:{name}"
        if key not in self._memo:
            fn = self._b.sensing.target_visible
            self._memo[key] = None if fn is None else fn(self._vp, self._look_at, name)
        return self._memo[key]

    def region_states(self, target_class: str, target_name: str | None = None) -> list[RegionState]:
        """Per region, its state for the target ``target_name`` (the world's first by default)
        of ``target_class`` and the distance and bearing of what decides it (module
        docstring)."""
        name = self._b.world.target.name if target_name is None else target_name
        key = (target_class, name)
        if key in self._states:
            return self._states[key]
        n = self.regions_shape[0] * self.regions_shape[1]
        seen = [o for o in self._b.world.objects if self._in_view[o.cell]]
        dist, bearing = self._place([o.cell for o in seen])
        cells = np.argwhere(self._in_view)
        cell_dist, cell_bearing = self._place(cells)
        out, siblings = label_regions(
            [(o.name, o.cls) for o in seen],
            [int(self._regions[o.cell]) for o in seen],
            dist,
            bearing,
            self._regions[cells[:, 0], cells[:, 1]],
            cell_dist,
            cell_bearing,
            name,
            target_class,
            n,
        )
        self._states[key] = out
        self._siblings[key] = siblings
        return out

    def apply(
        self, operator: str, region: int, target_class: str, target_name: str | None = None
    ) -> OperatorResult:
        key = (operator, region, target_class, target_name)
        if key in self._answers:
            return self._answers[key]
        name = self._b.world.target.name if target_name is None else target_name
        state, d, th = self.region_states(target_class, name)[region]
        sibs = self._siblings[(target_class, name)][region]
        # what the view shows of the target moves the rate on the target's region only (an
        # occlusion test of the whole world: not made for views where the target is not seen)
        visible = self.target_visible(name) if state == "target" else None
        p = self._b.sensing.rate(operator, state, d, th, sibs, target_name, visible)
        detected = bool(self._b.rng.random() < p)
        score = min(max(p if detected else 1.0 - p, 0.0), 1.0)
        self._answers[key] = OperatorResult(detected, score)
        return self._answers[key]

    def _recognise(self) -> list[SeenObject]:
        world = self._b.world
        rec = self._b.sensing.recogniser
        out = []
        # targets are found by the SP, not named by the recogniser
        targets = {t.name for t in world.targets}
        seen = [o for o in world.objects if o.name not in targets and self._in_view[o.cell]]
        dist, _ = self._place([o.cell for o in seen])
        for o, d in zip(seen, dist):
            if rec is None:
                p = float(self._p[o.cell])
                if self._b.rng.random() < p:
                    out.append(SeenObject(o.name, o.cls, o.cell, p))
                continue
            correct, confused, precision = rec(float(d))
            u = self._b.rng.random()
            if u < correct:
                out.append(SeenObject(o.name, o.cls, o.cell, precision))
            elif u < correct + confused:
                siblings = sorted(
                    x.name
                    for x in world.objects
                    if x.cls == o.cls and x.name != o.name and x.name not in targets
                )
                if siblings:
                    name = siblings[int(self._b.rng.integers(len(siblings)))]
                    out.append(SeenObject(name, o.cls, o.cell, precision))
        return out

    def seen_objects(self) -> list[SeenObject]:
        return list(self._seen)


class GridBackend:
    """The grid world: true door states and object cells, the robot's cell, sampled sensing."""

    def __init__(self, world: World, sensing: GridSensing, rng: np.random.Generator) -> None:
        self.world = world
        self.floorplan = world.floorplan
        self.sensing = sensing
        self.rng = rng
        self._cell = world.robot_start
        self._yaw = math.radians(world.robot_start_heading_deg)
        self._doors = {d.cell: d for d in world.floorplan.doors}
        self._open = {d.cell: d.is_open for d in world.floorplan.doors}
        t = world.target
        self.target_cell: Cell | None = world.object(t.name).cell if t.present else None
        self.view_memo: dict[tuple[Cell, Cell], dict[str, Any]] = {}

    # -- world queries used by navigation
    def door_at(self, cell: Cell) -> str | None:
        d = self._doors.get(cell)
        return d.room if d else None

    def is_door_open(self, cell: Cell) -> bool:
        return self._open.get(cell, True)

    def is_room_open(self, room: str) -> bool:
        """Whether every door of ``room`` is open in the true world."""
        return all(self._open[c] for c, d in self._doors.items() if d.room == room)

    def object_room(self, name: str) -> str | None:
        """Where ``name`` is in the true world (None when it is not there)."""
        return self.world.room_of_object(name)

    def set_door(self, room: str, is_open: bool) -> None:
        """Open or close the doors of ``room`` in the true world (fault injection in tests)."""
        for cell, d in self._doors.items():
            if d.room == room:
                self._open[cell] = is_open

    def move_to(self, cell: Cell) -> float:
        """Step to a neighbouring cell; returns the distance driven in metres."""
        dr, dc = cell[0] - self._cell[0], cell[1] - self._cell[1]
        self._yaw = math.atan2(-dr, dc)
        self._cell = cell
        return math.hypot(dr, dc) * self.floorplan.cell_size_m

    # -- the Backend protocol
    def robot_cell(self) -> Cell:
        return self._cell

    def robot_pose(self) -> Pose2D:
        x, y = self.floorplan.cell_center_xy(self._cell)
        return Pose2D(x, y, self._yaw)

    def navigate(self, goal: Cell, avoid_rooms: frozenset[str] = frozenset()) -> GridNavigation:
        return GridNavigation(self, goal, frozenset(avoid_rooms))

    def observe(self, look_at: Cell) -> GridScene:
        vp = self._cell
        if look_at != vp:
            self._yaw = math.atan2(-(look_at[0] - vp[0]), look_at[1] - vp[1])
        return GridScene(self, vp, look_at)

    def close(self) -> None:
        """Nothing to release: the grid backend holds no external resources."""
