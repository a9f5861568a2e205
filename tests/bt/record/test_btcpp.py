"""`asppomdp tree --format btcpp`: BehaviorTree.CPP v4 XML that BT.CPP itself loads."""

from __future__ import annotations

import xml.etree.ElementTree as ET

import py_trees
import pytest

from bt.cli.main import main
from bt.record.btcpp import bt_node, tree_xml
from bt.record.trace import tree_nodes
from bt.tree import blackboard_keys, build_tree
from tests.bt.record.btcpp_tools import (
    behaviortreepy,
    factory_for,
    file_logger_bytes,
    main_tree_nodes,
    read_log,
)


def test_the_xml_names_the_nodes_as_tree_prints_them(capsys):
    """One BehaviorTree under a BTCPP_format 4 root, its nodes' names those of `asppomdp tree`
    in its order; the command prints this XML."""
    root = build_tree()
    xml = tree_xml(root)
    doc = ET.fromstring(xml)
    assert doc.tag == "root" and doc.get("BTCPP_format") == "4"
    trees = doc.findall("BehaviorTree")
    assert len(trees) == 1 and trees[0].get("ID") == doc.get("main_tree_to_execute")
    assert [name for _, name, _ in main_tree_nodes(xml)] == [n["name"] for n in tree_nodes(root)]
    assert main(["tree", "--format", "btcpp"]) == 0
    assert capsys.readouterr().out == xml


def test_the_model_declares_each_leaf_with_its_blackboard_ports():
    """Every leaf is an Action or (writing nothing) a Condition, its input ports the keys it
    READs and its output ports those it WRITEs, each defaulting to the entry of its name."""
    root = build_tree()
    doc = ET.fromstring(tree_xml(root))
    models = doc.find("TreeNodesModel")
    assert models is not None
    model = {el.get("ID"): el for el in models}
    readers: dict[str, set[str]] = {}
    writers: dict[str, set[str]] = {}
    for entry in blackboard_keys(root):
        for name in entry["readers"]:
            readers.setdefault(name, set()).add(entry["key"])
        for name in entry["writers"]:
            writers.setdefault(name, set()).add(entry["key"])
    leaves = [b for b in root.iterate() if not b.children]
    assert leaves
    for leaf in leaves:
        el = model[type(leaf).__name__]
        assert el.tag == ("Action" if writers.get(leaf.name) else "Condition"), leaf.name
        ports = {(p.tag, p.get("name"), p.get("default")) for p in el}
        want = {("input_port", k, "{" + k + "}") for k in readers.get(leaf.name, ())}
        want |= {("output_port", k, "{" + k + "}") for k in writers.get(leaf.name, ())}
        assert ports == want, leaf.name
    assert model["KBUnchanged"].tag == "Condition" and model["Navigate"].tag == "Action"
    assert model["SearchUntilDecided"].tag == "Decorator"


@pytest.mark.parametrize(
    ("behaviour", "element", "attributes"),
    [
        (py_trees.composites.Sequence("s", memory=True), "Sequence", ()),
        (py_trees.composites.Sequence("s", memory=False), "ReactiveSequence", ()),
        (py_trees.composites.Selector("f", memory=True), "Fallback", ()),
        (py_trees.composites.Selector("f", memory=False), "ReactiveFallback", ()),
        (
            py_trees.composites.Parallel("p", py_trees.common.ParallelPolicy.SuccessOnAll()),
            "Parallel",
            (("success_count", "-1"), ("failure_count", "1")),
        ),
        (
            py_trees.composites.Parallel("p", py_trees.common.ParallelPolicy.SuccessOnOne()),
            "Parallel",
            (("success_count", "1"), ("failure_count", "1")),
        ),
        (
            py_trees.decorators.Inverter("i", py_trees.behaviours.Success("x")),
            "Inverter",
            (),
        ),
        (
            py_trees.decorators.Repeat("r", py_trees.behaviours.Success("x"), 3),
            "Repeat",
            (("num_cycles", "3"),),
        ),
        (
            py_trees.decorators.Retry("r", py_trees.behaviours.Success("x"), 2),
            "RetryUntilSuccessful",
            (("num_attempts", "2"),),
        ),
        (
            py_trees.decorators.FailureIsSuccess("f", py_trees.behaviours.Success("x")),
            "ForceSuccess",
            (),
        ),
    ],
)
def test_py_trees_composites_and_decorators_map_to_bt_cpp_builtins(behaviour, element, attributes):
    """Memory or not chooses the reactive form; decorators keep their counts."""
    node = bt_node(behaviour)
    assert (node.element, node.category, node.attributes) == (element, None, attributes)


def test_bt_cpp_builds_the_tree_with_our_names_in_our_order(tmp_path):
    """BT.CPP's factory, with only the node types of TreeNodesModel registered, builds the tree
    from the XML; the XML BT.CPP writes of the tree it built (FileLogger2's) has our
    elements and names in our order, numbered 1.. in that order."""
    bt = behaviortreepy()
    root = build_tree()
    xml = tree_xml(root)
    factory = factory_for(bt, xml, lambda node: bt.NodeStatus.SUCCESS)
    factory.register_behavior_tree_from_text(xml)
    tree = factory.create_tree("Mission")
    assert tree.root_node().name() == "Mission"
    written = read_log(file_logger_bytes(bt, tree, tmp_path / "t.btlog", lambda: None)).xml
    ours = [(bt_node(b).element, b.name) for b in _preorder(root)]
    theirs = main_tree_nodes(written)
    assert [(tag, name) for tag, name, _ in theirs] == ours
    assert [uid for _, _, uid in theirs] == [str(i) for i in range(1, len(ours) + 1)]


def test_bt_cpp_rejects_a_leaf_the_model_does_not_declare():
    """The factory knows our leaves only from TreeNodesModel: drop one and the tree fails."""
    bt = behaviortreepy()
    xml = tree_xml(build_tree())
    doc = ET.fromstring(xml)
    model = doc.find("TreeNodesModel")
    assert model is not None
    model.remove(next(el for el in model if el.get("ID") == "Navigate"))
    pruned = ET.tostring(doc, encoding="unicode")
    factory = factory_for(bt, pruned, lambda node: bt.NodeStatus.SUCCESS)
    with pytest.raises(RuntimeError, match="Navigate"):
        factory.create_tree_from_text(xml)


def _preorder(b):
    yield b
    for c in b.children:
        yield from _preorder(c)
