"""Compiled loops of the SP controller (numba): the two-step lookahead and the sibling bisection.

:meth:`pomdp.sp_pomdp.SceneProcessor.action_values` and :func:`pomdp.sp_pomdp.sibling_evidence`
say what is computed; these loops compute it element by element. They replaced NumPy forms that
built arrays of ``(first action, output, second action, output)`` and ran 60 bisection rounds
through ``bincount``, whose time went mostly on NumPy's per-call overhead for arrays of a few
thousand elements (the values agree to 1e-14). Compiled once per machine (``cache=True``).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from pomdp.grid_model import FloatArray, IntArray


@njit(cache=True, inline="always")
def _h(p: float) -> float:
    """``-p ln p``, 0 at 0 and below (rounding)."""
    return -p * math.log(p) if p > 0.0 else 0.0


@njit(cache=True, inline="always")
def _terminal(
    region_max: float, none: float, found: float, alarm: float, here: float, miss: float
) -> float:
    """The best terminal value: declare the likeliest region or say 'not here'."""
    declare = region_max * (found - alarm) + alarm
    not_here = none * (here - miss) + miss
    return declare if declare > not_here else not_here


@njit(cache=True, inline="always")
def _outside(r1: int, r2: int, i0: int, i1: int, t0: float, t1: float, t2: float) -> float:
    """The largest region belief outside regions ``r1`` and ``r2``, from the three largest
    ``t0 >= t1 >= t2`` (0 where there are fewer regions), at regions ``i0`` and ``i1``."""
    if r1 != i0 and r2 != i0:
        return t0
    other = r2 if r1 == i0 else r1
    return t2 if other == i1 else t1


@njit(cache=True)
def lookahead_values(
    u: IntArray,
    reg: IntArray,
    PT: FloatArray,
    RX: FloatArray,
    cost: FloatArray,
    w: FloatArray,
    marginal: FloatArray,
    kappa: float,
    rewards: FloatArray,
    second: bool,
) -> FloatArray:
    """Q of each unapplied pair ``a = u[i]`` (region ``reg[a]``, ``PT[a, z]`` = p(z | target
    there), ``RX[a, z, x]`` = p(z | non-target state x)) at the scene belief ``marginal``
    (regions, then 'not in the scene'); ``w[r, x]`` the region's non-target state belief;
    ``rewards`` = (found, false alarm, not here, miss). ``second``: expand one more unapplied
    pair after the first."""
    found, alarm, here, miss = rewards[0], rewards[1], rewards[2], rewards[3]
    n_u = u.size
    n_r = marginal.size - 1
    bn = marginal[n_r]
    # the three largest region beliefs, for the largest outside the regions a plan looks at
    i0, i1 = -1, -1
    t0 = t1 = t2 = 0.0
    for k in range(n_r):
        if i0 < 0 or marginal[k] > t0:
            i0, t0 = k, marginal[k]
    for k in range(n_r):
        if k != i0 and (i1 < 0 or marginal[k] > t1):
            i1, t1 = k, marginal[k]
    for k in range(n_r):
        if k != i0 and k != i1 and marginal[k] > t2:
            t2 = marginal[k]
    hb = np.empty(n_r + 1)
    H0 = 0.0
    for k in range(n_r + 1):
        hb[k] = _h(marginal[k])
        H0 += hb[k]
    S = np.empty((n_u, 2))
    scale1 = np.empty((n_u, 2))
    b1 = np.empty((n_u, 2))
    H1 = np.empty((n_u, 2))
    P1 = np.empty((n_u, 2))
    T1 = np.empty((n_u, 2))
    for i in range(n_u):
        a = u[i]
        r = reg[a]
        Br = marginal[r]
        rest = _outside(r, r, i0, i1, t0, t1, t2)
        for z in range(2):
            s = RX[a, z, 0] * w[r, 0] + RX[a, z, 1] * w[r, 1] + RX[a, z, 2] * w[r, 2]
            s = max(s, 1e-12)
            S[i, z] = s
            F1 = PT[a, z] / s
            sc = 1.0 + Br * (F1 - 1.0)
            scale1[i, z] = sc
            P1[i, z] = Br * PT[a, z] + (1.0 - Br) * s
            b = Br * F1 / sc
            b1[i, z] = b
            T1[i, z] = _terminal(max(b, rest / sc), bn / sc, found, alarm, here, miss)
            H1[i, z] = _h(b) + (H0 - hb[r] + (1.0 - Br) * math.log(sc)) / sc
    q = np.empty(n_u)
    W1 = np.empty(3)
    for i in range(n_u):
        a = u[i]
        r1 = reg[a]
        Br1 = marginal[r1]
        total = 0.0
        gain1 = H0
        for z1 in range(2):
            v1 = T1[i, z1]
            if second:
                s1 = scale1[i, z1]
                for x in range(3):
                    W1[x] = w[r1, x] * RX[a, z1, x] / S[i, z1]
                best = -np.inf
                for j in range(n_u):
                    if j == i:
                        continue
                    c = u[j]
                    r2 = reg[c]
                    same = r1 == r2
                    rest = _outside(r1, r2, i0, i1, t0, t1, t2)
                    gain_sum = 0.0
                    value_sum = 0.0
                    for z2 in range(2):
                        if same:
                            s2 = W1[0] * RX[c, z2, 0] + W1[1] * RX[c, z2, 1] + W1[2] * RX[c, z2, 2]
                            B2 = b1[i, z1]
                        else:
                            s2 = S[j, z2]
                            B2 = marginal[r2] / s1
                        s2 = max(s2, 1e-12)
                        pt2 = PT[c, z2]
                        F2 = pt2 / s2
                        sc2 = 1.0 + B2 * (F2 - 1.0)
                        P2 = B2 * pt2 + (1.0 - B2) * s2
                        ss = s1 * sc2
                        b_r2 = B2 * F2 / sc2
                        if same:
                            b_r1 = 0.0
                            h2 = 0.0
                            mass = 1.0 - Br1
                        else:
                            b_r1 = b1[i, z1] / sc2
                            h2 = hb[r2]
                            mass = 1.0 - Br1 - marginal[r2]
                        top = max(max(b_r2, b_r1), rest / ss)
                        T2 = _terminal(top, bn / ss, found, alarm, here, miss)
                        H12 = _h(b_r2) + _h(b_r1) + (H0 - hb[r1] - h2 + mass * math.log(ss)) / ss
                        gain_sum += P2 * H12
                        value_sum += P2 * T2
                    Q2 = -cost[c] + kappa * (H1[i, z1] - gain_sum) + value_sum
                    if Q2 > best:
                        best = Q2
                if best > v1:
                    v1 = best
            gain1 -= P1[i, z1] * H1[i, z1]
            total += P1[i, z1] * v1
        q[i] = -cost[a] + kappa * gain1 + total
    return q


@njit(cache=True)
def bisect_increments(
    r_of: IntArray, logit: FloatArray, target: FloatArray, n_r: int, rounds: int
) -> FloatArray:
    """Per region, the log-odds increment ``t`` that makes ``1 - Π(1 - σ(logit + t))`` over its
    cells (``r_of[c]`` the region of cell ``c``) equal ``target[r]``: ``rounds`` bisection steps
    on [-60, 60]."""
    lo = np.full(n_r, -60.0)
    hi = np.full(n_r, 60.0)
    acc = np.empty(n_r)
    for _ in range(rounds):
        acc[:] = 0.0
        for c in range(r_of.size):
            r = r_of[c]
            qq = 1.0 / (1.0 + math.exp(-(logit[c] + 0.5 * (lo[r] + hi[r]))))
            acc[r] += math.log1p(-min(qq, 1.0 - 1e-15))
        for r in range(n_r):
            mid = 0.5 * (lo[r] + hi[r])
            if -math.expm1(acc[r]) < target[r]:
                lo[r] = mid
            else:
                hi[r] = mid
    return 0.5 * (lo + hi)
