"""The SP controller's online two-step lookahead on the exact scene belief: terminal actions are
worth their rewards, a region found empty is not examined again, a target in view is declared."""

from __future__ import annotations

import numpy as np

from pomdp.sensing import load_sensing_model
from pomdp.sp_pomdp import SceneProcessor, SPConfig, sp_tensors

CALIBRATED = SPConfig.from_sensing(load_sensing_model("default").sp)


def _scene_prior(n_regions: int, in_scene: float, spread_over: int) -> np.ndarray:
    b = np.zeros(n_regions + 1)
    b[:spread_over] = in_scene / spread_over
    b[n_regions] = 1.0 - in_scene
    return b


def test_no_operator_is_repeated_on_an_emptied_region():
    """After a region's belief is driven to ~0 the controller never spends on it again."""
    cfg = CALIBRATED
    prior = _scene_prior(cfg.n_regions, 0.15, 8)
    sp = SceneProcessor(cfg, prior)
    seen: list[tuple[str | None, int | None]] = []
    while not sp.done:
        a = sp.next_action()
        if a.terminal:
            break
        assert a.region is not None
        if seen:
            # a region already examined and found empty holds almost no belief any more
            assert sp.belief[a.region] > 1e-4, (a, sp.belief)
        seen.append((a.operator, a.region))
        sp.update(a, detected=False)  # the target is not in the scene
    region, _ = sp.result()
    assert region is None
    assert len(seen) <= cfg.max_operator_steps


def test_lookahead_values_of_terminal_actions_are_their_rewards():
    """A terminal action's value is its expected reward (it leads to 'done', worth 0)."""
    cfg = CALIBRATED
    T, _Z, R = sp_tensors(cfg)
    sp = SceneProcessor(cfg, _scene_prior(cfg.n_regions, 0.5, 3))
    q = sp.action_values()
    terminal = np.arange(cfg.n_apply, T.shape[0])
    np.testing.assert_allclose(q[terminal], R[terminal] @ sp.belief, atol=1e-9)


def test_target_in_scene_is_declared():
    """With the target in region 2 and operators drawn from the model's own rates (region 2
    holds the target, the others other objects or nothing, all at 2 m, one answer per pair),
    the controller declares region 2 whenever an operator fired there, and hardly ever
    declares another region. (Which operator it relies on is the model's: the shipped one's
    colour almost never fires on other objects or nothing, so a colour hit often suffices.)"""
    cfg = CALIBRATED
    rng = np.random.default_rng(0)
    hits = fired = wrong = 0
    for _ in range(60):
        sp = SceneProcessor(cfg, _scene_prior(cfg.n_regions, 0.3, 9))
        answers: dict[int, bool] = {}
        while True:
            a = sp.next_action()
            if a.terminal:
                break
            op = cfg.operators[a.index // cfg.n_regions]
            state = "target" if a.region == 2 else ("other" if a.region % 2 else "empty")
            p = float(op.p_positive(state, 2.0))
            sp.update(a, answers.setdefault(a.index, bool(rng.random() < p)))
        region = sp.result()[0]
        hits += region == 2
        wrong += region not in (2, None)
        fired += any(r == 2 and z for (_, r), z in sp.applied.items())
    assert fired >= 20 and hits >= 0.85 * fired
    assert wrong <= 5
