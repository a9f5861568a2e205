"""Merging the ASP prior over rooms into the VS belief over cells (paper section 3.5, DESIGN 6).

Every strategy combines the same two things: the POMDP's *evidence-only* belief (the grid belief
updated by observations alone, from uniform) and the current ASP prior over rooms, per-room
probabilities ``p(E_k|D)`` (the Dirichlet mean, summing to one over the rooms; inaccessible rooms
are given zero here whatever they carried) with, for the Dirichlet-weighted baseline, ``α_0``
(the sum of the Dirichlet parameters). ``p(E_k)`` is the evidence belief's room mass
(:meth:`pomdp.grid_model.SearchGrid.room_probs`).

- ``bayesian`` (eq. ``eqn:belief_bayesian``): ``p'(E_k) ∝ p(E_k|D) · p(E_k)``; every cell of room
  ``k`` is scaled by ``p'(E_k) / p(E_k)``, so the distribution inside a room is kept.
- ``none``: the POMDP belief alone.
- ``trust``: ``w · p_asp + (1 − w) · p_pomdp`` per room, ``w = 0.5`` (the earlier work's trust
  factor), cells scaled within rooms as above.
- ``dirichlet``: the same mix with ``w = α_0 / (α_0 + 1)``, trusting the KB more as it holds
  more evidence.

The mission combines once at the start and again at every KB revision, from the evidence-only
belief each time (:meth:`Merger.combine`); between revisions the combined belief is updated by
the same observations as the evidence. So no evidence counts twice and none is lost, whatever the
strategy: a mixing baseline re-mixed into a belief that already held the old prior would pull
the room masses back toward the prior and discard the room-level negative evidence since. For
the Bayesian product the two readings agree: the combined belief is the evidence times the
prior's room factor, and observations commute with that factor.
"""

from __future__ import annotations

from typing import Protocol, get_args

import numpy as np
import numpy.typing as npt

from asppomdp.names import MergeName
from pomdp.grid_model import FloatArray, SearchGrid

MERGER_NAMES: tuple[str, ...] = get_args(MergeName)  # declared once, in asppomdp.names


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

    def combine(
        self, evidence: FloatArray, room_prior: npt.ArrayLike, alpha0: float = 0.0
    ) -> FloatArray:
        """The belief of the evidence-only belief ``evidence`` under ``room_prior``."""
        ...


class BayesianMerger:
    name = "bayesian"

    def __init__(self, grid: SearchGrid) -> None:
        self.grid = grid

    def combine(
        self, evidence: FloatArray, room_prior: npt.ArrayLike, alpha0: float = 0.0
    ) -> FloatArray:
        return merge_bayesian(evidence, room_prior, self.grid)


class NoMerger:
    name = "none"

    def __init__(self, grid: SearchGrid) -> None:
        self.grid = grid

    def combine(
        self, evidence: FloatArray, room_prior: npt.ArrayLike, alpha0: float = 0.0
    ) -> FloatArray:
        return np.asarray(evidence, dtype=np.float64).copy()


class WeightedMerger:
    """The ``trust`` (fixed ``w``) and ``dirichlet`` (``w = α_0/(α_0+1)``) baselines."""

    def __init__(self, grid: SearchGrid, name: str, weight: float = 0.5) -> None:
        self.grid = grid
        self.name = name
        self.weight = weight

    def _w(self, alpha0: float) -> float:
        return self.weight if self.name == "trust" else alpha0 / (alpha0 + 1.0)

    def combine(
        self, evidence: FloatArray, room_prior: npt.ArrayLike, alpha0: float = 0.0
    ) -> FloatArray:
        return merge_weighted(evidence, room_prior, self.grid, self._w(alpha0))


def make_merger(name: str, grid: SearchGrid, trust_weight: float = 0.5) -> Merger:
    """The merger called ``name``: one of :data:`MERGER_NAMES`."""
    if name == "bayesian":
        return BayesianMerger(grid)
    if name == "none":
        return NoMerger(grid)
    if name in ("trust", "dirichlet"):
        return WeightedMerger(grid, name, trust_weight)
    raise ValueError(f"unknown merger {name!r}; choose from {', '.join(MERGER_NAMES)}")
