"""Tick traces: one JSON line per tick, and replay of the tree as it was at any tick.

The first line describes the tree (``{"kind": "tree", "nodes": [...]}``) with stable ids (the
pre-order index of each behaviour), so a trace replays without rebuilding the tree. Every
further line is ``{"kind": "tick", "tick": n, "statuses": {id: status}, "changed": {key: v}}``:
the statuses of the behaviours visited on that tick and the blackboard keys whose value
changed, summarised (:func:`summarise`): arrays become shape, entropy and argmax, never their
contents.

Optional fields, for the run's viewer (:mod:`bt.record.recorder` writes them,
:mod:`bt.record.viewer` reads
them; replay ignores them, and traces without them still replay): ``"world"`` on the tree line
(the floor plan, the target, the KB's initial facts) and ``"viewer"`` on a tick line (what
changed on that tick: belief map, pose, VS action, scene, operators, KB, events).
"""

from __future__ import annotations

import json
import math
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Protocol

import numpy as np
import py_trees

from asppomdp.errors import AspPomdpError
from asppomdp.jsonio import json_lines

_STATUS_MARK = {"SUCCESS": "✓", "FAILURE": "✕", "RUNNING": "*", "INVALID": "-"}


def summarise(value: Any) -> Any:
    """A small JSON-able summary of a blackboard value (arrays as shape, entropy, argmax)."""
    if isinstance(value, np.ndarray):
        out: dict[str, Any] = {"shape": list(value.shape)}
        if value.size and np.issubdtype(value.dtype, np.floating):
            flat = value.ravel()
            total = float(flat.sum())
            if total > 0 and np.all(flat >= 0):
                p = flat / total
                nz = p[p > 0]
                out["entropy"] = round(float(-(nz * np.log(nz)).sum()), 6)
            idx = int(np.argmax(flat))
            out["argmax"] = list(np.unravel_index(idx, value.shape)) if value.ndim > 1 else idx
            out["max"] = round(float(flat[idx]), 6)
        return out
    if isinstance(value, (bool, np.bool_)):
        return bool(value)
    if isinstance(value, (np.floating, float)):
        f = float(value)
        return round(f, 6) if math.isfinite(f) else str(f)
    if isinstance(value, (np.integer,)):
        return int(value)
    if isinstance(value, (str, int, bool)) or value is None:
        return value
    if isinstance(value, dict):
        return {str(k): summarise(v) for k, v in list(value.items())[:20]}
    if isinstance(value, (list, tuple, set, frozenset)):
        items = list(value)
        if len(items) > 20:
            return {"len": len(items), "head": [summarise(v) for v in items[:5]]}
        return [summarise(v) for v in items]
    if hasattr(value, "summary"):
        return summarise(value.summary())
    if hasattr(value, "__dataclass_fields__"):
        return {
            k: summarise(getattr(value, k))
            for k in value.__dataclass_fields__
            if not k.startswith("_")
        }
    return repr(value)[:200]


def tree_nodes(root: py_trees.behaviour.Behaviour) -> list[dict[str, Any]]:
    """Pre-order list of the tree's behaviours: id, name, type, parent id and depth."""
    nodes: list[dict[str, Any]] = []

    def visit(b: py_trees.behaviour.Behaviour, parent: int | None, depth: int) -> None:
        me = len(nodes)
        nodes.append(
            {"id": me, "name": b.name, "type": type(b).__name__, "parent": parent, "depth": depth}
        )
        for child in b.children:
            visit(child, me, depth + 1)

    visit(root, None, 0)
    return nodes


class TextSink(Protocol):
    """Where a trace goes: an open text file, or anything that writes and flushes like one."""

    def write(self, text: str, /) -> int: ...

    def flush(self) -> None: ...


class TraceWriter:
    """Writes a trace as the tree ticks; attach with :meth:`after_tick` as a post-tick handler."""

    def __init__(
        self,
        stream: TextSink,
        root: py_trees.behaviour.Behaviour,
        world: dict[str, Any] | None = None,
    ) -> None:
        self._stream = stream
        order = list(_preorder(root))
        self._ids = {b.id: i for i, b in enumerate(order)}
        self._last: dict[str, Any] = {}
        head: dict[str, Any] = {"kind": "tree", "nodes": tree_nodes(root)}
        if world is not None:
            head["world"] = world
        self._stream.write(json.dumps(head, default=_json_default) + "\n")

    def after_tick(
        self,
        tree: py_trees.trees.BehaviourTree,
        snapshot: dict[Any, Any],
        viewer: dict[str, Any] | None = None,
    ) -> None:
        statuses = {
            str(self._ids[uid]): status.name for uid, status in snapshot.items() if uid in self._ids
        }
        changed: dict[str, Any] = {}
        for full_key, value in sorted(py_trees.blackboard.Blackboard.storage.items()):
            key = full_key.lstrip("/")
            summary = summarise(value)
            if self._last.get(key, _MISSING) != summary:
                changed[key] = summary
                self._last[key] = summary
        line = {"kind": "tick", "tick": tree.count, "statuses": statuses, "changed": changed}
        if viewer:
            line["viewer"] = viewer
        self._stream.write(json.dumps(line, default=_json_default) + "\n")
        self._stream.flush()


_MISSING = object()


def _json_default(obj: Any) -> Any:
    if isinstance(obj, np.generic):
        return obj.item()
    if isinstance(obj, np.ndarray):
        return summarise(obj)
    return repr(obj)[:200]


def _preorder(b: py_trees.behaviour.Behaviour) -> Iterator[py_trees.behaviour.Behaviour]:
    yield b
    for c in b.children:
        yield from _preorder(c)


@dataclass
class TraceState:
    """The tree and blackboard as they were after one tick."""

    tick: int
    nodes: list[dict[str, Any]]
    statuses: dict[int, str]
    blackboard: dict[str, Any]

    def render(self) -> str:
        lines = []
        for n in self.nodes:
            status = self.statuses.get(n["id"])
            mark = f" [{_STATUS_MARK.get(status, '?')} {status}]" if status else ""
            lines.append(f"{'    ' * n['depth']}{n['name']}{mark}")
        return "\n".join(lines)

    def blackboard_lines(self) -> list[str]:
        """The blackboard as ``asppomdp replay`` prints it: ``  key: value-as-JSON``, sorted."""
        return [board_line(k, v) for k, v in sorted(self.blackboard.items())]


def board_line(key: str, value: Any) -> str:
    return f"  {key}: {json.dumps(value)}"


@dataclass
class Trace:
    """A trace file read whole: the tree's nodes, its tick lines and the optional ``world``."""

    nodes: list[dict[str, Any]]
    ticks: list[dict[str, Any]]
    world: dict[str, Any] | None


def read_trace(path: str | Path) -> tuple[list[dict[str, Any]], list[dict[str, Any]]]:
    """The tree's nodes and the tick lines of a trace file (errors name the file and line)."""
    t = load_trace(path)
    return t.nodes, t.ticks


def load_trace(path: str | Path) -> Trace:
    """The whole trace file (errors name the file and line)."""
    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8")
    except OSError as exc:
        raise AspPomdpError(f"{p}: cannot read trace: {exc.strerror}") from None
    except UnicodeDecodeError:
        raise AspPomdpError(f"{p}: not a trace (not UTF-8 text)") from None
    nodes: list[dict[str, Any]] | None = None
    world: dict[str, Any] | None = None
    ticks: list[dict[str, Any]] = []
    for i, doc in json_lines(text.splitlines(), str(p)):
        if not isinstance(doc, dict) or "kind" not in doc:
            raise AspPomdpError(f"{p}: line {i}: not a trace record")
        if doc["kind"] == "tree":
            nodes = doc["nodes"]
            world = doc.get("world")
        elif doc["kind"] == "tick":
            ticks.append(doc)
    if nodes is None:
        raise AspPomdpError(f"{p}: no tree record: not an asppomdp trace")
    return Trace(nodes, ticks, world)


def replay(nodes: list[dict[str, Any]], ticks: list[dict[str, Any]]) -> Iterator[TraceState]:
    """The tree and blackboard after each tick, in order (what ``state_at`` stops at)."""
    board: dict[str, Any] = {}
    for t in ticks:
        board.update(t["changed"])
        statuses = {int(k): v for k, v in t["statuses"].items()}
        yield TraceState(t["tick"], nodes, statuses, dict(board))


def state_at(path: str | Path, tick: int | None = None) -> TraceState:
    """Replay a trace up to ``tick`` (the last tick when ``None``)."""
    nodes, ticks = read_trace(path)
    if not ticks:
        raise AspPomdpError(f"{path}: the trace holds no tick")
    last = ticks[-1]["tick"]
    target = last if tick is None else tick
    if not any(t["tick"] == target for t in ticks):
        first = ticks[0]["tick"]
        raise AspPomdpError(f"{path}: --tick {target} is outside the trace ({first}..{last})")
    state = None
    for state in replay(nodes, ticks):
        if state.tick == target:
            break
    assert state is not None
    return state
