"""The VS search's state on one search grid, and its rebasing when the grid changes.

A :class:`SearchState` owns what a mission's search accumulates on its :class:`SearchGrid`:

- ``belief``: the belief the policy searches with (the evidence combined with the ASP prior);
- ``evidence``: the belief updated by observations alone, from uniform (DESIGN 6's merging);
- ``existence``: p(¬E) (paper section 3.4), with the prior part it was last given, so a new
  prior replaces that part and keeps the evidence gathered since (:meth:`merge`); ``watched``,
  p(¬E) as other strategies would have it on the same beliefs (:meth:`track`);
- ``sibling_log_odds``: per state, log-odds evidence that the cell holds a same-class object
  that is not the target (it persists: a sibling seen once explains the next look's hits);
- the VS-POMDP of the grid and the views already taken (one image gives one answer).

When rooms become inaccessible or accessible again (a door found closed, a human's answer, a KB
revision), :meth:`rebase` moves all of it onto the new grid: beliefs are carried cell by cell
and renormalized, the cells of a room that came back start from an even share ``1/N`` (so
combining with a prior, which only rescales rooms, can give them mass), the sibling evidence is
carried as it is, the views taken are marked again, and the merger is rebuilt for the new grid.
"""

from __future__ import annotations

import math
from typing import Literal

import numpy as np
import numpy.typing as npt

from asppomdp.grid import Cell
from pomdp.existence import ExistenceTracker
from pomdp.grid_model import FloatArray, SearchGrid
from pomdp.merging import Merger, make_merger
from pomdp.sensing import SensingModel
from pomdp.vs_pomdp import TimeModel, VSObservation, VSPomdp


class SearchState:
    """Belief, evidence, p(¬E), sibling evidence and views taken on ``grid``, merged by the
    strategy ``merge`` (:func:`pomdp.merging.make_merger`); ``existence="off"`` tracks no
    p(¬E) (it reads 0)."""

    def __init__(
        self,
        grid: SearchGrid,
        sensing: SensingModel,
        time_model: TimeModel,
        merge: str,
        existence: str,
    ) -> None:
        self.sensing = sensing
        self.time_model = time_model
        self.merge_name = merge
        self.existence_mode = existence
        self.grid = grid
        self.vs = VSPomdp(grid, sensing, time_model)
        self.merger: Merger = make_merger(merge, grid)
        self.belief: FloatArray = grid.uniform_belief()
        self.evidence: FloatArray = grid.uniform_belief()
        self.existence = self._new_tracker(existence)
        # p(¬E) as other strategies would track it on the same beliefs (:meth:`track`)
        self.watched: dict[str, ExistenceTracker] = {}
        self._absent_prior: float | None = None
        self.sibling_log_odds: FloatArray = np.zeros(grid.n_states)
        self.views_taken: list[tuple[Cell, Cell]] = []

    @property
    def p_absent(self) -> float:
        return self.p_absent_of(self.existence_mode)

    def p_absent_of(self, existence: str) -> float:
        """p(¬E) as strategy ``existence`` has it: this state's own, one it tracks (:meth:`track`),
        or 0 for ``"off"``."""
        if existence == "off":
            return 0.0
        if existence == self.existence_mode:
            return self.existence.p_absent
        return self.watched[existence].p_absent

    def track(self, existence: str) -> None:
        """Also track p(¬E) as strategy ``existence`` would, from here on the same beliefs
        (existence reads nothing else and nothing reads it but the ending: an experiment
        watches how one mission would have ended under other strategies). Call it before the
        first merge, so the tracker starts where this state's own did."""
        if existence in ("off", self.existence_mode) or existence in self.watched:
            return
        if existence not in ("paper", "exact"):
            raise ValueError(f"unknown existence strategy {existence!r} (paper, exact, off)")
        if self._absent_prior is not None:
            raise RuntimeError("track() after the first merge: the tracker would start late")
        self.watched[existence] = self._new_tracker(existence)

    def _new_tracker(self, existence: str) -> ExistenceTracker:
        """A tracker of strategy ``existence`` from p(¬E) = 0 (the paper's equations for
        ``"off"``, which reads none)."""
        mode: Literal["paper", "exact"] = "exact" if existence == "exact" else "paper"
        return ExistenceTracker(0.0, self.sensing.vs.false_positive, mode)

    def _trackers(self) -> list[ExistenceTracker]:
        own = [] if self.existence_mode == "off" else [self.existence]
        return own + list(self.watched.values())

    # ------------------------------------------------------------------ the grid changes
    def rebase(self, grid: SearchGrid) -> None:
        """Move the state onto ``grid`` (the same plan, other rooms accessible)."""
        old = self.grid
        self.grid = grid
        self.vs = VSPomdp(grid, self.sensing, self.time_model)
        for vp, cell in self.views_taken:
            self.vs.mark_taken(vp, cell)
        reopened = grid.from_map(~old.state_mask & grid.state_mask) > 0
        self.evidence = carry_over(old, grid, self.evidence, reopened)
        self.belief = carry_over(old, grid, self.belief, reopened)
        self.sibling_log_odds = grid.from_map(old.to_map(self.sibling_log_odds))
        self.merger = make_merger(self.merge_name, grid)

    # ------------------------------------------------------------------ the prior changes
    def room_prior(self, dirichlet: npt.ArrayLike) -> FloatArray:
        """The prior over rooms restricted to the accessible ones (even over them if it gives
        them nothing)."""
        p = np.array(dirichlet, dtype=np.float64)
        acc = np.array(self.grid.accessible, dtype=bool)
        p[~acc] = 0.0
        return p / p.sum() if p.sum() > 0 else np.where(acc, 1.0 / max(1, acc.sum()), 0.0)

    def merge(self, dirichlet: npt.ArrayLike, alpha0: float, p_absent: float) -> None:
        """Combine the evidence with a (new) prior: ``dirichlet`` over the plan's rooms, its
        ``alpha0`` and ``p_absent``. Every strategy starts from the evidence-only belief
        (DESIGN 6), so no evidence counts twice and none is lost."""
        self.belief = self.merger.combine(self.evidence, self.room_prior(dirichlet), alpha0)
        self._reprior_absent(p_absent)

    def _reprior_absent(self, new_prior: float) -> None:
        """Swap the prior part of p(¬E), keeping the evidence gathered since (as an odds ratio)."""
        for tracker in self._trackers():
            if self._absent_prior is None:
                tracker.reset(new_prior)
            else:
                evidence = _odds(tracker.p_absent) / max(_odds(self._absent_prior), 1e-300)
                o = _odds(new_prior) * evidence
                tracker.reset(o / (1.0 + o) if math.isfinite(o) else 1.0)
        self._absent_prior = new_prior

    # ------------------------------------------------------------------ a look
    def mark_taken(self, viewpoint: Cell, look_at: Cell) -> None:
        """The view from ``viewpoint`` at ``look_at`` was taken: it is not offered again."""
        self.views_taken.append((viewpoint, look_at))
        self.vs.mark_taken(viewpoint, look_at)

    def nat_value(self, k: int, robot_cell: Cell, belief: FloatArray | None = None) -> float:
        """Time units a nat of information is worth now: look ``k``'s time from
        ``robot_cell`` over its expected information (clipped to [1, 50]); the SP runs an
        operator when what it teaches beats that rate. ``belief``: this state's by default, or
        a stack of several targets' (the information the look brings them all)."""
        gain = self.vs.info_gain_of(self.belief if belief is None else belief, k)
        t = self.vs.action_time_of(robot_cell, k)
        if not np.isfinite(t) or gain <= 1e-9:
            return 50.0
        return float(min(max(t / gain, 1.0), 50.0))

    def observe(self, k: int, obs: VSObservation) -> None:
        """Update p(¬E), the belief and the evidence with action ``k``'s observation."""
        for tracker in self._trackers():
            tracker.observe(self.vs, self.belief, k, obs)
        self.belief, _ = self.vs.update(self.belief, k, obs)
        self.evidence, _ = self.vs.update(self.evidence, k, obs)

    def room_belief(self) -> FloatArray:
        """The belief's mass in each room of the plan (``grid.room_names`` order)."""
        return self.grid.room_probs(self.belief)


def carry_over(
    old: SearchGrid, new: SearchGrid, belief: FloatArray, reopened: npt.NDArray[np.bool_]
) -> FloatArray:
    """``belief`` on ``old`` as a belief on ``new``: cell by cell, the ``reopened`` states at
    ``1/N`` each, renormalized (uniform if nothing is left)."""
    out = new.from_map(old.to_map(belief))
    out[reopened] = 1.0 / new.n_states
    total = float(out.sum())
    return out / total if total > 0 else new.uniform_belief()


def _odds(p: float) -> float:
    return math.inf if p >= 1.0 else p / (1.0 - p)
