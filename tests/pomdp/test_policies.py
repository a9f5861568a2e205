"""Tests of the VS policies: never an inaccessible cell, info-gain looks where belief is high."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from pomdp.policies import POLICY_NAMES, make_policy
from pomdp.vs_pomdp import VSPomdp
from tests.pomdp.strategies import beliefs
from tests.pomdp.worlds import PARAMETRIC, office, one_room

SENSING = PARAMETRIC
PARTIAL = office(inaccessible=("lab", "conference"))
VS_PARTIAL = VSPomdp(PARTIAL, SENSING)
HALLWAY = [(0, c) for c in range(15)] + [(14, c) for c in range(15)] + [(r, 0) for r in range(15)]


@pytest.mark.parametrize("name", POLICY_NAMES)
@settings(max_examples=25, deadline=None)
@given(b=beliefs(PARTIAL.n_states), robot=st.sampled_from(HALLWAY), seed=st.integers(0, 99))
def test_never_an_inaccessible_cell(name, b, robot, seed):
    """Targets and viewpoints of every choice lie outside inaccessible rooms."""
    pol = make_policy(name, np.random.default_rng(seed))
    a = pol.choose(b, robot, VS_PARTIAL)
    assert PARTIAL.room_index[a.target_cell] in (1, 2)
    assert PARTIAL.room_index[a.viewpoint_cell] not in (0, 3)
    assert np.isfinite(VS_PARTIAL.action_times(robot)[a.index])


def test_inaccessible_room_with_an_open_door_is_never_chosen():
    """Even with its door open and a belief map that favours it, the lab is never looked at."""
    g = office(inaccessible=("lab",))
    vs = VSPomdp(g, SENSING)
    rng = np.random.default_rng(0)
    for name in POLICY_NAMES:
        pol = make_policy(name, rng)
        for _ in range(10):
            a = pol.choose(rng.dirichlet(np.ones(g.n_states)), (0, 5), vs)
            assert g.room_index[a.target_cell] != 0 and g.room_index[a.viewpoint_cell] != 0


def test_info_gain_looks_at_high_belief_region_first():
    """In one room with belief concentrated in a corner, the first look covers that corner."""
    g = one_room(8)
    vs = VSPomdp(g, SENSING)
    corner = (g.state_cells[:, 0] >= 8) & (g.state_cells[:, 1] >= 8)  # bottom-right 3x3
    b = np.where(corner, 10.0, 1.0)
    b /= b.sum()
    for seed in range(5):
        a = make_policy("info-gain", np.random.default_rng(seed)).choose(b, (0, 6), vs)
        view = vs.actions.view_mask(a.index)
        assert corner[a.target_state]
        assert b[view].sum() > 0.5 * b[corner].sum()


@pytest.mark.parametrize("name", ["info-gain", "lookahead"])
def test_search_finds_a_target_in_the_office(name):
    """A simulated search from the hallway localizes a target within the time limit."""
    g = office()
    vs = VSPomdp(g, SENSING)
    rng = np.random.default_rng(4)
    pol = make_policy(name, rng)
    found = 0
    for _ in range(5):
        target = int(rng.integers(g.n_states))
        b, robot, t = g.uniform_belief(), (0, 0), 0.0
        while t < 100 and b.max() <= 0.8:
            a = pol.choose(b, robot, vs)
            t += float(vs.action_times(robot)[a.index])
            robot = a.viewpoint_cell
            detected = rng.random() < vs.likelihood(a.index, True)[target]
            b, _ = vs.update(b, a.index, detected)
        claimed = g.state_cells[int(np.argmax(b))]
        found += b.max() > 0.8 and np.abs(claimed - g.state_cells[target]).max() <= 1
    assert found >= 4


def test_heuristic_goes_to_nearest_high_belief_cell():
    """With a uniform belief the heuristic looks at a cell nearest the robot."""
    g = office()
    vs = VSPomdp(g, SENSING)
    a = make_policy("heuristic", np.random.default_rng(0)).choose(g.uniform_belief(), (0, 5), vs)
    times = vs.action_times((0, 5))
    assert times[a.index] == pytest.approx(times.min())


def test_same_seed_same_choices_and_unknown_name():
    """Choices are reproducible from the seed; an unknown policy name is refused."""
    g = office()
    vs = VSPomdp(g, SENSING)

    def picks():
        pol = make_policy("random", np.random.default_rng(7))
        return [pol.choose(g.uniform_belief(), (0, 0), vs).index for _ in range(3)]

    assert picks() == picks()
    with pytest.raises(ValueError):
        make_policy("oracle", np.random.default_rng(0))


def test_deeper_lookahead_chooses_a_reachable_action():
    """Depth-3 lookahead with a narrow branch still returns a reachable, accessible action."""
    pol = make_policy("lookahead", np.random.default_rng(0), depth=3, branch=3)
    b = np.random.default_rng(1).dirichlet(np.ones(PARTIAL.n_states))
    a = pol.choose(b, (0, 0), VS_PARTIAL)
    assert np.isfinite(VS_PARTIAL.action_times((0, 0))[a.index])
    assert PARTIAL.room_index[a.target_cell] in (1, 2)
    with pytest.raises(ValueError):
        make_policy("lookahead", np.random.default_rng(0), depth=0)


@pytest.mark.parametrize("reward", ["entropy", "detection"])
def test_greedy_takes_the_best_look_whatever_the_drive(reward):
    """Greedy maximises the immediate reward of the look alone: it is the action of highest
    entropy reduction (or detection probability) among the reachable ones, however far."""
    g = office()
    vs = VSPomdp(g, SENSING)
    rng = np.random.default_rng(4)
    robot = (0, 0)
    times = vs.action_times(robot)
    for _ in range(5):
        b = rng.dirichlet(np.ones(g.n_states) * 0.3)
        a = make_policy("greedy", np.random.default_rng(0), reward=reward).choose(b, robot, vs)
        score = vs.info_gain(b) if reward == "entropy" else vs.p_detection(b)
        best = np.max(np.where(np.isfinite(times), score, -np.inf))
        assert score[a.index] == pytest.approx(best)
    with pytest.raises(ValueError, match="reward"):
        make_policy("greedy", rng, reward="speed")
