"""Shortest paths on an occupancy grid, shared by navigation (robot) and planning (pomdp).

Cells are ``(row, col)`` tuples; ``passable`` is a boolean array of the grid's shape. Moves are
8-connected without cutting corners (a diagonal step needs both orthogonal neighbours free), with
cost 1 for straight and sqrt(2) for diagonal steps, in cells.
"""

from __future__ import annotations

import heapq
import math
from collections.abc import Iterator

import numpy as np
import numpy.typing as npt

Cell = tuple[int, int]

_STEPS: tuple[tuple[int, int, float], ...] = (
    (-1, 0, 1.0),
    (1, 0, 1.0),
    (0, -1, 1.0),
    (0, 1, 1.0),
    (-1, -1, math.sqrt(2.0)),
    (-1, 1, math.sqrt(2.0)),
    (1, -1, math.sqrt(2.0)),
    (1, 1, math.sqrt(2.0)),
)


def neighbours(passable: npt.NDArray[np.bool_], cell: Cell) -> Iterator[tuple[Cell, float]]:
    """Yield the passable neighbours of ``cell`` with the cost of the step to each."""
    rows, cols = passable.shape
    r, c = cell
    for dr, dc, cost in _STEPS:
        nr, nc = r + dr, c + dc
        if not (0 <= nr < rows and 0 <= nc < cols) or not passable[nr, nc]:
            continue
        if dr and dc and not (passable[r + dr, c] and passable[r, c + dc]):
            continue
        yield (nr, nc), cost


def step_edges(
    passable: npt.NDArray[np.bool_],
) -> tuple[npt.NDArray[np.int64], npt.NDArray[np.int64], npt.NDArray[np.float64]]:
    """Every move :func:`neighbours` yields, for all passable cells at once: flat (row-major)
    indices of the cell and its neighbour, and the step's cost; in the order of a loop over
    the cells (row-major) and each one's :func:`neighbours`."""
    p = np.asarray(passable, dtype=bool)
    pad = np.pad(p, 1, constant_values=False)
    rr, cc = np.nonzero(p)
    width = p.shape[1]
    src, dst, cost, order = [], [], [], []
    for k, (dr, dc, c) in enumerate(_STEPS):
        ok = pad[rr + 1 + dr, cc + 1 + dc]
        if dr and dc:
            ok &= pad[rr + 1 + dr, cc + 1] & pad[rr + 1, cc + 1 + dc]
        src.append(rr[ok] * width + cc[ok])
        dst.append((rr[ok] + dr) * width + cc[ok] + dc)
        cost.append(np.full(int(ok.sum()), c))
        order.append(np.full(int(ok.sum()), k))
    s, d, w, step = (np.concatenate(a) for a in (src, dst, cost, order))
    idx = np.lexsort((step, s))
    return s[idx].astype(np.int64), d[idx].astype(np.int64), w[idx].astype(np.float64)


def distance_field(passable: npt.NDArray[np.bool_], start: Cell) -> npt.NDArray[np.float64]:
    """Path length in cells from ``start`` to every cell (``inf`` where unreachable), Dijkstra."""
    dist = np.full(passable.shape, np.inf)
    if not passable[start]:
        return dist
    dist[start] = 0.0
    heap: list[tuple[float, Cell]] = [(0.0, start)]
    while heap:
        d, cell = heapq.heappop(heap)
        if d > dist[cell]:
            continue
        for nxt, cost in neighbours(passable, cell):
            nd = d + cost
            if nd < dist[nxt]:
                dist[nxt] = nd
                heapq.heappush(heap, (nd, nxt))
    return dist


#: Distance fields already computed, by the grid's content and the start: a scenario's
#: validation and every world drawn from it ask for the same one (one per trial of an
#: experiment, ~1.5 ms of Python each). Keyed by the grid's bytes, so a changed grid is a new
#: entry, never a stale one; the arrays are read-only.
_FIELDS: dict[tuple[bytes, tuple[int, ...], Cell], npt.NDArray[np.float64]] = {}
_FIELDS_LIMIT = 64


def shared_distance_field(passable: npt.NDArray[np.bool_], start: Cell) -> npt.NDArray[np.float64]:
    """:func:`distance_field`, computed once per grid and start in a process (read-only)."""
    grid = np.ascontiguousarray(passable, dtype=np.bool_)
    key = (grid.tobytes(), grid.shape, (int(start[0]), int(start[1])))
    field = _FIELDS.get(key)
    if field is None:
        if len(_FIELDS) >= _FIELDS_LIMIT:
            _FIELDS.clear()
        field = distance_field(grid, key[2])
        field.flags.writeable = False
        _FIELDS[key] = field
    return field


def astar(passable: npt.NDArray[np.bool_], start: Cell, goal: Cell) -> list[Cell] | None:
    """Shortest 8-connected path from ``start`` to ``goal`` inclusive, or ``None`` if none."""
    if not (passable[start] and passable[goal]):
        return None

    def h(cell: Cell) -> float:
        dr, dc = abs(cell[0] - goal[0]), abs(cell[1] - goal[1])
        return max(dr, dc) + (math.sqrt(2.0) - 1.0) * min(dr, dc)

    came: dict[Cell, Cell] = {}
    g: dict[Cell, float] = {start: 0.0}
    heap: list[tuple[float, float, Cell]] = [(h(start), 0.0, start)]
    while heap:
        _, d, cell = heapq.heappop(heap)
        if cell == goal:
            path = [cell]
            while cell in came:
                cell = came[cell]
                path.append(cell)
            return path[::-1]
        if d > g[cell]:
            continue
        for nxt, cost in neighbours(passable, cell):
            nd = d + cost
            if nd < g.get(nxt, math.inf):
                g[nxt] = nd
                came[nxt] = cell
                heapq.heappush(heap, (nd + h(nxt), nd, nxt))
    return None
