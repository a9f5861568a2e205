"""The visual-search (VS) POMDP: belief update, entropy reward, information gain and time costs.

Paper section 3.2, DESIGN 6. Spaces:

- states ``s_i``: the (static) target is in state cell ``i`` (a cell of an accessible room);
- actions ``a``: the (target, viewpoint) pairs of :class:`pomdp.visibility.ActionSet`;
- observations ``Z = {D, ¬D}``: target detected or not, with ``p(D|s_j, a)`` from the sensing
  model on Λ(a) and the false-positive rate ``ε`` elsewhere; transitions are the identity.

The belief is a flat vector over the states conditioned on the target existing (see
:mod:`pomdp.grid_model`). Reward (paper): the entropy reduction ``H(B_{t-1}) - H(B_t)``, in nats,
unbounded above by ``ln N`` and possibly negative (a surprising observation raises entropy).
Its expectation over the observation is the mutual information of the binary channel,

    I(a) = h(Σ_j p(D|s_j,a) B(s_j)) − Σ_j h(p(D|s_j,a)) B(s_j)   ∈ [0, ln 2],

with ``h`` the binary entropy; since ``p = ε`` off Λ(a), both sums reduce to sparse products
over Λ(a), which is what makes a decision over every action a pair of sparse mat-vecs.

Time (DESIGN 6): an action costs ``action_units`` (1) plus ``travel_cost`` (0.1) per cell driven;
a question to a human costs ``question_units`` (2).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt
from scipy import sparse

from asppomdp.grid import Cell
from pomdp.grid_model import BoolArray, FloatArray, SearchGrid
from pomdp.sensing import SensingModel
from pomdp.visibility import ActionSet, VSAction, action_set, binary_entropy

_TINY = 1e-300


@dataclass(frozen=True)
class TimeModel:
    """Costs in time units (DESIGN 6)."""

    action_units: float = 1.0
    travel_cost: float = 0.1  # time units per cell driven
    question_units: float = 2.0

    def action_time(self, travel_cells: npt.ArrayLike) -> FloatArray:
        """Time of looking after driving ``travel_cells`` cells (vectorized; ``inf`` stays)."""
        return self.action_units + self.travel_cost * np.asarray(travel_cells, dtype=np.float64)


def entropy(belief: npt.ArrayLike) -> float:
    """Shannon entropy H(B) in nats, 0 ln 0 = 0."""
    b = np.asarray(belief, dtype=np.float64)
    nz = b[b > 0.0]
    return float(-np.sum(nz * np.log(nz)))


def bayes_update(belief: FloatArray, likelihood: FloatArray) -> tuple[FloatArray, bool]:
    """``B'(s) ∝ p(z|s) B(s)``. Returns ``(posterior, ok)``.

    ``ok`` is ``False`` when the observation has probability zero under the belief (possible
    with sensing probabilities of exactly 0 or 1); the belief is then returned unchanged, since a
    belief conditioned on existence cannot absorb it (the existence tracker can).
    """
    post = likelihood * belief
    z = float(post.sum())
    if not z > _TINY or not np.isfinite(z):
        return belief.copy(), False
    post /= z
    return post, True


@dataclass(frozen=True)
class VSObservation:
    """The VS observation made from a scene: detected or not, with the SP level's confidence.

    ``region_states`` (optional) is the boolean state mask of the cells projecting into the image
    region the SP-POMDP declared; when given, a detection is explained only by those cells
    (DESIGN 6's sharpening option).

    ``likelihood`` (optional) is the scene's evidence over all states, up to a constant, as the
    SP-POMDP computed it (:meth:`pomdp.sp_pomdp.SceneProcessor.cell_likelihood`: 1 off the
    scene). When given, the update uses it instead of the binary model, so the decision's
    confidence reaches the VS belief: a 'not here' after little evidence moves it little.
    """

    detected: bool
    confidence: float = 1.0
    region_states: BoolArray | None = None
    likelihood: FloatArray | None = None


class VSPomdp:
    """The VS-POMDP of one grid and sensing model: the context every policy receives."""

    def __init__(
        self,
        grid: SearchGrid,
        sensing: SensingModel,
        time_model: TimeModel | None = None,
        view_distance_cells: tuple[float, float] = (1.0, 2.5),
    ) -> None:
        self.grid = grid
        self.sensing = sensing
        self.time = time_model or TimeModel()
        self.actions: ActionSet = action_set(grid, sensing.camera, sensing.vs, view_distance_cells)
        self.epsilon = sensing.vs.false_positive
        self._h_eps = float(binary_entropy(self.epsilon))
        # views already taken: one image gives one answer, so looking again from the same
        # viewpoint at the same cell teaches nothing and is not offered again
        self.taken = np.zeros(self.actions.n_actions, dtype=bool)

    @property
    def n_states(self) -> int:
        return self.grid.n_states

    def likelihood(self, k: int, obs: VSObservation | bool) -> FloatArray:
        """p(z | s_j, a_k) over all states for observation ``z``."""
        o = obs if isinstance(obs, VSObservation) else VSObservation(bool(obs))
        if o.likelihood is not None:
            return np.asarray(o.likelihood, dtype=np.float64)
        p_d = np.full(self.n_states, self.epsilon)
        view = self.actions.view_states(k)
        p_view = self.actions.p[self.actions.indptr[k] : self.actions.indptr[k + 1]]
        if o.region_states is not None and o.detected:
            p_view = np.where(o.region_states[view], p_view, self.epsilon)
        p_d[view] = p_view
        return p_d if o.detected else 1.0 - p_d

    def update(
        self, belief: FloatArray, k: int, obs: VSObservation | bool
    ) -> tuple[FloatArray, bool]:
        """Bayes update of the belief after action ``k`` and observation ``obs``."""
        return bayes_update(belief, self.likelihood(k, obs))

    def p_detection(self, belief: FloatArray) -> FloatArray:
        """p(D | B, a) for every action (the belief sums to one); for a stack of beliefs (one
        row a target), the sum over the targets."""
        if belief.ndim == 2:
            return np.asarray(sum(self.p_detection(b) for b in belief))
        return np.asarray(self.epsilon * belief.sum() + self.actions.delta_p @ belief)

    def info_gain(self, belief: FloatArray) -> FloatArray:
        """Expected entropy reduction I(a) of every action (module docstring), nats. For a
        stack of beliefs (one row a target, each searched for on its own) it is the sum of the
        targets' gains: one image answers for every target (docs/ARCHITECTURE.md, "Several
        targets")."""
        if belief.ndim == 2:
            return self._joint_gain(belief)
        return self._gain(belief, self.actions.delta_p, self.actions.delta_h)

    def _joint_gain(self, beliefs: FloatArray) -> FloatArray:
        """``Σ_t I_t(a)`` over the rows of ``beliefs``: one sparse product a target and matrix
        (SciPy's product with several vectors is slower), and the entropy of detection from
        float32 logarithms, ``p`` clipped inside (0, 1): the choice needs the gains' order,
        not their last digits (the error is below 1e-6 nats a target). One target's decisions
        keep :func:`binary_entropy` in float64, as their recorded trials were run with it."""
        dp, dh = self.actions.delta_p, self.actions.delta_h
        n = dp.shape[0]
        gain = np.zeros(n)
        both = np.empty(2 * n, dtype=np.float32)  # p_D, then 1 - p_D
        for b in beliefs:
            total = float(b.sum())
            q = dp @ b
            q += self.epsilon * total
            np.clip(q, 1e-30, 1.0 - 1e-7, out=q)
            both[:n] = q
            np.subtract(1.0, both[:n], out=both[n:])
            logs = np.log(both)
            logs *= both  # p ln p, then (1 - p) ln(1 - p)
            h = dh @ b  # the conditional entropy, less h(p_D): minus the gain
            h += self._h_eps * total
            h += logs[:n]
            h += logs[n:]
            np.minimum(h, 0.0, out=h)
            gain -= h
        return gain

    def info_gain_of(self, belief: FloatArray, k: int) -> float:
        """``info_gain(belief)[k]`` alone: one row of each matrix (the same sums, in the same
        order), not every action's."""
        if belief.ndim == 2:
            return float(sum(self.info_gain_of(b, k) for b in belief))
        a = self.actions
        p_row = np.array([_row_dot(a.delta_p, k, belief)])
        return float(self._gain_of(belief, p_row, _row_dot(a.delta_h, k, belief))[0])

    def _gain(
        self, belief: FloatArray, delta_p: sparse.csr_matrix, delta_h: sparse.csr_matrix
    ) -> FloatArray:
        """I(a) over the actions of the rows of ``delta_p`` and ``delta_h``."""
        return self._gain_of(belief, delta_p @ belief, delta_h @ belief)

    def _gain_of(
        self, belief: FloatArray, p_rows: FloatArray, h_rows: FloatArray | float
    ) -> FloatArray:
        """I(a) from the rows' products with ``belief`` (``delta_p @ belief``, ``delta_h @
        belief``)."""
        total = float(belief.sum())
        p_d = self.epsilon * total + p_rows
        cond = self._h_eps * total + h_rows
        return np.maximum(binary_entropy(p_d) - cond, 0.0)

    def action_time_of(self, robot_cell: Cell, k: int) -> float:
        """``action_times(robot_cell)[k]`` alone."""
        if self.taken[k]:
            return math.inf
        flat = self.actions.viewpoint_flat[k : k + 1]
        return float(self.time.action_time(self.actions.travel.distances_from(robot_cell)[flat])[0])

    def action_times(self, robot_cell: Cell) -> FloatArray:
        """Time units of every action from ``robot_cell`` (``inf`` for unreachable viewpoints
        and for views already taken)."""
        t = self.time.action_time(self.actions.travel_cells(robot_cell))
        return np.where(self.taken, np.inf, t) if self.taken.any() else t

    def mark_taken(self, viewpoint: Cell, target_cell: Cell) -> None:
        """Record that the view from ``viewpoint`` at ``target_cell`` was taken."""
        if not self.grid.state_mask[target_cell]:
            return
        k = self.actions.action_at(viewpoint, self.grid.state_index(target_cell))
        if k is not None:
            self.taken[k] = True

    def action(self, k: int) -> VSAction:
        return self.actions.action(k)

    @staticmethod
    def reward(belief_before: FloatArray, belief_after: FloatArray) -> float:
        """The paper's reward: entropy reduction (nats; may be negative)."""
        return entropy(belief_before) - entropy(belief_after)


def _row_dot(m: sparse.csr_matrix, k: int, x: FloatArray) -> float:
    """Row ``k`` of ``m`` times ``x``, summed in the row's order from 0 as SciPy's CSR product
    sums it (so the value is that of ``(m @ x)[k]`` to the bit), without slicing ``m``: a
    slice of a sparse matrix costs ~50 us, the row's few dozen products ~2."""
    lo, hi = int(m.indptr[k]), int(m.indptr[k + 1])
    total = 0.0
    for v, xj in zip(m.data[lo:hi].tolist(), x[m.indices[lo:hi]].tolist()):
        total += v * xj
    return total
