"""Point-based value iteration (Pineau, Gordon and Thrun 2003) on generic POMDP tensors, numpy.

The offline baseline of the SP level, kept out of the package: no mission runs it. The robot's
SP controller is an online two-step lookahead on the exact scene model
(:meth:`pomdp.sp_pomdp.SceneProcessor.action_values`); :func:`solve_sp` solves the paper's
summary SP-POMDP (:func:`pomdp.sp_pomdp.sp_tensors`) offline, and ``benchmarks/sp_policy.py``
compares the two. A library module of ``benchmarks/``, not a script: import it from a script in
this folder (``from pbvi import solve_sp``).

A POMDP is given as tensors (DESIGN 6 asks for PBVI or Perseus; this is PBVI):

- ``T[a, s, s']``: transition probabilities;
- ``Z[a, s', z]``: observation probabilities after the transition (often written O);
- ``R[a, s]``: expected immediate reward;
- ``discount`` in [0, 1).

The value function is a set of alpha vectors, each tagged with its action; the solver alternates
belief-set expansion by stochastic simulation with exploratory actions (keep, per point, the
successor farthest in L1 from the set) and point-based Bellman backups, vectorized over points,
actions, observations and alpha vectors, until the values at the points change by less than
``tol``. The starting alpha vectors are kept in the set, so the backups are monotone when they
are lower bounds. The value at any belief is a lower bound of the optimum that tightens as points
are added.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from functools import lru_cache

import numpy as np
import numpy.typing as npt

from pomdp.grid_model import FloatArray, IntArray
from pomdp.sp_pomdp import SPConfig, sp_tensors


@dataclass(frozen=True)
class AlphaPolicy:
    """A policy as alpha vectors ``alphas[k]`` (one per row) with their actions ``actions[k]``."""

    alphas: FloatArray
    actions: IntArray

    def value(self, belief: npt.ArrayLike) -> float:
        return float(np.max(self.alphas @ np.asarray(belief, dtype=np.float64)))

    def action(self, belief: npt.ArrayLike) -> int:
        return int(self.actions[int(np.argmax(self.alphas @ np.asarray(belief, dtype=np.float64)))])

    def lookahead_values(
        self, T: FloatArray, Z: FloatArray, R: FloatArray, discount: float, belief: npt.ArrayLike
    ) -> FloatArray:
        """One-step lookahead on the alpha vectors: ``Q(b, a) = b·R_a + γ Σ_z p(z|b,a) V(b_az)``.

        Acting greedily on ``Q`` rather than on the alpha vectors' own actions keeps the policy
        sound at beliefs the point set did not cover: an action that cannot change the belief is
        worth ``-cost + γ V(b)``, never more than stopping.
        """
        b = np.asarray(belief, dtype=np.float64)
        pred = np.einsum("s,ast->at", b, T)  # (A, S')
        joint = pred[:, :, None] * Z  # (A, S', Z): p(s', z | b, a)
        # Σ_z p(z) V(b_az) = Σ_z max_k Σ_s' joint[a, s', z] α_k(s')   (normalisation cancels)
        unnorm = np.einsum("atz,kt->azk", joint, self.alphas)
        future = unnorm.max(axis=2).sum(axis=1)
        return np.asarray(R @ b + discount * future)

    def action_values(self, belief: npt.ArrayLike, n_actions: int) -> FloatArray:
        """Best alpha value per action (``-inf`` for actions with no alpha vector)."""
        v = self.alphas @ np.asarray(belief, dtype=np.float64)
        out = np.full(n_actions, -np.inf)
        np.maximum.at(out, self.actions, v)
        return out


def belief_update(T: FloatArray, Z: FloatArray, belief: FloatArray, a: int, z: int) -> FloatArray:
    """b'(s') ∝ Z[a, s', z] Σ_s T[a, s, s'] b(s); uniform if the observation is impossible."""
    post = Z[a, :, z] * (belief @ T[a])
    total = post.sum()
    if total <= 0.0:
        return np.full(belief.size, 1.0 / belief.size)
    return np.asarray(post / total)


def _check(T: FloatArray, Z: FloatArray, R: FloatArray, discount: float) -> None:
    a, s, s2 = T.shape
    if s != s2 or Z.shape[:2] != (a, s) or R.shape != (a, s):
        raise ValueError(f"inconsistent shapes T{T.shape} Z{Z.shape} R{R.shape}")
    if not 0.0 <= discount < 1.0:
        raise ValueError("discount must lie in [0, 1)")
    if not (np.allclose(T.sum(axis=2), 1.0) and np.allclose(Z.sum(axis=2), 1.0)):
        raise ValueError("rows of T and Z must sum to one")


def expand_beliefs(
    T: FloatArray, Z: FloatArray, points: FloatArray, rng: np.random.Generator
) -> FloatArray:
    """One PBVI expansion: per point, the farthest successor over the actions (sampled)."""
    n_a = T.shape[0]
    new = []
    current = points
    for b in points:
        best, best_d = None, 0.0
        for a in range(n_a):
            s = rng.choice(b.size, p=b)
            s2 = rng.choice(b.size, p=T[a, s])
            z = rng.choice(Z.shape[2], p=Z[a, s2])
            nb = belief_update(T, Z, b, a, z)
            d = float(np.min(np.abs(current - nb).sum(axis=1)))
            if d > best_d:
                best, best_d = nb, d
        if best is not None and best_d > 1e-9:
            new.append(best)
            current = np.vstack([current, best])
    return current


def backup(
    T: FloatArray,
    Z: FloatArray,
    R: FloatArray,
    discount: float,
    points: FloatArray,
    alphas: FloatArray,
    actions: IntArray,
) -> tuple[FloatArray, IntArray]:
    """Point-based Bellman backup at every point; returns the new alphas and their actions.

    As in Perseus (Spaan and Vlassis 2005), a point whose backed-up value would fall below its
    current value keeps its current best alpha, so the values at the points never decrease.
    """
    n_a, n_s, _ = T.shape
    n_z = Z.shape[2]
    n_b = points.shape[0]
    # g[a, z, k, s] = γ Σ_s' T[a,s,s'] Z[a,s',z] α_k(s')
    g = discount * np.einsum("ast,atz,kt->azks", T, Z, alphas, optimize=True)
    k = alphas.shape[0]
    scores = (points @ g.reshape(-1, n_s).T).reshape(n_b, n_a, n_z, k)
    best = scores.argmax(axis=3)  # (B, A, Z)
    a_idx = np.arange(n_a)[None, :, None]
    z_idx = np.arange(n_z)[None, None, :]
    cand = R[None, :, :] + g[a_idx, z_idx, best].sum(axis=2)  # (B, A, S)
    vals = np.einsum("bas,bs->ba", cand, points)
    act = vals.argmax(axis=1)
    new = cand[np.arange(n_b), act]
    new_val = vals[np.arange(n_b), act]
    old_scores = points @ alphas.T
    old_best = old_scores.argmax(axis=1)
    worse = new_val < old_scores[np.arange(n_b), old_best]
    new[worse] = alphas[old_best[worse]]
    act = np.where(worse, actions[old_best], act)
    _, uniq = np.unique(np.round(new, 12), axis=0, return_index=True)
    return new[uniq], act[uniq].astype(np.int64)


def solve_pbvi(
    T: npt.ArrayLike,
    Z: npt.ArrayLike,
    R: npt.ArrayLike,
    discount: float,
    rng: np.random.Generator,
    initial_beliefs: npt.ArrayLike | None = None,
    initial_alphas: tuple[npt.ArrayLike, npt.ArrayLike] | None = None,
    n_expansions: int = 6,
    max_points: int = 400,
    tol: float = 1e-6,
    max_iterations: int = 2000,
) -> AlphaPolicy:
    """Solve a POMDP by PBVI; ``initial_beliefs`` (rows) seed the point set (default uniform).

    ``initial_alphas`` ``(alphas, actions)`` must be lower bounds (values of some policies);
    without them the solver starts from the bound ``min R / (1 - discount)``, which is always
    valid but takes ``log(tol) / log(discount)`` backups to wear off.
    """
    t = np.asarray(T, dtype=np.float64)
    o = np.asarray(Z, dtype=np.float64)
    r = np.asarray(R, dtype=np.float64)
    _check(t, o, r, discount)
    n_s = t.shape[1]
    if initial_beliefs is None:
        points = np.full((1, n_s), 1.0 / n_s)
    else:
        points = np.atleast_2d(np.asarray(initial_beliefs, dtype=np.float64))
    if initial_alphas is None:
        alphas = np.full((1, n_s), r.min() / (1.0 - discount))
        actions = np.zeros(1, dtype=np.int64)
    else:
        alphas = np.atleast_2d(np.asarray(initial_alphas[0], dtype=np.float64))
        actions = np.asarray(initial_alphas[1], dtype=np.int64).ravel()
    # The starting alphas stay in the set: with them every backup is monotone (the set's value
    # never falls below the lower bound it started from, even off the points).
    base_alphas, base_actions = alphas, actions
    for stage in range(n_expansions + 1):
        if stage:
            if points.shape[0] >= max_points:
                break
            points = expand_beliefs(t, o, points, rng)[:max_points]
        prev = np.max(points @ alphas.T, axis=1)
        for _ in range(max_iterations):
            alphas, actions = backup(t, o, r, discount, points, alphas, actions)
            alphas = np.vstack([alphas, base_alphas])
            actions = np.concatenate([actions, base_actions])
            val = np.max(points @ alphas.T, axis=1)
            if np.max(np.abs(val - prev)) < tol:
                break
            prev = val
    return AlphaPolicy(alphas, actions)


def tiger_model(
    listen_cost: float = 1.0,
    penalty: float = 100.0,
    reward: float = 10.0,
    accuracy: float = 0.85,
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """The Tiger problem (Kaelbling, Littman and Cassandra 1998) as (T, Z, R).

    States: tiger-left, tiger-right. Actions: listen, open-left, open-right (opening resets the
    tiger uniformly). Observations: hear-left, hear-right (uninformative after opening).
    """
    T = np.zeros((3, 2, 2))
    T[0] = np.eye(2)
    T[1:] = 0.5
    Z = np.full((3, 2, 2), 0.5)
    Z[0] = [[accuracy, 1 - accuracy], [1 - accuracy, accuracy]]
    R = np.array(
        [[-listen_cost, -listen_cost], [-penalty, reward], [reward, -penalty]], dtype=np.float64
    )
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


def solve_sp(cfg: SPConfig, seed: int = 0) -> AlphaPolicy:
    """The PBVI policy of ``cfg``'s summary SP-POMDP, solved once per model and ``seed`` (of the
    belief points) and cached (the step cap is no part of the model: it only acts when the
    policy runs)."""
    return _solve_cached(replace(cfg, max_operator_steps=0), seed)


@lru_cache(maxsize=16)
def _solve_cached(cfg: SPConfig, seed: int) -> AlphaPolicy:
    T, Z, R = sp_tensors(cfg)
    rng = np.random.default_rng(seed)
    # Terminal actions lead to 'done' (value 0), so their rewards are exact alpha vectors: a
    # tight start that spares the solver the slow decay of a -R/(1-γ) bound.
    terminal = np.arange(cfg.n_apply, T.shape[0])
    return solve_pbvi(
        T, Z, R, cfg.discount, rng, _seed_beliefs(cfg.n_regions, rng),
        initial_alphas=(R[terminal], terminal), n_expansions=2, max_points=300, tol=1e-6,
    )  # fmt: skip
