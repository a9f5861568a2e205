"""Merging the ASP prior over rooms into the VS belief over cells (paper section 3.5, DESIGN 6).

The ASP side hands over per-room probabilities ``p(E_k|D)`` (the Dirichlet mean, summing to one
over the rooms; inaccessible rooms are given zero here whatever they carried) and, for the
Dirichlet-weighted baseline, ``α_0`` (the sum of the Dirichlet parameters). ``p(E_k)`` is the VS
belief's room mass (:meth:`pomdp.grid_model.SearchGrid.room_probs`).

- ``bayesian`` (eq. ``eqn:belief_bayesian``): ``p'(E_k) ∝ p(E_k|D) · p(E_k)``; every cell of room
  ``k`` is scaled by ``p'(E_k) / p(E_k)``, so the distribution inside a room is kept. On a KB
  revision (:meth:`BeliefMerger.remerge`) the factor merged before is divided out first, so no
  evidence counts twice: a room the old factor zeroed stays at zero.
- ``none``: the POMDP belief alone.
- ``trust``: ``w · p_asp + (1 − w) · p_pomdp`` per room, ``w = 0.5`` (the earlier work's trust
  factor), cells scaled within rooms as above.
- ``dirichlet``: the same mix with ``w = α_0 / (α_0 + 1)``, trusting the KB more as it holds
  more evidence.

The mixing baselines are not products, so they have nothing to divide out: a re-merge mixes the
new prior into the current belief, as the earlier heuristic would have.
"""

from __future__ import annotations

from typing import Protocol

import numpy as np
import numpy.typing as npt

from pomdp.grid_model import FloatArray, SearchGrid

MERGER_NAMES = ("bayesian", "none", "trust", "dirichlet")


def _room_prior(room_prior: npt.ArrayLike, grid: SearchGrid) -> FloatArray:
    p = np.asarray(room_prior, dtype=np.float64).copy()
    if p.shape != (grid.n_rooms,):
        raise ValueError(f"room prior needs {grid.n_rooms} values, got shape {p.shape}")
    if np.any(p < 0) or not np.all(np.isfinite(p)):
        raise ValueError("room prior must be finite and non-negative")
    p[~np.array(grid.accessible, dtype=bool)] = 0.0
    return p


def _rescale_rooms(belief: FloatArray, grid: SearchGrid, new_rooms: FloatArray) -> FloatArray:
    """Scale the cells of each room so that room ``k`` carries ``new_rooms[k]`` (normalized)."""
    old = grid.room_probs(belief)
    total = new_rooms.sum()
    if not total > 0:
        return belief.copy()
    target = new_rooms / total
    ratio = np.divide(target, old, out=np.zeros_like(target), where=old > 0)
    out = belief * ratio[grid.state_room]
    s = out.sum()
    return out / s if s > 0 else belief.copy()


def merge_bayesian(belief: FloatArray, room_prior: npt.ArrayLike, grid: SearchGrid) -> FloatArray:
    """Eq. ``eqn:belief_bayesian``; the belief is returned unchanged if the product is all zero."""
    prior = _room_prior(room_prior, grid)
    return _rescale_rooms(belief, grid, prior * grid.room_probs(belief))


def merge_weighted(
    belief: FloatArray, room_prior: npt.ArrayLike, grid: SearchGrid, weight: float
) -> FloatArray:
    """``w · p_asp + (1 − w) · p_pomdp`` per room; cells keep their shares within rooms."""
    prior = _room_prior(room_prior, grid)
    s = prior.sum()
    prior = prior / s if s > 0 else prior
    mixed = weight * prior + (1.0 - weight) * grid.room_probs(belief)
    # a room with prior mass but no belief mass left cannot receive any (no cells to scale)
    return _rescale_rooms(belief, grid, mixed)


class Merger(Protocol):
    name: str

    def merge(
        self, belief: FloatArray, room_prior: npt.ArrayLike, alpha0: float = 0.0
    ) -> FloatArray: ...

    def remerge(
        self, belief: FloatArray, room_prior: npt.ArrayLike, alpha0: float = 0.0
    ) -> FloatArray: ...


class BeliefMerger:
    """Bayesian merging that remembers the ASP factor it merged (so it can divide it out)."""

    name = "bayesian"

    def __init__(self, grid: SearchGrid) -> None:
        self.grid = grid
        self.factor: FloatArray | None = None

    def merge(
        self, belief: FloatArray, room_prior: npt.ArrayLike, alpha0: float = 0.0
    ) -> FloatArray:
        """Merge ``room_prior`` (a first merge, or on top of whatever was merged before)."""
        prior = _room_prior(room_prior, self.grid)
        out = merge_bayesian(belief, prior, self.grid)
        self.factor = prior if self.factor is None else self.factor * prior
        return out

    def unmerge(self, belief: FloatArray) -> FloatArray:
        """Divide the remembered factor out of ``belief`` (rooms it zeroed stay zero)."""
        if self.factor is None:
            return belief.copy()
        f = self.factor
        inv = np.divide(1.0, f, out=np.zeros_like(f), where=f > 0)
        self.factor = None
        return _rescale_rooms(belief, self.grid, inv * self.grid.room_probs(belief))

    def remerge(
        self, belief: FloatArray, room_prior: npt.ArrayLike, alpha0: float = 0.0
    ) -> FloatArray:
        """A KB revision: divide the old ASP factor out, then merge the new one."""
        return self.merge(self.unmerge(belief), room_prior, alpha0)


class NoMerger:
    name = "none"

    def __init__(self, grid: SearchGrid) -> None:
        self.grid = grid

    def merge(
        self, belief: FloatArray, room_prior: npt.ArrayLike, alpha0: float = 0.0
    ) -> FloatArray:
        return belief.copy()

    def remerge(
        self, belief: FloatArray, room_prior: npt.ArrayLike, alpha0: float = 0.0
    ) -> FloatArray:
        return belief.copy()


class WeightedMerger:
    """The ``trust`` (fixed ``w``) and ``dirichlet`` (``w = α_0/(α_0+1)``) baselines."""

    def __init__(self, grid: SearchGrid, name: str, weight: float = 0.5) -> None:
        self.grid = grid
        self.name = name
        self.weight = weight

    def _w(self, alpha0: float) -> float:
        return self.weight if self.name == "trust" else alpha0 / (alpha0 + 1.0)

    def merge(
        self, belief: FloatArray, room_prior: npt.ArrayLike, alpha0: float = 0.0
    ) -> FloatArray:
        return merge_weighted(belief, room_prior, self.grid, self._w(alpha0))

    def remerge(
        self, belief: FloatArray, room_prior: npt.ArrayLike, alpha0: float = 0.0
    ) -> FloatArray:
        return self.merge(belief, room_prior, alpha0)


def make_merger(name: str, grid: SearchGrid, trust_weight: float = 0.5) -> Merger:
    """The merger called ``name``: one of :data:`MERGER_NAMES`."""
    if name == "bayesian":
        return BeliefMerger(grid)
    if name == "none":
        return NoMerger(grid)
    if name in ("trust", "dirichlet"):
        return WeightedMerger(grid, name, trust_weight)
    raise ValueError(f"unknown merger {name!r}; choose from {', '.join(MERGER_NAMES)}")
