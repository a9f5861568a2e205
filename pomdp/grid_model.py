"""The search space of the VS-POMDP: which cells are states, and which room each belongs to.

A :class:`SearchGrid` is built from plain arrays (never from ``robot/`` objects): ``room_index``
(int HxW, ``k`` for a cell of room ``k``, ``-1`` elsewhere), ``opaque`` (bool HxW, cells a camera
ray cannot pass: walls, closed doors), ``passable`` (bool HxW, cells the robot may stand on),
``cell_size_m`` and per-room ``room_names`` and ``accessible`` flags.

States (paper section 3.2, DESIGN 6): the target is in cell ``i`` of an *accessible* room. The
target is static. Beliefs are **flat float vectors over the state cells**, in row-major order of
the grid (``grid.state_cells[i]`` is the ``(row, col)`` of state ``i``); they are conditioned on
the target existing in the domain (the existence probability is tracked apart, see
:mod:`pomdp.existence`). :meth:`SearchGrid.to_map` and :meth:`SearchGrid.from_map` convert to and
from HxW arrays (zero outside the states) for display and for callers that hold maps.
"""

from __future__ import annotations

import hashlib
from collections.abc import Iterable
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np
import numpy.typing as npt

from asppomdp.grid import Cell

FloatArray = npt.NDArray[np.float64]
IntArray = npt.NDArray[np.int64]
BoolArray = npt.NDArray[np.bool_]


@dataclass(frozen=True, eq=False)
class SearchGrid:
    """Immutable grid model of the search; arrays are stored read-only."""

    room_index: IntArray = field(repr=False)
    opaque: BoolArray = field(repr=False)
    passable: BoolArray = field(repr=False)
    cell_size_m: float
    room_names: tuple[str, ...]
    accessible: tuple[bool, ...]

    def __post_init__(self) -> None:
        shape = self.room_index.shape
        if len(shape) != 2 or self.opaque.shape != shape or self.passable.shape != shape:
            raise ValueError("room_index, opaque and passable must be 2-D arrays of one shape")
        if len(self.accessible) != len(self.room_names):
            raise ValueError("accessible needs one flag per room")
        if self.room_index.size and (
            self.room_index.min() < -1 or self.room_index.max() >= len(self.room_names)
        ):
            raise ValueError("room_index values must lie in [-1, number of rooms)")
        if not self.cell_size_m > 0:
            raise ValueError("cell_size_m must be positive")

    @classmethod
    def from_arrays(
        cls,
        room_index: npt.ArrayLike,
        opaque: npt.ArrayLike,
        passable: npt.ArrayLike,
        cell_size_m: float,
        room_names: Iterable[str],
        accessible: Iterable[bool] | None = None,
        inaccessible: Iterable[str] = (),
    ) -> SearchGrid:
        """Copy the arrays (read-only); rooms are accessible unless flagged or named otherwise."""
        names = tuple(room_names)
        acc = [True] * len(names) if accessible is None else [bool(a) for a in accessible]
        for name in inaccessible:
            if name not in names:
                raise ValueError(f"unknown room {name!r}")
            acc[names.index(name)] = False
        ri = np.array(room_index, dtype=np.int64)
        op = np.array(opaque, dtype=bool)
        pa = np.array(passable, dtype=bool)
        for arr in (ri, op, pa):
            arr.setflags(write=False)
        return cls(ri, op, pa, float(cell_size_m), names, tuple(acc))

    def with_accessible(self, accessible: Iterable[bool]) -> SearchGrid:
        """The same grid with other accessibility flags (a door found closed, a human's answer)."""
        return SearchGrid(
            self.room_index,
            self.opaque,
            self.passable,
            self.cell_size_m,
            self.room_names,
            tuple(bool(a) for a in accessible),
        )

    @property
    def shape(self) -> tuple[int, int]:
        return (int(self.room_index.shape[0]), int(self.room_index.shape[1]))

    @property
    def n_rooms(self) -> int:
        return len(self.room_names)

    @cached_property
    def key(self) -> str:
        """A digest of everything that defines the grid: caches of derived models key on it."""
        h = hashlib.sha1()
        for arr in (self.room_index, self.opaque, self.passable):
            h.update(np.ascontiguousarray(arr).tobytes())
            h.update(str(arr.shape).encode())
        h.update(repr((self.cell_size_m, self.room_names, self.accessible)).encode())
        return h.hexdigest()

    @cached_property
    def state_mask(self) -> BoolArray:
        """HxW: cells that are states (cells of accessible rooms)."""
        acc = np.array((*self.accessible, False), dtype=bool)
        mask = acc[self.room_index]  # index -1 reads the trailing False
        mask.setflags(write=False)
        return mask

    @cached_property
    def state_cells(self) -> IntArray:
        """N x 2 array of the ``(row, col)`` of each state, row-major."""
        cells = np.argwhere(self.state_mask).astype(np.int64)
        cells.setflags(write=False)
        return cells

    @cached_property
    def state_of_cell(self) -> IntArray:
        """HxW: the state index of each cell, ``-1`` for cells that are not states."""
        out = np.full(self.shape, -1, dtype=np.int64)
        out[self.state_mask] = np.arange(self.n_states)
        out.setflags(write=False)
        return out

    @cached_property
    def state_room(self) -> IntArray:
        """Room index of each state."""
        rooms = self.room_index[self.state_mask].astype(np.int64)
        rooms.setflags(write=False)
        return rooms

    @property
    def n_states(self) -> int:
        return int(self.state_cells.shape[0])

    def state_index(self, cell: Cell) -> int:
        """The state index of ``cell``; ``ValueError`` if the cell is not a state."""
        k = int(self.state_of_cell[cell])
        if k < 0:
            raise ValueError(f"cell {cell} is not a cell of an accessible room")
        return k

    def cell_of_state(self, state: int) -> Cell:
        r, c = self.state_cells[state]
        return (int(r), int(c))

    def uniform_belief(self) -> FloatArray:
        """The paper's belief without prior knowledge: uniform over the states."""
        if self.n_states == 0:
            return np.zeros(0)
        return np.full(self.n_states, 1.0 / self.n_states)

    def to_map(self, belief: npt.ArrayLike) -> FloatArray:
        """HxW array holding ``belief`` at the state cells and zero elsewhere."""
        out = np.zeros(self.shape)
        out[self.state_mask] = np.asarray(belief, dtype=np.float64)
        return out

    def from_map(self, belief_map: npt.ArrayLike) -> FloatArray:
        """The flat state vector of an HxW map (values off the states are dropped)."""
        arr = np.asarray(belief_map, dtype=np.float64)
        if arr.shape != self.shape:
            raise ValueError(f"belief map has shape {arr.shape}, grid is {self.shape}")
        return arr[self.state_mask].copy()

    def room_probs(self, belief: npt.ArrayLike) -> FloatArray:
        """p(E_k): the belief aggregated per room (zero for inaccessible rooms)."""
        b = np.asarray(belief, dtype=np.float64)
        return np.bincount(self.state_room, weights=b, minlength=self.n_rooms).astype(np.float64)

    def room_of_state(self, state: int) -> str:
        return self.room_names[int(self.state_room[state])]


def room_probs(belief: npt.ArrayLike, grid: SearchGrid) -> FloatArray:
    """p(E_k) per room from a flat belief: :meth:`SearchGrid.room_probs` as a function."""
    return grid.room_probs(belief)
