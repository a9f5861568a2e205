"""Live Groot2 monitoring: the mission tree mirrored onto a BehaviorTree.CPP tree served by
BT.CPP's own ``Groot2Publisher`` (needs the ``groot`` extra: behaviortreepy).

py_trees stays the executive. The BT.CPP tree is built from :func:`bt.record.btcpp.tree_xml`
with a stub for every leaf and for the mission's own decorator; after each py_trees tick the
stubs are given the statuses py_trees' behaviours ended the tick with, and the BT.CPP tree is
ticked once, so its controls reach the same statuses and the publisher serves them. Actions
are BT.CPP stateful actions, so a leaf may stay RUNNING over ticks. A stub BT.CPP ticks where
py_trees did not (the two trees' rules would have diverged) returns SKIPPED.

The publisher binds Groot2's two ports (``port`` for requests, ``port + 1`` for
notifications) on all interfaces, as BT.CPP does; Groot2 attaches to ``localhost:port``.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from typing import Any

import py_trees
from py_trees.common import Status

from asppomdp.errors import AspPomdpError
from bt.record.btcpp import preorder, tree_xml

DEFAULT_PORT = 1667
INSTALL_HINT = 'install the groot extra: pip install "asppomdp[groot]" (behaviortreepy)'


def require_behaviortreepy() -> Any:
    """behaviortreepy, with Groot2 support; an error saying how to install it otherwise."""
    try:
        import behaviortreepy
    except ImportError:
        raise AspPomdpError(f"--groot needs BehaviorTree.CPP's bindings: {INSTALL_HINT}") from None
    if not getattr(behaviortreepy, "GROOT2_AVAILABLE", False):
        raise AspPomdpError(f"--groot: this behaviortreepy has no Groot2Publisher; {INSTALL_HINT}")
    return behaviortreepy


class GrootMirror:
    """A BT.CPP tree mirroring ``root`` and a Groot2 publisher on ``port``; attach
    :meth:`after_tick` after each py_trees tick and :meth:`close` when done."""

    def __init__(self, root: py_trees.behaviour.Behaviour, port: int = DEFAULT_PORT) -> None:
        bt = require_behaviortreepy()
        self._bt = bt
        self._nodes = list(preorder(root))
        codes = {
            Status.RUNNING: bt.NodeStatus.RUNNING,
            Status.SUCCESS: bt.NodeStatus.SUCCESS,
            Status.FAILURE: bt.NodeStatus.FAILURE,
        }
        self._codes = codes
        self._status: dict[int, Any] = {}
        self.xml = tree_xml(root)
        factory = bt.BehaviorTreeFactory()
        for el in ET.fromstring(self.xml).iter("TreeNodesModel"):
            for model in el:
                self._register(factory, model.tag, model.get("ID", ""))
        try:
            self.tree = factory.create_tree_from_text(self.xml)
        except RuntimeError as exc:  # a defect of the exporter, not of the user's input
            raise AspPomdpError(f"--groot: BehaviorTree.CPP rejects the tree: {exc}") from None
        try:
            self.publisher = bt.Groot2Publisher(self.tree, port)
        except Exception as exc:  # BT.CPP's LogicError or ZMQ's bind error
            raise AspPomdpError(
                f"--groot {port}: cannot serve on ports {port} and {port + 1}: {exc}"
            ) from None
        self.port = port

    def _stub(self, node: Any) -> Any:
        return self._status.get(node.uid(), self._bt.NodeStatus.SKIPPED)

    def _register(self, factory: Any, category: str, node_id: str) -> None:
        if category == "Action":
            factory.register_simple_stateful_action(node_id, self._stub, self._stub)
        elif category == "Condition":
            factory.register_simple_condition(node_id, self._stub)
        elif category == "Decorator":
            factory.register_simple_decorator(node_id, lambda _child, node: self._stub(node))
        else:
            raise AspPomdpError(f"--groot: no stub for a {category} ({node_id}) in BT.CPP")

    def after_tick(self, root: py_trees.behaviour.Behaviour, time_units: float) -> None:
        self._status = {
            i + 1: self._codes[b.status]
            for i, b in enumerate(self._nodes)
            if b.status in self._codes
        }
        self.tree.tick_exactly_once()

    def close(self) -> None:
        """Stop serving (frees the ports for another mirror)."""
        self.publisher = None
        self.tree = None
