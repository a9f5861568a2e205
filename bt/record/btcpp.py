"""The mission tree as BehaviorTree.CPP v4 XML, for BT.CPP's factory and Groot2.

One ``<BehaviorTree>`` holds the nodes in py_trees' pre-order, each with the ``name``
``asppomdp tree`` prints. A ``<TreeNodesModel>`` declares every leaf: an ``Action``, or a
``Condition`` when it WRITEs no blackboard key (our conditions only read). Its ports are its
blackboard keys: READ as ``input_port``, WRITE as ``output_port``, both as ``inout_port``,
each defaulting to the entry of the same name (``{key}``), so Groot2 shows who feeds whom and
the instances need no port attributes.

py_trees to BT.CPP (:data:`CONTROLS`, :data:`DECORATORS`): ``Sequence`` with memory is
``Sequence`` (it resumes the RUNNING child and restarts after a failure, as py_trees' does),
without memory ``ReactiveSequence``; ``Selector`` with memory is ``Fallback``, without
``ReactiveFallback``; ``Parallel`` is ``Parallel`` (``success_count`` -1 for SuccessOnAll, 1
for SuccessOnOne, the selected count for SuccessOnSelected; ``failure_count`` 1).
``Inverter``, ``Repeat``, ``Retry`` and ``Timeout`` are ``Inverter``, ``Repeat``,
``RetryUntilSuccessful`` and ``Timeout``; ``FailureIsSuccess`` and ``SuccessIsFailure`` are
``ForceSuccess`` and ``ForceFailure`` (the same on every non-RUNNING result). A decorator or
composite without an equivalent is declared in the model under its class name: the
mission's ``SearchUntilDecided`` repeats its step until the mission has an outcome, which no
built-in does (``Repeat`` with -1 cycles never stops on success, ``RetryUntilSuccessful`` and
``KeepRunningUntilFailure`` need the step to fail), so it is a ``Decorator`` of its own.

With ``uids``, the XML is the one FileLogger2 and Groot2Publisher write: every node carries
``_uid`` (its pre-order index + 1, the numbering BT.CPP gives the tree it builds from this
XML) and the ``<BehaviorTree>`` its ``_fullpath`` (empty for the main tree).
"""

from __future__ import annotations

import functools
import re
from collections.abc import Iterator
from dataclasses import dataclass
from xml.sax.saxutils import quoteattr

import py_trees

MAIN_TREE = "Mission"

# py_trees composite class -> (BT.CPP ID with memory, without)
CONTROLS: dict[type, tuple[str, str]] = {
    py_trees.composites.Sequence: ("Sequence", "ReactiveSequence"),
    py_trees.composites.Selector: ("Fallback", "ReactiveFallback"),
}
DECORATORS: dict[type, str] = {
    py_trees.decorators.Inverter: "Inverter",
    py_trees.decorators.Repeat: "Repeat",
    py_trees.decorators.Retry: "RetryUntilSuccessful",
    py_trees.decorators.Timeout: "Timeout",
    py_trees.decorators.FailureIsSuccess: "ForceSuccess",
    py_trees.decorators.SuccessIsFailure: "ForceFailure",
}


@dataclass(frozen=True, slots=True)
class BtNode:
    """One behaviour as BT.CPP sees it: its element, the model's category (``Action``,
    ``Condition``, ``Control``, ``Decorator``; None for a built-in), attributes, ports."""

    behaviour: py_trees.behaviour.Behaviour
    element: str
    category: str | None
    attributes: tuple[tuple[str, str], ...]
    reads: tuple[str, ...]
    writes: tuple[str, ...]


def preorder(root: py_trees.behaviour.Behaviour) -> Iterator[py_trees.behaviour.Behaviour]:
    """The behaviours in the order ``asppomdp tree`` prints them (and BT.CPP numbers them)."""
    yield root
    for child in root.children:
        yield from preorder(child)


def _keys(b: py_trees.behaviour.Behaviour) -> tuple[tuple[str, ...], tuple[str, ...]]:
    reads: set[str] = set()
    writes: set[str] = set()
    for client in b.blackboards:
        reads.update(k.lstrip("/") for k in client.read)
        writes.update(k.lstrip("/") for k in client.write)
    return tuple(sorted(reads)), tuple(sorted(writes))


@functools.cache
def _custom_category(kind: type) -> str | None:
    """``Decorator`` or ``Control`` for a class without a BT.CPP equivalent, None for a leaf
    (one check a class: ``isinstance`` on py_trees' classes is slow and a tree repeats them)."""
    if issubclass(kind, py_trees.decorators.Decorator):
        return "Decorator"
    if issubclass(kind, py_trees.composites.Composite):
        return "Control"
    return None


def bt_node(b: py_trees.behaviour.Behaviour) -> BtNode:
    """How ``b`` is written in BT.CPP's XML (module docstring)."""
    reads, writes = _keys(b)
    kind = type(b)
    attrs: tuple[tuple[str, str], ...] = ()
    if kind in CONTROLS:
        with_memory, without = CONTROLS[kind]
        return BtNode(b, with_memory if b.memory else without, None, (), reads, writes)  # type: ignore[attr-defined]
    if isinstance(b, py_trees.composites.Parallel):
        policy = b.policy
        if isinstance(policy, py_trees.common.ParallelPolicy.SuccessOnAll):
            success = -1
        elif isinstance(policy, py_trees.common.ParallelPolicy.SuccessOnSelected):
            success = len(policy.children)
        else:
            success = 1
        attrs = (("success_count", str(success)), ("failure_count", "1"))
        return BtNode(b, "Parallel", None, attrs, reads, writes)
    if kind in DECORATORS:
        if isinstance(b, py_trees.decorators.Repeat):
            attrs = (("num_cycles", str(b.num_success)),)
        elif isinstance(b, py_trees.decorators.Retry):
            attrs = (("num_attempts", str(b.num_failures)),)
        elif isinstance(b, py_trees.decorators.Timeout):
            attrs = (("msec", str(round(b.duration * 1000))),)
        return BtNode(b, DECORATORS[kind], None, attrs, reads, writes)
    category = _custom_category(kind)
    if category is None:
        category = "Action" if writes else "Condition"
    return BtNode(b, kind.__name__, category, (), reads, writes)


def models(root: py_trees.behaviour.Behaviour) -> dict[str, BtNode]:
    """The node types ``TreeNodesModel`` declares, by ID (first use in tree order)."""
    return _models([bt_node(b) for b in preorder(root)])


def _models(nodes: list[BtNode]) -> dict[str, BtNode]:
    out: dict[str, BtNode] = {}
    for node in nodes:
        if node.category is not None:
            out.setdefault(node.element, node)
    return out


_SPECIAL = re.compile(r"[&<>\"\n\r\t]")


def _quote(value: str) -> str:
    return quoteattr(value) if _SPECIAL.search(value) else f'"{value}"'


def _attrs(pairs: tuple[tuple[str, str], ...]) -> str:
    return "".join(f" {k}={_quote(v)}" for k, v in pairs)


def tree_xml(root: py_trees.behaviour.Behaviour, uids: bool = False) -> str:
    """BehaviorTree.CPP v4 XML for the tree under ``root`` (module docstring)."""
    nodes = [bt_node(b) for b in preorder(root)]
    lines = [f"<root{_attrs((('BTCPP_format', '4'), ('main_tree_to_execute', MAIN_TREE)))}>"]
    tree_attrs = (("ID", MAIN_TREE), ("_fullpath", "")) if uids else (("ID", MAIN_TREE),)
    lines.append(f"    <BehaviorTree{_attrs(tree_attrs)}>")
    position = iter(nodes)

    def add(b: py_trees.behaviour.Behaviour, uid: int, depth: int) -> int:
        """Write ``b`` (numbered ``uid``) and its children; the next free uid."""
        node = next(position)
        pairs = (("name", b.name), *node.attributes)
        if uids:
            pairs += (("_uid", str(uid)),)
        pad = "    " * depth
        if not b.children:
            lines.append(f"{pad}<{node.element}{_attrs(pairs)}/>")
            return uid + 1
        lines.append(f"{pad}<{node.element}{_attrs(pairs)}>")
        nxt = uid + 1
        for child in b.children:
            nxt = add(child, nxt, depth + 1)
        lines.append(f"{pad}</{node.element}>")
        return nxt

    add(root, 1, 2)
    lines += ["    </BehaviorTree>", "    <TreeNodesModel>"]
    for node_id, node in _models(nodes).items():
        keys = sorted(set(node.reads) | set(node.writes))
        head = f"        <{node.category}{_attrs((('ID', node_id),))}"
        if not keys:
            lines.append(head + "/>")
            continue
        lines.append(head + ">")
        for key in keys:
            both = key in node.reads and key in node.writes
            tag = "inout_port" if both else ("input_port" if key in node.reads else "output_port")
            lines.append(
                f"            <{tag}{_attrs((('name', key), ('default', '{' + key + '}')))}/>"
            )
        lines.append(f"        </{node.category}>")
    lines += ["    </TreeNodesModel>", "</root>"]
    return "\n".join(lines) + "\n"
