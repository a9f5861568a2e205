"""Expectimax values of a scene processor's actions by explicit copies and updates: the oracle
the SP controller's compiled lookahead is checked against."""

from __future__ import annotations

import copy

from scipy.special import entr

from pomdp.sp_pomdp import SceneProcessor


def _terminal(p: SceneProcessor) -> float:
    cfg, b = p.cfg, p._marginal
    n_r = cfg.n_regions
    declare = float(b[:n_r].max()) * (cfg.reward_found - cfg.false_alarm) + cfg.false_alarm
    return max(declare, b[n_r] * (cfg.reward_not_here - cfg.miss) + cfg.miss)


def _p_z(p: SceneProcessor, a: int, z: bool) -> float:
    o, r = divmod(a, p.cfg.n_regions)
    rt = p._rates[o, r]
    pt, pn = (rt[0], rt[1:]) if z else (1 - rt[0], 1 - rt[1:])
    return p._marginal[r] * pt + (1 - p._marginal[r]) * float(p._w[r] @ pn)


def _child(p: SceneProcessor, a: int, z: bool) -> SceneProcessor:
    c = copy.deepcopy(p)
    c.update(p.describe(a), z)
    return c


def _entropy(p: SceneProcessor) -> float:
    return float(entr(p._marginal).sum())


def brute_q(sp: SceneProcessor, a: int, depth: int = 2) -> float:
    """``-cost + info_value · expected entropy reduction + expected value after the output``,
    where the value after is the best of the terminal actions and (``depth`` > 1) the pairs not
    applied yet, each valued at ``depth - 1``."""
    cfg = sp.cfg
    n_r = cfg.n_regions
    k = sp.info_value
    total = -cfg.operators[a // n_r].cost_units + k * _entropy(sp)
    for z in (True, False):
        c = _child(sp, a, z)
        best = _terminal(c)
        if depth > 1:
            for a2 in range(cfg.n_apply):
                if divmod(a2, n_r) not in c.applied:
                    best = max(best, brute_q(c, a2, depth - 1))
        total += _p_z(sp, a, z) * (-k * _entropy(c) + best)
    return total
