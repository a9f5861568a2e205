"""The tree tick by tick, in py_trees' style: tick once, render with statuses, assert each
node's status, through a short mission on the grid backend (the apartment, seed 1)."""

from __future__ import annotations

import py_trees
from py_trees.common import Status

from bt.runner import RunOptions, build_run, run_mission
from bt.tree import MissionTree
from robot.scenario.load import load_scenario

S, F, R, INV = Status.SUCCESS, Status.FAILURE, Status.RUNNING, Status.INVALID


def _statuses(root: py_trees.behaviour.Behaviour) -> dict[str, Status]:
    return {node.name: node.status for node in root.iterate()}


def _mission():
    run = build_run(load_scenario("apartment"), RunOptions(sim="grid", seed=1))
    return run, run.tree.root


def test_first_tick_prepares_the_search_and_starts_driving():
    run, root = _mission()
    run.tree.tick()
    st = _statuses(root)
    assert st["Mission"] == R
    assert st["Query KB"] == st["Generate prior"] == st["Merge prior"] == S
    assert st["Search until decided"] == st["Search step"] == R
    # nothing was told yet: the refresh branch is not entered
    assert st["KB unchanged?"] == S and st["Re-query after revision"] == INV
    assert st["Select VS action"] == S
    assert st["Navigate"] == R
    assert st["Process scene (SP-POMDP)"] == st["Update beliefs, existence and KB"] == INV
    text = py_trees.display.unicode_tree(root, show_status=True)
    assert "Navigate [*]" in text and "Select VS action [✓]" in text


def test_a_search_step_drives_then_processes_the_scene_then_updates():
    """Navigate runs until it arrives, then the scene processor runs an operator a tick, and
    the tick it decides the beliefs are updated and termination is checked."""
    run, root = _mission()
    seen: list[str] = []
    for _ in range(200):
        run.tree.tick()
        st = _statuses(root)
        if st["Navigate"] == R:
            phase = "drive"
            assert st["Process scene (SP-POMDP)"] == INV
        elif st["Process scene (SP-POMDP)"] == R:
            phase = "scene"
            assert st["Navigate"] == S and st["Update beliefs, existence and KB"] == INV
        else:
            phase = "step done"
            assert st["Process scene (SP-POMDP)"] == S
            assert st["Update beliefs, existence and KB"] == S
            assert st["Check termination"] == S
            assert st["Search step"] == S
        if not seen or seen[-1] != phase:
            seen.append(phase)
        if phase == "step done":
            break
    assert seen == ["drive", "scene", "step done"]
    assert run.mission.steps == 1


def test_a_revision_takes_the_refresh_branch_on_the_next_step():
    """When a step told the KB something (objects seen, an answer), the next step's "KB
    unchanged?" fails and the tree re-queries, regenerates and re-merges before it asks and
    selects; a step after one that told nothing leaves the branch untouched (the office, seed
    2). Statuses persist across ticks, so each step is judged on the tick it starts: the tick
    that visits "Select VS action"."""
    run = build_run(load_scenario("office"), RunOptions(sim="grid", seed=2))
    root = run.tree.root
    snapshot = py_trees.visitors.SnapshotVisitor()
    run.tree.visitors.append(snapshot)
    select = next(n for n in root.iterate() if n.name == "Select VS action")
    refreshed = untouched = 0
    for _ in range(3000):
        dirty_before = run.mission.kb_dirty
        run.tree.tick()
        if root.status != R:
            break
        if select.id not in snapshot.visited:
            continue  # a step already under way: its first tick was judged
        st = _statuses(root)
        if dirty_before:
            assert st["KB unchanged?"] == F
            assert st["Re-query after revision"] == S
            assert st["Query KB again"] == st["Regenerate prior"] == st["Re-merge prior"] == S
            assert not run.mission.kb_dirty
            refreshed += 1
        else:
            assert st["KB unchanged?"] == S and st["Re-query after revision"] == INV
            untouched += 1
    assert refreshed >= 3 and untouched >= 3
    assert root.status in (S, F) and run.mission.outcome is not None


def test_the_search_step_reads_its_action_from_the_blackboard():
    """Navigate, Process scene and Update beliefs declare READ on ``action`` and act on what
    the blackboard holds: the robot drives to the viewpoint "Select VS action" wrote."""
    run, root = _mission()
    nodes = {n.name: n for n in root.iterate()}
    for name in ("Navigate", "Process scene (SP-POMDP)", "Update beliefs, existence and KB"):
        assert "/action" in nodes[name].bb.read, name
    assert "/action" in nodes["Select VS action"].bb.write
    run.tree.tick()
    action = nodes["Navigate"].bb.action
    assert run.mission.nav is not None
    assert tuple(run.mission.nav.goal) == tuple(action["from"])
    assert action["index"] == run.mission.action.index


def test_conditions_draw_no_random_numbers():
    """ "No need to ask?" reads whether a human is near from the blackboard ("Look for a human"
    drew it): evaluating the condition leaves every random stream where it was."""
    run, root = _mission()
    run.tree.tick()
    nodes = {n.name: n for n in root.iterate()}
    assert "/human_near" in nodes["Look for a human"].bb.write
    assert "/human_near" in nodes["No need to ask?"].bb.read
    m = run.mission
    streams = (m.streams.world, m.streams.sensing, m.streams.policy, m.streams.human)
    before = [s.bit_generator.state for s in streams]
    for near in (True, False, True):
        m.need_human(near)
        nodes["KB unchanged?"].update()
    assert [s.bit_generator.state for s in streams] == before


def test_an_interrupted_scene_is_dropped():
    """Stopping the tree while the scene processor runs cleans up its state in terminate; a
    finished scene is left for the belief update."""
    run, root = _mission()
    scene_node = next(n for n in root.iterate() if n.name == "Process scene (SP-POMDP)")
    for _ in range(200):
        run.tree.tick()
        if scene_node.status == R:
            break
    assert scene_node.status == R and run.mission.scene is not None and run.mission.sp is not None
    root.stop(INV)
    assert scene_node.status == INV
    assert run.mission.scene is None and run.mission.sp is None


def test_each_behaviour_writes_what_it_declares_from_what_it_did():
    """After a whole mission every declared key is on the blackboard, and the last writer's
    value agrees with the mission it projects: the belief map, p(¬E), time, KB and outcome."""
    import numpy as np

    from bt.behaviours import MissionBehaviour

    run, root = _mission()
    while root.status not in (S, F):
        run.tree.tick()
    m = run.mission
    declared = {k for n in root.iterate() if isinstance(n, MissionBehaviour) for k in n.writes}
    board = {k.lstrip("/"): v for k, v in py_trees.blackboard.Blackboard.storage.items()}
    assert declared <= board.keys()
    np.testing.assert_array_equal(board["belief"], m.belief_map())
    assert board["p_absent"] == m.p_absent
    assert board["time_units"] == round(m.time_units, 6)
    # the found target is told after the last update wrote: one revision pending at most
    assert m.kb.revisions - board["kb_revisions"] in (0, 1) and board["kb_step"] <= m.kb.step
    assert board["outcome"] == m.outcome is not None
    assert board["action"]["index"] == m.action.index


def test_a_new_mission_starts_a_fresh_blackboard():
    """Missions run one after another in a process (an experiment's worker runs thousands): a new
    one neither sees the keys the last one wrote nor keeps its clients."""
    from py_trees.blackboard import Blackboard

    first = build_run(load_scenario("office"), RunOptions(sim="grid", seed=1))
    clients = len(Blackboard.clients)
    run_mission(first)
    assert "/outcome" in Blackboard.storage
    second = build_run(load_scenario("office"), RunOptions(sim="grid", seed=1))
    assert "/outcome" not in Blackboard.storage
    assert len(Blackboard.clients) == clients  # the first tree's are gone, not added to
    run_mission(second)
    assert second.mission.outcome == first.mission.outcome


def _ticked(own_tree: bool) -> tuple[list[dict[str, Status]], list[int], int]:
    """Statuses after each of 40 ticks of the apartment's mission, the tick counts its post-tick
    handler saw, and the tree's count: ticked by the mission's tree (a visitor added at tick 20)
    or by py_trees' own tree over the same nodes."""
    run, root = _mission()
    tree = run.tree if own_tree else py_trees.trees.BehaviourTree(root)
    seen: list[int] = []
    tree.add_post_tick_handler(lambda t: seen.append(t.count))
    snapshot = py_trees.visitors.SnapshotVisitor()
    statuses = []
    for tick in range(40):
        if own_tree and tick == 20:
            tree.visitors.append(snapshot)  # from here on, py_trees' own tick
        tree.tick()
        statuses.append(_statuses(root))
        assert not (own_tree and tick >= 20) or snapshot.visited  # the visitor saw the tick
    return statuses, seen, tree.count


def test_the_mission_tree_ticks_as_py_trees_does_with_and_without_visitors():
    """MissionTree skips py_trees' after-tick walk only when no visitor is added: every node
    has the status py_trees' own tree gives it at every tick, handlers run, ticks count."""
    assert isinstance(_mission()[0].tree, MissionTree)
    mine, theirs = _ticked(own_tree=True), _ticked(own_tree=False)
    assert mine[0] == theirs[0]
    assert mine[1] == theirs[1] == list(range(40))
    assert mine[2] == theirs[2] == 40
