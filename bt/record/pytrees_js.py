"""A tick of a trace as the JSON py_trees_js renders (its viewer's ``render_tree`` input).

``behaviours`` maps each id (the trace's id, as a string) to ``id``, ``status`` (INVALID where
the tick did not visit it), ``name``, ``colour`` (py_trees_js's per kind: sequence, selector,
parallel, decorator, behaviour), ``children`` (composites and decorators) and ``data``
(``Type``, ``Feedback``, and ``Blackboard``: the keys with ``r``/``w`` access);
``visited_path`` lists the ids visited on the tick; ``timestamp`` is the tick; ``blackboard``
holds ``behaviours`` (each id's keys and access) and ``data`` (each ``/key``'s value as the
trace summarised it).
The kinds and keys come from the mission tree when the trace's nodes are its nodes (same
names and types, same order); otherwise every node is drawn as a plain behaviour.
"""

from __future__ import annotations

from typing import Any

import py_trees

from bt.record.btcpp import preorder
from bt.record.trace import TraceState

COLOURS = {
    "sequence": "#FFA500",
    "selector": "#00FFFF",
    "parallel": "#FFFF00",
    "decorator": "#DDDDDD",
    "behaviour": "#555555",
}


def _kind(b: py_trees.behaviour.Behaviour) -> str:
    if isinstance(b, py_trees.composites.Sequence):
        return "sequence"
    if isinstance(b, py_trees.composites.Selector):
        return "selector"
    if isinstance(b, py_trees.composites.Parallel):
        return "parallel"
    if isinstance(b, py_trees.decorators.Decorator):
        return "decorator"
    return "behaviour"


def snapshot(state: TraceState, root: py_trees.behaviour.Behaviour | None = None) -> dict[str, Any]:
    """The py_trees_js document for ``state`` (module docstring); ``root``, the tree the trace
    was written from, gives the kinds and blackboard access when its nodes match."""
    tree = list(preorder(root)) if root is not None else []
    match = len(tree) == len(state.nodes) and all(
        b.name == n["name"] and type(b).__name__ == n["type"] for b, n in zip(tree, state.nodes)
    )
    children: dict[int, list[str]] = {}
    for n in state.nodes:
        if n["parent"] is not None:
            children.setdefault(n["parent"], []).append(str(n["id"]))
    behaviours: dict[str, Any] = {}
    access: dict[str, dict[str, str]] = {}
    for i, n in enumerate(state.nodes):
        nid = str(n["id"])
        kind, type_name, keys = "behaviour", n["type"], {}
        if match:
            b = tree[i]
            kind = _kind(b)
            type_name = f"{type(b).__module__}.{type(b).__name__}"
            for client in b.blackboards:
                keys.update({k: "r" for k in client.read})
                keys.update({k: "w" for k in client.write})
        data: dict[str, Any] = {"Type": type_name, "Feedback": ""}
        if keys:
            data["Blackboard"] = [f"{k} ({a})" for k, a in sorted(keys.items())]
            access[nid] = dict(sorted(keys.items()))
        entry: dict[str, Any] = {
            "id": nid,
            "status": state.statuses.get(n["id"], "INVALID"),
            "name": n["name"],
            "colour": COLOURS[kind],
            "data": data,
        }
        if n["id"] in children:
            entry["children"] = children[n["id"]]
        behaviours[nid] = entry
    return {
        "changed": "true",
        "timestamp": state.tick,
        "visited_path": [str(i) for i in sorted(state.statuses)],
        "behaviours": behaviours,
        "blackboard": {
            "behaviours": access,
            "data": {"/" + k: v for k, v in sorted(state.blackboard.items())},
        },
        "activity": [],
    }
