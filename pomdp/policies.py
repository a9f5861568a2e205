"""VS-POMDP action selection behind one interface (DESIGN 6).

Every policy answers ``choose(belief, robot_cell, ctx) -> VSAction`` with ``ctx`` the
:class:`pomdp.vs_pomdp.VSPomdp` of the current grid; make one with :func:`make_policy`. Actions
come from the grid's :class:`~pomdp.visibility.ActionSet`, whose targets are states only (cells of
accessible rooms) and whose viewpoints lie outside inaccessible rooms, so no policy can pick a cell
of an inaccessible room; actions with unreachable viewpoints are never chosen.

- ``info-gain`` (default): maximise the expected entropy reduction per unit of time,
  ``I(a) / (1 + travel_cost · cells driven)``; option ``viewpoints="nearest"`` restricts each
  target to the viewpoint nearest the robot (the paper's one action per cell).
- ``lookahead``: the best ``depth``-step plan (default 2) by expected entropy reduction per
  expected time, expanding the ``branch`` best first actions by the one-step rate at each level,
  both outcomes of each.
- ``heuristic``: the paper's robot baseline, greedy: the nearest cell whose belief is within
  ``tolerance`` (relative) of the highest, looked at from its nearest viewpoint.
- ``greedy``: another reading of "greedy action choices": the look of highest immediate reward
  whatever the drive to it costs, the reward being the expected entropy reduction ``I(a)``
  (``reward="entropy"``, the paper's VS reward; ``info-gain`` divides it by the time) or the
  probability of detecting the target ``Σ_{s∈Λ(a)} p(D|s,a) B(s)`` (``reward="detection"``).
- ``random``: a uniformly drawn target cell, looked at from its nearest viewpoint.

Ties are broken with the one generator handed to :func:`make_policy`.

With several targets the belief is a stack, one row a target not yet decided (each conditioned
on its target existing). ``info-gain`` and ``greedy`` sum the targets' gains (or detection
probabilities) of each look, and ``heuristic`` ranks cells by the highest of the targets'
beliefs; ``lookahead`` expands one target's outcomes and refuses a stack
(:data:`SINGLE_TARGET_POLICIES`).
"""

from __future__ import annotations

from typing import Any, Protocol, get_args

import numpy as np

from asppomdp.grid import Cell
from asppomdp.names import PolicyName
from pomdp.grid_model import FloatArray, IntArray
from pomdp.visibility import VSAction
from pomdp.vs_pomdp import VSPomdp

POLICY_NAMES: tuple[str, ...] = get_args(PolicyName)  # declared once, in asppomdp.settings


# policies that search for one target at a time (a stack of beliefs is refused)
SINGLE_TARGET_POLICIES: tuple[str, ...] = ("lookahead",)


class NoActionError(RuntimeError):
    """No VS action is reachable from the robot's cell (no state left to look at)."""


class Policy(Protocol):
    name: str

    def choose(self, belief: FloatArray, robot_cell: Cell, ctx: VSPomdp) -> VSAction: ...


def _pick_best(score: FloatArray, rng: np.random.Generator, among: IntArray | None = None) -> int:
    """Index of the highest finite score, ties (to 1e-12 relative) broken at random."""
    idx = np.arange(score.size) if among is None else among
    s = score[idx]
    ok = np.isfinite(s)
    if not ok.any():
        raise NoActionError("no reachable VS action")
    idx, s = idx[ok], s[ok]
    best = float(s.max())
    ties = idx[s >= best - 1e-12 * max(1.0, abs(best))]
    return int(ties[0] if ties.size == 1 else rng.choice(ties))


def _rates(
    belief: FloatArray, robot_cell: Cell, ctx: VSPomdp
) -> tuple[FloatArray, FloatArray, FloatArray]:
    gain = ctx.info_gain(belief)
    times = ctx.action_times(robot_cell)
    rate = np.where(np.isfinite(times), gain / times, -np.inf)
    return rate, gain, times


class InfoGainPolicy:
    name = "info-gain"

    def __init__(self, rng: np.random.Generator, viewpoints: str = "all") -> None:
        if viewpoints not in ("all", "nearest"):
            raise ValueError(f"viewpoints must be 'all' or 'nearest', not {viewpoints!r}")
        self.rng = rng
        self.viewpoints = viewpoints

    def choose(self, belief: FloatArray, robot_cell: Cell, ctx: VSPomdp) -> VSAction:
        rate, _, times = _rates(belief, robot_cell, ctx)
        among = None
        if self.viewpoints == "nearest":
            among = ctx.actions.nearest_actions(times)
        return ctx.action(_pick_best(rate, self.rng, among))


class LookaheadPolicy:
    name = "lookahead"

    def __init__(self, rng: np.random.Generator, depth: int = 2, branch: int = 6) -> None:
        if depth < 1 or branch < 1:
            raise ValueError("depth and branch must be at least 1")
        self.rng = rng
        self.depth = depth
        self.branch = branch

    def choose(self, belief: FloatArray, robot_cell: Cell, ctx: VSPomdp) -> VSAction:
        if belief.ndim != 1:
            raise ValueError("the lookahead policy searches for one target at a time")
        k, _, _ = self._plan(belief, robot_cell, ctx, self.depth)
        return ctx.action(k)

    def _plan(
        self, belief: FloatArray, robot_cell: Cell, ctx: VSPomdp, depth: int
    ) -> tuple[int, float, float]:
        """(first action, expected entropy reduction, expected time) of the best plan."""
        rate, gain, times = _rates(belief, robot_cell, ctx)
        if depth == 1:
            k = _pick_best(rate, self.rng)
            return k, float(gain[k]), float(times[k])
        finite = np.flatnonzero(np.isfinite(rate))
        if finite.size == 0:
            raise NoActionError("no reachable VS action")
        n = min(self.branch, finite.size)
        cand = finite[np.argpartition(-rate[finite], n - 1)[:n]]
        p_d = ctx.p_detection(belief)
        plan_rate = np.full(rate.size, -np.inf)
        totals: dict[int, tuple[float, float]] = {}
        for k in cand:
            vr, vc = ctx.actions.viewpoints[k]
            g, t = float(gain[k]), float(times[k])
            for detected, pz in ((True, float(p_d[k])), (False, 1.0 - float(p_d[k]))):
                if pz < 1e-12:
                    continue
                post, ok = ctx.update(belief, int(k), detected)
                if not ok:
                    continue
                _, g2, t2 = self._plan(post, (int(vr), int(vc)), ctx, depth - 1)
                g += pz * g2
                t += pz * t2
            plan_rate[k] = g / t
            totals[int(k)] = (g, t)
        k = _pick_best(plan_rate, self.rng, cand)
        return k, *totals[k]


class HeuristicPolicy:
    name = "heuristic"

    def __init__(self, rng: np.random.Generator, tolerance: float = 0.1) -> None:
        self.rng = rng
        self.tolerance = tolerance

    def choose(self, belief: FloatArray, robot_cell: Cell, ctx: VSPomdp) -> VSAction:
        times = ctx.action_times(robot_cell)
        near = ctx.actions.nearest_actions(times)
        if near.size == 0:
            raise NoActionError("no reachable VS action")
        top = belief if belief.ndim == 1 else belief.max(axis=0)
        b_target = top[ctx.actions.target_states[near]]
        high = near[b_target >= (1.0 - self.tolerance) * b_target.max()]
        return ctx.action(_pick_best(-times, self.rng, high))


class GreedyPolicy:
    name = "greedy"

    def __init__(self, rng: np.random.Generator, reward: str = "entropy") -> None:
        if reward not in ("entropy", "detection"):
            raise ValueError(f"reward must be 'entropy' or 'detection', not {reward!r}")
        self.rng = rng
        self.reward = reward

    def choose(self, belief: FloatArray, robot_cell: Cell, ctx: VSPomdp) -> VSAction:
        times = ctx.action_times(robot_cell)
        gain = ctx.info_gain(belief) if self.reward == "entropy" else ctx.p_detection(belief)
        return ctx.action(_pick_best(np.where(np.isfinite(times), gain, -np.inf), self.rng))


class RandomPolicy:
    name = "random"

    def __init__(self, rng: np.random.Generator) -> None:
        self.rng = rng

    def choose(self, belief: FloatArray, robot_cell: Cell, ctx: VSPomdp) -> VSAction:
        near = ctx.actions.nearest_actions(ctx.action_times(robot_cell))
        if near.size == 0:
            raise NoActionError("no reachable VS action")
        return ctx.action(int(self.rng.choice(near)))


def make_policy(name: str, rng: np.random.Generator, **options: Any) -> Policy:
    """The policy called ``name`` (one of :data:`POLICY_NAMES`) with its options."""
    classes: dict[str, Any] = {
        "info-gain": InfoGainPolicy,
        "lookahead": LookaheadPolicy,
        "heuristic": HeuristicPolicy,
        "greedy": GreedyPolicy,
        "random": RandomPolicy,
    }
    if name not in classes:
        raise ValueError(f"unknown policy {name!r}; choose from {', '.join(POLICY_NAMES)}")
    policy: Policy = classes[name](rng, **options)
    return policy
