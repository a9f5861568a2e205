"""One scene of the mission: counting what the KB places, and a scene run to its decision."""

from __future__ import annotations

import numpy as np

from bt.runner import RunOptions, build_run
from bt.scene import placed_objects
from robot.scenario.load import load_scenario
from tests.pomdp.worlds import office

G = office()


def test_placed_objects_count_by_room_and_class_and_skip_the_target():
    """Objects the KB places count in their room, by class; the rest are counted unplaced."""
    classes = {"p1": "printer", "p2": "printer", "l1": "laptop", "l2": "laptop", "p3": "printer"}
    locations = {"p1": "lab", "l1": "kitchen", "p3": "office"}
    same, other, n_same, n_other = placed_objects(classes, locations, "p3", "printer", G)
    np.testing.assert_array_equal(same, [1, 0, 0, 0])
    np.testing.assert_array_equal(other, [0, 0, 1, 0])
    assert (n_same, n_other) == (1, 1)


def test_a_scene_run_decides_and_hands_its_evidence_to_the_search():
    """Started on the mission's first chosen look, the SP runs operators until it decides;
    its observation carries the scene's likelihood over every state."""
    run = build_run(load_scenario("office"), RunOptions(sim="grid", seed=2))
    m = run.mission
    while m.scene is None:  # drive to the first look's viewpoint; the scene starts
        run.tree.tick()
    scene = m.scene
    assert m.sp is scene.sp
    while not m.step_scene():
        assert " on region " in scene.feedback()
    assert scene.sp.steps > 0 and scene.feedback().startswith("declared")
    obs = scene.observation(sharpen=False)
    assert obs.likelihood is not None and obs.likelihood.shape == (m.search.grid.n_states,)
    assert scene.sibling_evidence().shape == (m.search.grid.n_states,)
    m.kb.close()
