"""Viewpoints, viewed sets Λ(a) and the VS action set, precomputed once per grid.

Action space (DESIGN 6): ``a_i`` drives to a viewpoint of state cell ``i`` and looks at it. A
viewpoint is a passable cell outside inaccessible rooms, at ``view_distance_cells`` (default 1 to
2.5 cells) from ``i`` with a clear line of sight; the camera heading points at ``i``. Every
(target, viewpoint) pair is one entry of :class:`ActionSet`; policies choose among them (the
travel cost makes the nearest viewpoint preferred), and :meth:`ActionSet.nearest_actions` gives the
paper's one-action-per-cell view, the viewpoint nearest the robot.

Λ(a): the cells whose centres lie within the horizontal field of view and range of the camera
at the viewpoint's centre and whose ray from it crosses no opaque cell (walls, closed doors; the
map's outside counts as opaque). Rays are sampled every 0.1 cell. Headings and bearings are in
the ``map`` frame (REP 103): radians counter-clockwise from east (+col), north being -row;
a positive bearing is to the camera's left.

The action set stores, per action, the states in Λ(a) with their distance, bearing and
detection probability :meth:`pomdp.sensing.VSSensing.p_detect`, as sparse rows, so that the
observation model over all actions is two sparse matrices (see :mod:`pomdp.vs_pomdp`).
"""

from __future__ import annotations

import functools
import math
from collections import OrderedDict
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt
from scipy import sparse
from scipy.sparse import csgraph

from asppomdp.grid import Cell, step_edges
from pomdp.grid_model import BoolArray, FloatArray, IntArray, SearchGrid
from pomdp.sensing import CameraModel, VSSensing

_RAY_STEP_CELLS = 0.1


@dataclass(frozen=True)
class VSAction:
    """One VS action: drive to ``viewpoint_cell``, face ``heading_rad``, look at ``target_cell``."""

    index: int
    target_cell: Cell
    viewpoint_cell: Cell
    heading_rad: float
    target_state: int


def _clamp(i: IntArray, top: int) -> IntArray:
    """``i`` clipped to ``0..top`` (np.clip's checks cost more than the work on a view)."""
    return np.minimum(np.maximum(i, 0), top)


def binary_entropy(p: npt.ArrayLike) -> FloatArray:
    """h(p) = -p ln p - (1-p) ln(1-p) in nats, with 0 ln 0 = 0; range [0, ln 2]."""
    q = np.minimum(np.maximum(np.asarray(p, dtype=np.float64), 0.0), 1.0)
    with np.errstate(divide="ignore", invalid="ignore"):
        a = np.where(q > 0.0, -q * np.log(q), 0.0)
        b = np.where(q < 1.0, -(1.0 - q) * np.log1p(-q), 0.0)
    return np.asarray(a + b, dtype=np.float64)


@functools.lru_cache(maxsize=8)
def _ray_offsets(range_cells: float) -> tuple[IntArray, IntArray, FloatArray, FloatArray]:
    """Cell offsets within range, the cells each ray crosses, distances (cells) and angles.

    A ray is sampled every :data:`_RAY_STEP_CELLS`; ``crossed[m]`` lists each cell its samples
    fall in once, padded with the viewpoint's own offset (0, 0) (as is the endpoint, which is
    no obstacle to itself), so an ``any`` over a row tells whether the ray is blocked. Cached
    per range; the arrays are read-only."""
    r = math.floor(range_cells)
    dr, dc = np.mgrid[-r : r + 1, -r : r + 1]
    dist = np.hypot(dr, dc)
    keep = (dist > 0) & (dist <= range_cells + 1e-9)
    offs = np.stack([dr[keep], dc[keep]], axis=1).astype(np.int64)
    dist = dist[keep]
    n_samples = max(2, math.ceil(range_cells / _RAY_STEP_CELLS))
    t = (np.arange(1, n_samples) / n_samples)[None, :, None]
    pts = 0.5 + t * offs[:, None, :].astype(np.float64)  # from the viewpoint's centre
    crossed = np.floor(pts).astype(np.int64)
    # the endpoints are not obstacles to themselves: send them to (0, 0), the viewpoint
    is_end = np.all(crossed == offs[:, None, :], axis=2)
    crossed[is_end] = 0
    # each crossed cell once per ray: ~80 samples a ray at the VS range, ~10 distinct cells
    side = 2 * r + 1
    codes = np.sort((crossed[..., 0] + r) * side + (crossed[..., 1] + r), axis=1)
    dup = np.zeros(codes.shape, dtype=bool)
    dup[:, 1:] = codes[:, 1:] == codes[:, :-1]
    width = int((~dup).sum(axis=1).max())
    first = np.argsort(dup, axis=1, kind="stable")[:, :width]  # the distinct codes first
    codes = np.where(
        np.take_along_axis(dup, first, 1), r * side + r, np.take_along_axis(codes, first, 1)
    )
    crossed = np.stack([codes // side - r, codes % side - r], axis=2)
    angle = np.arctan2(-offs[:, 0], offs[:, 1]).astype(np.float64)
    dist = dist.astype(np.float64)
    for a in (offs, crossed, dist, angle):
        a.setflags(write=False)
    return offs, crossed, dist, angle


def _wrap(angle: FloatArray) -> FloatArray:
    return np.asarray((angle + np.pi) % (2.0 * np.pi) - np.pi, dtype=np.float64)


class TravelGraph:
    """Shortest driving distances in cells on ``passable``, as :func:`asppomdp.grid.distance_field`.

    The graph is built with :func:`asppomdp.grid.step_edges` (8-connected, no corner cutting) and
    searched with scipy's Dijkstra; fields are cached per start cell.
    """

    def __init__(self, passable: BoolArray, cache_size: int = 512) -> None:
        self.shape = passable.shape
        self.passable = passable
        rows, cols, costs = step_edges(passable)
        n = passable.size
        self._graph = sparse.csr_matrix((costs, (rows, cols)), shape=(n, n))
        self._cache: OrderedDict[int, FloatArray] = OrderedDict()
        self._cache_size = cache_size

    def distances_from(self, cell: Cell) -> FloatArray:
        """Flat (row-major) distances in cells from ``cell``; ``inf`` where unreachable."""
        flat = cell[0] * self.shape[1] + cell[1]
        hit = self._cache.get(flat)
        if hit is not None:
            self._cache.move_to_end(flat)
            return hit
        if not self.passable[cell]:
            d = np.full(self.passable.size, np.inf)
        else:
            d = np.asarray(csgraph.dijkstra(self._graph, indices=flat), dtype=np.float64)
        d.setflags(write=False)
        self._cache[flat] = d
        if len(self._cache) > self._cache_size:
            self._cache.popitem(last=False)
        return d


class ActionSet:
    """All VS actions of a grid with their viewed sets and detection probabilities."""

    def __init__(
        self,
        grid: SearchGrid,
        camera: CameraModel,
        vs: VSSensing,
        view_distance_cells: tuple[float, float] = (1.0, 2.5),
    ) -> None:
        self.grid = grid
        self.epsilon = vs.false_positive
        self._regions_memo: dict[tuple[int, tuple[int, int], CameraModel | None], IntArray] = {}
        s = grid.cell_size_m
        range_cells = camera.range_m / s
        offs, crossed, odist, oang = _ray_offsets(range_cells)
        w = grid.shape[1]
        pad = math.floor(range_cells) + 1
        opaque_pad = np.pad(grid.opaque, pad, constant_values=True)
        state_pad = np.pad(grid.state_of_cell, pad, constant_values=-1)

        inacc = np.array([not a for a in grid.accessible] + [False])[grid.room_index]
        vp_cells = np.argwhere(grid.passable & ~inacc)
        vr = vp_cells[:, 0:1] + pad
        vc = vp_cells[:, 1:2] + pad
        # seen[v, m]: offset m from viewpoint v is a state whose ray crosses no opaque cell;
        # rays are traced only to the offsets that are states (not opaque themselves)
        end_r, end_c = vr + offs[None, :, 0], vc + offs[None, :, 1]
        target_state = state_pad[end_r, end_c]
        cand_v, cand_m = np.nonzero((target_state >= 0) & ~opaque_pad[end_r, end_c])
        wp = opaque_pad.shape[1]
        crossed_flat = crossed[:, :, 0] * wp + crossed[:, :, 1]
        base = (vr * wp + vc)[:, 0]
        blocked = opaque_pad.ravel()[base[cand_v, None] + crossed_flat[cand_m]].any(axis=1)
        seen_v, seen_m = cand_v[~blocked], cand_m[~blocked]  # row-major, as np.nonzero
        seen_state = np.zeros(target_state.shape, dtype=bool)
        seen_state[seen_v, seen_m] = True

        lo, hi = view_distance_cells
        hi = min(hi, range_cells)
        band = (odist >= lo - 1e-9) & (odist <= hi + 1e-9)
        pv, pm = np.nonzero(seen_state & band[None, :])
        heading = oang[pm]
        half_fov = math.radians(camera.horizontal_fov_deg) / 2.0 + 1e-9
        self.half_fov_rad = half_fov
        self.range_m = camera.range_m
        # Λ(a) of each action: the offsets within the field of view of its heading (a table
        # over heading and offset, in offset order) that its viewpoint sees; the pairs come
        # row-major, as np.nonzero of an (action, offset) mask gives them
        turn = _wrap(oang[None, :] - oang[:, None])  # turn[h, m]: bearing of m facing h
        fov_h, fov_m = np.nonzero(np.abs(turn) <= half_fov)
        fov_ptr = np.concatenate([[0], np.cumsum(np.bincount(fov_h, minlength=oang.size))])
        counts = fov_ptr[pm + 1] - fov_ptr[pm]
        rows = np.repeat(np.arange(pv.size), counts)
        first = np.concatenate([[0], np.cumsum(counts)[:-1]])
        cols = fov_m[fov_ptr[pm][rows] + np.arange(rows.size) - first[rows]]
        keep = seen_state[pv[rows], cols]
        rows_i, cols_m = rows[keep], cols[keep]

        self.n_actions = int(pv.size)
        self.target_states = target_state[pv, pm].astype(np.int64)
        self.viewpoints = vp_cells[pv].astype(np.int64)  # (n_actions, 2)
        self.viewpoint_flat = self.viewpoints[:, 0] * w + self.viewpoints[:, 1]
        self.headings = heading
        self.indptr = np.concatenate(
            [[0], np.cumsum(np.bincount(rows_i, minlength=self.n_actions))]
        )
        self.cols = target_state[pv[rows_i], cols_m].astype(np.int64)
        self.distance_m = odist[cols_m] * s
        self.bearing_rad = turn[pm[rows_i], cols_m]
        self.p = vs.p_detect(self.distance_m, self.bearing_rad)
        n = grid.n_states
        shape = (self.n_actions, n)
        # p(D|s_j,a) - ε on Λ(a) (ε elsewhere), and h(p) - h(ε): see pomdp.vs_pomdp
        self.delta_p = sparse.csr_matrix(
            (self.p - self.epsilon, self.cols.copy(), self.indptr.copy()), shape=shape
        )
        self.delta_h = sparse.csr_matrix(
            (
                binary_entropy(self.p) - binary_entropy(self.epsilon),
                self.cols.copy(),
                self.indptr.copy(),
            ),
            shape=shape,
        )
        self.travel = TravelGraph(np.asarray(grid.passable))

    def action(self, k: int) -> VSAction:
        t = int(self.target_states[k])
        vr, vc = self.viewpoints[k]
        return VSAction(
            k, self.grid.cell_of_state(t), (int(vr), int(vc)), float(self.headings[k]), t
        )

    def view_states(self, k: int) -> IntArray:
        """State indices of Λ(a_k)."""
        return self.cols[self.indptr[k] : self.indptr[k + 1]]

    def p_detect_states(self, k: int) -> FloatArray:
        """p(D|s_j, a_k) over all states: the model's value on Λ(a_k), zero elsewhere."""
        out = np.zeros(self.grid.n_states)
        out[self.view_states(k)] = self.p[self.indptr[k] : self.indptr[k + 1]]
        return out

    def p_detect_map(self, k: int) -> FloatArray:
        """HxW map of p(D|s_j, a_k), zero outside Λ(a_k) (and off the states)."""
        return self.grid.to_map(self.p_detect_states(k))

    def view_mask(self, k: int) -> BoolArray:
        """Boolean state vector of Λ(a_k)."""
        m = np.zeros(self.grid.n_states, dtype=bool)
        m[self.view_states(k)] = True
        return m

    def travel_cells(self, robot_cell: Cell) -> FloatArray:
        """Driving distance in cells from the robot to each action's viewpoint (``inf`` if none)."""
        return self.travel.distances_from(robot_cell)[self.viewpoint_flat]

    def nearest_actions(self, travel_cells: FloatArray) -> IntArray:
        """Per target state with a reachable viewpoint, the action whose viewpoint is nearest."""
        ok = np.isfinite(travel_cells)
        idx = np.flatnonzero(ok)
        order = idx[np.lexsort((travel_cells[idx], self.target_states[idx]))]
        first = np.ones(order.size, dtype=bool)
        first[1:] = self.target_states[order[1:]] != self.target_states[order[:-1]]
        return order[first]

    def actions_for_target(self, state: int) -> IntArray:
        return np.flatnonzero(self.target_states == state)

    @functools.cached_property
    def _view_keys(self) -> tuple[IntArray, IntArray]:
        """Each action's (viewpoint, target state) as one sorted key, and the action of each."""
        keys = self.viewpoint_flat * self.grid.n_states + self.target_states
        order = np.argsort(keys, kind="stable")
        return keys[order], order

    def action_at(self, viewpoint: Cell, state: int) -> int | None:
        """The action looking from ``viewpoint`` at state ``state``, or None (no such view: a
        blocked line of sight, a cell out of range). There is at most one: an action is one
        (viewpoint, offset) pair, and an offset from a viewpoint is one cell."""
        if not 0 <= state < self.grid.n_states:
            return None
        keys, order = self._view_keys
        key = (int(viewpoint[0]) * self.grid.shape[1] + int(viewpoint[1])) * self.grid.n_states
        key += state
        i = int(np.searchsorted(keys, key))
        return int(order[i]) if i < keys.size and keys[i] == key else None

    def region_of_states(
        self, k: int, regions: tuple[int, int], camera: CameraModel | None = None
    ) -> IntArray:
        """The image region (row-major, ``rows x cols``) of each state in Λ(a_k), else ``-1``.

        With ``camera``, each cell centre (raised to the camera's ``object_height_m``) is
        projected through its pitched pinhole, as a rendered image would place it (the camera
        stands at the viewpoint's centre facing the action's heading; positive bearing is to the
        left). Without, columns split the field of view by bearing and rows the range by
        distance (the bottom row nearest). Cells of Λ(a_k) that project off the image keep the
        nearest region: Λ(a_k) is what the sensing model calls in view.
        """
        lo, hi = self.indptr[k], self.indptr[k + 1]
        out = np.full(self.grid.n_states, -1, dtype=np.int64)
        out[self.cols[lo:hi]] = self._view_regions(k, regions, camera)
        return out

    def _view_regions(
        self, k: int, regions: tuple[int, int], camera: CameraModel | None
    ) -> IntArray:
        """:meth:`region_of_states` of Λ(a_k)'s states, in their order; computed once per
        action (an action set serves every mission on its grid), read-only."""
        key = (k, regions, camera)
        hit = self._regions_memo.get(key)
        if hit is not None:
            return hit
        rows, cols = regions
        lo, hi = self.indptr[k], self.indptr[k + 1]
        bearing, dist = self.bearing_rad[lo:hi], self.distance_m[lo:hi]
        if camera is not None:
            u, v = camera.pixel_of(dist * np.cos(bearing), dist * np.sin(bearing))
            u = np.nan_to_num(u, nan=camera.width_px / 2)
            v = np.nan_to_num(v, nan=camera.height_px - 1)
            col = _clamp((u * cols / camera.width_px).astype(np.int64), cols - 1)
            row = _clamp((v * rows / camera.height_px).astype(np.int64), rows - 1)
        else:
            fov = 2.0 * self.half_fov_rad
            col = _clamp(((fov / 2 - bearing) / fov * cols).astype(np.int64), cols - 1)
            row = rows - 1 - _clamp((dist / self.range_m * rows).astype(np.int64), rows - 1)
        found = np.asarray(row * cols + col, dtype=np.int64)
        found.flags.writeable = False
        self._regions_memo[key] = found
        return found


_CACHE: OrderedDict[tuple[object, ...], ActionSet] = OrderedDict()


def action_set(
    grid: SearchGrid,
    camera: CameraModel,
    vs: VSSensing,
    view_distance_cells: tuple[float, float] = (1.0, 2.5),
) -> ActionSet:
    """The cached :class:`ActionSet` of a grid and sensing model (built on first use)."""
    key = (grid.key, camera, vs, view_distance_cells)
    hit = _CACHE.get(key)
    if hit is None:
        hit = ActionSet(grid, camera, vs, view_distance_cells)
        _CACHE[key] = hit
        if len(_CACHE) > 8:
            _CACHE.popitem(last=False)
    return hit


def p_detect_map(actions: ActionSet, action: VSAction | int) -> FloatArray:
    """HxW map of ``p(D|s_j, a)`` for one action, zero outside Λ(a) (and off the states)."""
    k = action if isinstance(action, int) else action.index
    return actions.p_detect_map(k)
