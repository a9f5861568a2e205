"""The scene-processing (SP) POMDP: which operator to run on which image region (DESIGN 6).

Paper section 3.2 (the SP level of the hierarchy). One scene is one camera image split into
``R = rows x cols`` regions (default 3 x 3). Spaces:

- states: the target is in region ``r`` (``0 .. R-1``), or not in the scene (``R``); an absorbing
  ``done`` state (``R+1``) follows every terminal action. The target is static.
- actions: ``apply(o, r)`` runs operator ``o`` on region ``r`` (index ``o·R + r``, reward
  ``-cost_units`` of the operator); terminal ``declare(r)`` (``n_ops·R + r``) and ``not-here``
  (``n_ops·R + R``). Rewards are in time units: declaring the right region earns ``reward_found``,
  a right ``not-here`` ``reward_not_here``; a wrong declaration costs ``false_alarm`` and a wrong
  ``not-here`` ``miss`` (both negative: they waste search time at the VS level).
- observations: operator output positive / negative, ``p(pos | r) = tpr`` when the target is in
  the region processed and ``fpr`` otherwise; terminal actions observe nothing.

The policy is solved offline with :func:`pomdp.pbvi.solve_pbvi` and cached per model (the
configuration is frozen and hashable). :func:`vs_to_sp_belief` projects the VS cell belief into
regions; :func:`sp_to_vs_observation` turns the terminal decision into the VS observation.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from functools import lru_cache
from typing import Literal

import numpy as np
import numpy.typing as npt

from pomdp.grid_model import FloatArray
from pomdp.pbvi import AlphaPolicy, solve_pbvi
from pomdp.sensing import OperatorModel, SPSensing
from pomdp.vs_pomdp import VSObservation


@dataclass(frozen=True)
class SPConfig:
    """An SP-POMDP model; rewards are in time units so they compare with operator costs."""

    regions: tuple[int, int] = (3, 3)
    operators: tuple[OperatorModel, ...] = ()
    reward_found: float = 5.0
    reward_not_here: float = 0.5
    false_alarm: float = -5.0
    miss: float = -5.0
    discount: float = 0.95
    max_operator_steps: int = 12  # a scene is abandoned to its best terminal action after this
    n_points_seed: int = 0

    @classmethod
    def from_sensing(cls, sp: SPSensing, **kwargs: float | int) -> SPConfig:
        return cls(regions=sp.regions, operators=sp.operators, **kwargs)  # type: ignore[arg-type]

    @property
    def n_regions(self) -> int:
        return self.regions[0] * self.regions[1]

    @property
    def n_apply(self) -> int:
        return len(self.operators) * self.n_regions


@dataclass(frozen=True)
class SPAction:
    index: int
    kind: Literal["apply", "declare", "not-here"]
    operator: str | None = None
    region: int | None = None

    @property
    def terminal(self) -> bool:
        return self.kind != "apply"


def sp_tensors(cfg: SPConfig) -> tuple[FloatArray, FloatArray, FloatArray]:
    """(T, Z, R) of the SP-POMDP, with the layout of the module docstring."""
    if not cfg.operators:
        raise ValueError("the SP-POMDP needs at least one operator")
    n_r = cfg.n_regions
    n_s = n_r + 2
    done = n_r + 1
    n_a = cfg.n_apply + n_r + 1
    T = np.zeros((n_a, n_s, n_s))
    Z = np.full((n_a, n_s, 2), 0.5)  # z = 0 positive, 1 negative
    R = np.zeros((n_a, n_s))
    T[: cfg.n_apply] = np.eye(n_s)
    T[cfg.n_apply :, :, done] = 1.0
    for o, op in enumerate(cfg.operators):
        for r in range(n_r):
            a = o * n_r + r
            pos = np.full(n_s, op.fpr)
            pos[r] = op.tpr
            pos[done] = 0.5
            Z[a, :, 0] = pos
            Z[a, :, 1] = 1.0 - pos
            R[a, :done] = -op.cost_units
    for r in range(n_r):
        a = cfg.n_apply + r
        R[a, :done] = cfg.false_alarm
        R[a, r] = cfg.reward_found
    R[-1, :done] = cfg.miss
    R[-1, n_r] = cfg.reward_not_here
    return T, Z, R


def _seed_beliefs(n_r: int, rng: np.random.Generator) -> FloatArray:
    """Points typical of scenes: corners, uniform, 'mostly not here', and random draws."""
    n_s = n_r + 2
    rows = [np.eye(n_s)[i] for i in range(n_r + 1)]
    for q in (0.0, 0.3, 0.5, 0.7, 0.8, 0.9, 0.95, 0.99):
        b = np.zeros(n_s)
        b[:n_r] = (1.0 - q) / n_r
        b[n_r] = q
        rows.append(b)
    rand = np.zeros((60, n_s))
    rand[:, : n_r + 1] = rng.dirichlet(np.ones(n_r + 1), size=60)
    return np.vstack([np.array(rows), rand])


def solve_sp(cfg: SPConfig) -> AlphaPolicy:
    """The SP policy of ``cfg``, solved once per model and cached (the step cap is no part
    of the model: it only acts when the policy runs)."""
    return _solve_cached(replace(cfg, max_operator_steps=0))


@lru_cache(maxsize=16)
def _solve_cached(cfg: SPConfig) -> AlphaPolicy:
    T, Z, R = sp_tensors(cfg)
    rng = np.random.default_rng(cfg.n_points_seed)
    # Terminal actions lead to 'done' (value 0), so their rewards are exact alpha vectors: a
    # tight start that spares the solver the slow decay of a -R/(1-γ) bound.
    terminal = np.arange(cfg.n_apply, T.shape[0])
    return solve_pbvi(
        T, Z, R, cfg.discount, rng, _seed_beliefs(cfg.n_regions, rng),
        initial_alphas=(R[terminal], terminal), n_expansions=2, max_points=300, tol=1e-6,
    )  # fmt: skip


class SceneProcessor:
    """Runs the SP policy on one scene: next operator, update with its result, terminal decision."""

    def __init__(self, cfg: SPConfig, initial_belief: npt.ArrayLike) -> None:
        b0 = np.asarray(initial_belief, dtype=np.float64)
        if b0.shape != (cfg.n_regions + 1,) or np.any(b0 < 0) or not b0.sum() > 0:
            raise ValueError(f"initial belief must be {cfg.n_regions + 1} non-negative values")
        self.cfg = cfg
        self.policy = solve_sp(cfg)
        self.T, self.Z, self.R = sp_tensors(cfg)
        self.belief = np.append(b0 / b0.sum(), 0.0)  # the done state
        self.steps = 0
        self.cost_units = 0.0
        self.decision: tuple[int | None, float] | None = None

    def describe(self, index: int) -> SPAction:
        cfg = self.cfg
        n_r = cfg.n_regions
        if index < cfg.n_apply:
            return SPAction(index, "apply", cfg.operators[index // n_r].name, index % n_r)
        if index < cfg.n_apply + n_r:
            return SPAction(index, "declare", None, index - cfg.n_apply)
        return SPAction(index, "not-here")

    @property
    def done(self) -> bool:
        return self.decision is not None

    def next_action(self) -> SPAction:
        """The policy's action at the current belief (a terminal one once the step cap is hit)."""
        values = self.policy.lookahead_values(
            self.T, self.Z, self.R, self.cfg.discount, self.belief
        )
        if self.steps >= self.cfg.max_operator_steps:
            values[: self.cfg.n_apply] = -np.inf
        action = self.describe(int(np.argmax(values)))
        if action.terminal:
            self._decide(action)
        return action

    def update(self, action: SPAction, detected: bool) -> None:
        """Bayes update with an operator's output on its region."""
        if action.terminal:
            self._decide(action)
            return
        z = 0 if detected else 1
        post = self.Z[action.index, :, z] * self.belief
        if post.sum() > 0:
            self.belief = post / post.sum()
        self.steps += 1
        self.cost_units += self.cfg.operators[action.index // self.cfg.n_regions].cost_units

    def _decide(self, action: SPAction) -> None:
        if action.kind == "declare":
            assert action.region is not None
            self.decision = (action.region, float(self.belief[action.region]))
        else:
            self.decision = (None, float(self.belief[self.cfg.n_regions]))

    def result(self) -> tuple[int | None, float]:
        """``(declared region or None for not-here, confidence = its belief)``."""
        if self.decision is None:
            raise RuntimeError("the scene processor has not reached a terminal action")
        return self.decision


def vs_to_sp_belief(
    belief: npt.ArrayLike, region_of_cell: npt.ArrayLike, n_regions: int
) -> FloatArray:
    """Project the VS belief into regions: mass of the cells of each region, then 'not here'.

    ``region_of_cell`` has the belief's shape (flat states or HxW) and holds the region index of
    each cell, ``-1`` for cells outside the scene.
    """
    b = np.asarray(belief, dtype=np.float64).ravel()
    reg = np.asarray(region_of_cell, dtype=np.int64).ravel()
    inside = reg >= 0
    out = np.zeros(n_regions + 1)
    out[:n_regions] = np.bincount(reg[inside], weights=b[inside], minlength=n_regions)[:n_regions]
    out[n_regions] = max(0.0, float(b.sum()) - out[:n_regions].sum())
    total = out.sum()
    return out / total if total > 0 else np.full(n_regions + 1, 1.0 / (n_regions + 1))


def sp_to_vs_observation(
    declared_region: int | None,
    confidence: float,
    region_of_cell: npt.ArrayLike,
    sharpen: bool = False,
) -> VSObservation:
    """The VS observation of an SP decision: ``D`` iff a region was declared.

    With ``sharpen``, a detection keeps only the cells projecting into the declared region as
    its explanation (DESIGN 6's option); otherwise the observation is the paper's binary one.
    """
    if declared_region is None:
        return VSObservation(False, confidence)
    mask = None
    if sharpen:
        mask = np.asarray(region_of_cell, dtype=np.int64).ravel() == declared_region
    return VSObservation(True, confidence, mask)
