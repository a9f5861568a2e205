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
- observations: operator output positive / negative; terminal actions observe nothing.

Two models share these spaces. The summary model (:func:`sp_tensors`, tensors ``T, Z, R``) has
``p(pos | r) = tpr`` when the target is in the region processed and ``fpr`` otherwise, and
counts an operator run again on a region as fresh evidence. The exact model, the one that acts,
is :class:`SceneProcessor`'s: each region's non-target state (distractor, other objects,
nothing) is part of the belief, an operator's rate depends on the region's state, distance and
bearing (:meth:`pomdp.sensing.OperatorModel.p_positive`), and each (operator, region) pair
answers once per image. The scene's actions are chosen online, at each decision, by a two-step
expectimax on that exact belief which also values what an operator teaches the VS level
(:meth:`SceneProcessor.action_values`, its loops compiled in :mod:`pomdp.sp_kernels`); no
policy is solved offline. The paper's offline PBVI policy of the summary model is a benchmark
baseline (``benchmarks/pbvi.py``, compared with the lookahead by ``benchmarks/sp_policy.py``).

:func:`vs_to_sp_belief` projects the VS cell belief into regions; :func:`sp_to_vs_observation`
turns the terminal decision into the VS observation.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np
import numpy.typing as npt

from pomdp.grid_model import FloatArray
from pomdp.sensing import REGION_STATES, OperatorModel, SPSensing
from pomdp.sp_kernels import bisect_increments, lookahead_values
from pomdp.vs_pomdp import VSObservation


@dataclass(frozen=True)
class SPConfig:
    """An SP-POMDP model; rewards are in time units so they compare with operator costs."""

    regions: tuple[int, int] = (3, 3)
    operators: tuple[OperatorModel, ...] = ()
    reward_found: float = 5.0
    reward_not_here: float = 2.0
    false_alarm: float = -5.0
    miss: float = -5.0
    discount: float = 0.95  # the summary model's; the online lookahead does not discount
    max_operator_steps: int = 12  # a scene is abandoned to its best terminal action after this
    # time units an operator's information is worth per nat (the VS level's exchange rate)
    info_value: float = 7.0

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


NON_TARGET_STATES = REGION_STATES[1:]  # distractor, other, empty


@dataclass(frozen=True)
class SceneContext:
    """What is known of one scene before any operator runs, region by region.

    ``distance_m[r]``: the distance of what region ``r`` would hold (the belief-weighted mean
    distance of its cells); ``p_state[r]``: the prior over the region's non-target states
    (:data:`NON_TARGET_STATES`: a same-class distractor, only other objects, nothing), given that
    the target is not there; rows sum to one. ``bearing_deg[r]``: the absolute bearing of the
    region's cells from the camera axis (belief-weighted; zeros if not given).
    """

    distance_m: FloatArray
    p_state: FloatArray
    bearing_deg: FloatArray | None = None

    @classmethod
    def uninformed(
        cls, n_regions: int, distance_m: float = 2.0, p_state: tuple[float, float, float] = (
            0.0, 0.4, 0.6)
    ) -> SceneContext:  # fmt: skip
        """The same distance and clutter prior in every region (by default no distractors:
        the model of a scene where nothing else of the target's class can stand)."""
        return cls(np.full(n_regions, distance_m), np.tile(np.asarray(p_state), (n_regions, 1)))


def sibling_probability(
    expected_same: npt.ArrayLike, log_odds: npt.ArrayLike | None = None
) -> FloatArray:
    """Per state cell, the probability that it holds an object of the target's class that is not
    the target: ``1 - exp(-λ)`` for ``λ`` expected such objects (Poisson), moved by ``log_odds``
    of evidence gathered so far (:func:`sibling_evidence`)."""
    lam = np.asarray(expected_same, dtype=np.float64)
    q0 = np.clip(-np.expm1(-lam), 1e-6, 1.0 - 1e-6)
    if log_odds is None:
        return q0
    z = np.log(q0) - np.log1p(-q0) + np.asarray(log_odds, dtype=np.float64)
    return np.asarray(1.0 / (1.0 + np.exp(-z)))


def region_clutter_prior(
    region_of_state: npt.ArrayLike,
    sibling_p: npt.ArrayLike,
    expected_other: npt.ArrayLike,
    n_regions: int,
) -> FloatArray:
    """``p_state`` of :class:`SceneContext` from what each state cell may hold.

    ``sibling_p[s]`` is the probability that cell ``s`` holds an object of the target's class
    that is not the target (:func:`sibling_probability`); ``expected_other[s]`` the expected
    number of objects of other classes there. A region holds a distractor with probability
    ``1 - Π (1 - sibling_p)`` over its cells; failing that, other objects with
    ``1 - exp(-Σ λ_other)`` (Poisson counts).
    """
    reg = np.asarray(region_of_state, dtype=np.int64).ravel()
    inside = reg >= 0
    q = np.clip(np.asarray(sibling_p, float).ravel()[inside], 0.0, 1.0 - 1e-12)
    log_none = np.bincount(reg[inside], np.log1p(-q), n_regions)[:n_regions]
    lam_o = np.bincount(reg[inside], np.asarray(expected_other, float).ravel()[inside], n_regions)
    p_d = -np.expm1(log_none)
    p_o = (1.0 - p_d) * (1.0 - np.exp(-lam_o[:n_regions]))
    return np.stack([p_d, p_o, 1.0 - p_d - p_o], axis=1)


def sibling_evidence(
    region_of_state: npt.ArrayLike, sibling_p: npt.ArrayLike, ratio: npt.ArrayLike
) -> FloatArray:
    """Log-odds increments per state cell from one scene's distractor likelihood ratios.

    ``ratio[r]`` (:meth:`SceneProcessor.distractor_ratio`) moves the probability that region
    ``r`` holds a sibling; the same log-odds increment is given to each of its cells, chosen (by
    bisection) so that the region's ``1 - Π(1 - q)`` becomes its posterior. A sibling is a
    lasting thing: what one image taught about it explains the next image's class-level hits.
    """
    reg = np.asarray(region_of_state, dtype=np.int64).ravel()
    q = np.clip(np.asarray(sibling_p, dtype=np.float64).ravel(), 1e-9, 1.0 - 1e-9)
    lr = np.asarray(ratio, dtype=np.float64)
    moved = np.abs(np.log(np.maximum(lr, 1e-300))) > 1e-12
    cells = np.flatnonzero((reg >= 0) & moved[np.maximum(reg, 0)])
    out = np.zeros(reg.size)
    if cells.size == 0:
        return out
    n_r = lr.size
    r_of = reg[cells]
    logit = np.log(q[cells]) - np.log1p(-q[cells])
    p = -np.expm1(np.bincount(r_of, np.log1p(-q[cells]), n_r))
    odds = lr * p / np.maximum(1.0 - p, 1e-300)
    target = odds / (1.0 + odds)
    # one bisection per region, run side by side: the increment whose 1 - Π(1 - q) hits target
    out[cells] = bisect_increments(r_of, logit, target, n_r, 60)[r_of]
    return out


class SceneProcessor:
    """Runs the SP policy on one scene: next operator, update with its result, terminal decision.

    The belief is exact and factored: the target's region ``t`` (or not in the scene) and, per
    region, its non-target state, independent a priori (:class:`SceneContext`). An operator's
    output on region ``r`` depends on ``r``'s state only (:meth:`OperatorModel.p_positive`), so
    the evidence of region ``r`` is kept as its likelihood under each state, and

        p(t = r | e) ∝ p(t = r) · L_r(target) / M_r,    M_r = Σ_x p_r(x) L_r(x),
        p(t ∉ scene | e) ∝ p(t ∉ scene).

    Each (operator, region) pair runs at most once (one image gives one answer): the controller
    never picks a pair again and :meth:`update` ignores a repeat. The controller is a two-step
    expectimax on this exact model (:meth:`action_values`), computed online at each decision.
    The summary model (:func:`sp_tensors`) is not what acts: it lets an operator run again on
    one region as fresh evidence, so a policy solved on it overrates every belief; its offline
    PBVI policy is the baseline of ``benchmarks/sp_policy.py``.
    """

    def __init__(
        self,
        cfg: SPConfig,
        initial_belief: npt.ArrayLike,
        context: SceneContext | None = None,
        info_value: float | None = None,
    ) -> None:
        b0 = np.asarray(initial_belief, dtype=np.float64)
        n_r = cfg.n_regions
        if b0.shape != (n_r + 1,) or np.any(b0 < 0) or not b0.sum() > 0:
            raise ValueError(f"initial belief must be {n_r + 1} non-negative values")
        ctx = context or SceneContext.uninformed(n_r)
        if ctx.distance_m.shape != (n_r,) or ctx.p_state.shape != (n_r, 3):
            raise ValueError(f"scene context must describe {n_r} regions")
        self.cfg = cfg
        self.context = ctx
        self.info_value = cfg.info_value if info_value is None else float(info_value)
        self.prior = b0 / b0.sum()
        with np.errstate(divide="ignore"):  # a region the prior rules out: -inf, as it stays
            self._log_prior = np.log(self.prior)
        d = ctx.distance_m
        bearing = np.zeros(n_r) if ctx.bearing_deg is None else np.abs(ctx.bearing_deg)
        # rates[o, r, x] for x = target, distractor, other, empty at each region's place
        self._rates = np.array([op.p_positive_states(d, bearing) for op in cfg.operators])
        self._prepare()
        self._log_p = np.log(np.clip(ctx.p_state, 1e-12, 1.0))
        self._log_l = np.zeros((n_r, 4))  # log L_r(x), x over REGION_STATES
        self.applied: dict[tuple[int, int], bool] = {}  # (operator index, region) -> output
        self.steps = 0
        self.cost_units = 0.0
        self.decision: tuple[int | None, float] | None = None
        self._refresh()

    # -- belief
    def _refresh(self) -> None:
        n_r = self.cfg.n_regions
        lm = self._log_p + self._log_l[:, 1:]
        top = lm.max(axis=1, keepdims=True)
        log_m = top[:, 0] + np.log(np.exp(lm - top).sum(axis=1))
        self._w = np.exp(lm - log_m[:, None])  # p(region state | e, target not there)
        log_ratio = self._log_l[:, 0] - log_m
        logs = self._log_prior.copy()
        logs[:n_r] += log_ratio
        logs -= logs.max()
        marg = np.exp(logs)
        self._marginal = marg / marg.sum()
        self._log_m = log_m  # log M_r: the evidence of region r under its non-target states

    @property
    def belief(self) -> FloatArray:
        """The marginal over the target's region, 'not in the scene', and 'done' (always 0)."""
        return np.append(self._marginal, 0.0)

    # -- control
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

    def _prepare(self) -> None:
        """What the controller's lookahead needs of the scene and not of the belief: per apply
        action ``a = o * n_r + r``, its region, p(z | state) and cost."""
        cfg = self.cfg
        n_r, n_o = cfg.n_regions, len(cfg.operators)
        self._reg = np.tile(np.arange(n_r), n_o)
        rt = self._rates[np.repeat(np.arange(n_o), n_r), self._reg]  # (A, 4)
        zs = np.stack([rt, 1.0 - rt], axis=1)  # (A, Z, 4): p(z | state)
        self._PT = np.ascontiguousarray(zs[:, :, 0])
        self._RX = np.ascontiguousarray(zs[:, :, 1:])  # (A, Z, 3)
        self._cost = np.repeat([o.cost_units for o in cfg.operators], n_r).astype(float)
        self._rewards = np.array([cfg.reward_found, cfg.false_alarm, cfg.reward_not_here, cfg.miss])

    def action_values(self) -> FloatArray:
        """Q of every action at the current belief (``-inf`` for pairs already applied).

        Terminal actions are worth their expected reward. ``apply(o, r)`` is worth the
        expectimax over its output and, after it, the best of stopping or one more unapplied
        pair (then stopping): a two-step lookahead on the exact model, so an operator is valued
        for what it can change, e.g. feature matching after colour fired on a region that may
        hold a sibling. Each operator also earns its expected entropy reduction of the scene
        belief (the paper's reward, in nats) times ``info_value`` (time units a nat is worth at
        the VS level), less its cost: what the scene teaches the search counts, not only the
        scene's own decision, so a scene the target is unlikely to be in is still examined
        where its belief mass lies, and no further than the information pays for. The two
        steps are not discounted: costs already charge for time, and discounting a negative
        terminal reward would pay the controller for putting its decision off.

        Only unapplied pairs are expanded (an applied one is worth ``-inf`` and a repeat tells
        nothing), in the compiled loops of :func:`pomdp.sp_kernels.lookahead_values`.
        """
        cfg = self.cfg
        n_r = cfg.n_regions
        n_a = cfg.n_apply
        b = self._marginal
        B, bn = b[:n_r], b[n_r]
        q = np.full(n_a + n_r + 1, -np.inf)
        q[n_a : n_a + n_r] = B * cfg.reward_found + (1 - B) * cfg.false_alarm
        q[-1] = bn * cfg.reward_not_here + (1 - bn) * cfg.miss
        applied = np.zeros(n_a, dtype=bool)
        for o, r in self.applied:
            applied[o * n_r + r] = True
        u = np.flatnonzero(~applied)
        if u.size == 0:
            return q
        second = self.steps + 1 < cfg.max_operator_steps and u.size > 1
        q[u] = lookahead_values(
            u, self._reg, self._PT, self._RX, self._cost, self._w, b, float(self.info_value),
            self._rewards, second,
        )  # fmt: skip
        return q

    def next_action(self) -> SPAction:
        """The controller's action at the current belief (a terminal one once the step cap is
        hit or every pair has run)."""
        values = self.action_values()
        if self.steps >= self.cfg.max_operator_steps:
            values[: self.cfg.n_apply] = -np.inf
        # Plans tie ("a then b" is worth "b then a"; regions alike are worth the same) and the
        # first maximum as computed, rounding included, goes: tie rules that look further
        # (cheapest first, most informative first, last index) measured no better.
        action = self.describe(int(np.argmax(values)))
        if action.terminal:
            self._decide(action)
        return action

    def stop(self) -> SPAction:
        """Decide now: the best terminal action at the current belief (a joint scene's
        controller ends the scene for every target at once, :class:`bt.scene.JointScene`)."""
        values = self.action_values()
        values[: self.cfg.n_apply] = -np.inf
        action = self.describe(int(np.argmax(values)))
        self._decide(action)
        return action

    def update(self, action: SPAction, detected: bool) -> None:
        """Exact update with an operator's output on its region; a repeat tells nothing."""
        if action.terminal:
            self._decide(action)
            return
        n_r = self.cfg.n_regions
        o, r = divmod(action.index, n_r)
        if (o, r) in self.applied:
            return
        self.applied[(o, r)] = bool(detected)
        p = self._rates[o, r]
        with np.errstate(divide="ignore"):
            self._log_l[r] += np.log(p if detected else 1.0 - p)
        self._refresh()
        self.steps += 1
        self.cost_units += self.cfg.operators[o].cost_units

    def _decide(self, action: SPAction) -> None:
        if action.kind == "declare":
            assert action.region is not None
            self.decision = (action.region, float(self._marginal[action.region]))
        else:
            self.decision = (None, float(self._marginal[self.cfg.n_regions]))

    def result(self) -> tuple[int | None, float]:
        """``(declared region or None for not-here, confidence = its belief)``."""
        if self.decision is None:
            raise RuntimeError("the scene processor has not reached a terminal action")
        return self.decision

    def distractor_ratio(self) -> FloatArray:
        """Per region, the scene's likelihood ratio for 'holds a sibling' against 'holds no
        sibling' (given the target is not there): 1 where no operator ran."""
        p = self.context.p_state
        ll = np.exp(self._log_l[:, 1:] - self._log_l[:, 1:].max(axis=1, keepdims=True))
        rest = p[:, 1] + p[:, 2]
        den = np.where(
            rest > 0, (p[:, 1] * ll[:, 1] + p[:, 2] * ll[:, 2]) / np.maximum(rest, 1e-300), ll[:, 1]
        )
        with np.errstate(divide="ignore", invalid="ignore"):
            ratio = np.where(den > 0, ll[:, 0] / den, 1.0)
        return np.asarray(ratio)

    def cell_likelihood(
        self,
        region_of_cell: npt.ArrayLike,
        distance_m: npt.ArrayLike,
        bearing_deg: npt.ArrayLike | None = None,
    ) -> FloatArray:
        """The scene's evidence as a likelihood over VS cells, up to a constant.

        A cell outside the scene gets 1 (the evidence as if the target were not in the scene);
        a cell of region ``r`` at distance ``d`` (and its bearing) gets ``L_r(target; d) / M_r``:
        the operators' outputs on ``r`` if the target stood in that cell, over the same outputs
        explained by the region's other states. No operator on ``r`` leaves its cells at 1: an
        unexamined region teaches nothing, so a 'not here' after little evidence is a weak
        negative.
        """
        reg = np.asarray(region_of_cell, dtype=np.int64).ravel()
        d = np.asarray(distance_m, dtype=np.float64).ravel()
        th = np.zeros(reg.size) if bearing_deg is None else np.asarray(bearing_deg, float).ravel()
        log_t = np.zeros(reg.size)  # log L_r(target at each cell's distance and bearing)
        for (o, r), z in self.applied.items():
            cells = reg == r
            pt = self.cfg.operators[o].p_positive("target", d[cells], th[cells])
            with np.errstate(divide="ignore"):
                log_t[cells] += np.log(pt if z else 1.0 - pt)
        out = np.ones(reg.size)
        inside = reg >= 0
        out[inside] = np.exp(np.clip(log_t[inside] - self._log_m[reg[inside]], -700.0, 700.0))
        return out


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
