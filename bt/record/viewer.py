"""A run's ``viewer.html``: one self-contained page to step through a mission (DESIGN 9).

The page is built from the trace alone (plus ``outcome.json`` and the camera frames beside it
when present): the tree's statuses and the blackboard at every tick come from
:func:`bt.record.trace.replay`, the code path of ``asppomdp replay``, and are shown as it prints
them;
the map, the belief, the scenes and the KB come from the trace's optional ``world`` and
``viewer`` fields (:mod:`bt.record.recorder`), which older traces lack (the page then shows the
tree,
the blackboard and the curves only). Script, styles, data and frames are inlined (frames as
``data:`` URIs), so the page opens offline from anywhere; nothing refers to the network.
"""

from __future__ import annotations

import base64
import html
import json
import math
import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from asppomdp.errors import AspPomdpError
from bt.record.trace import _STATUS_MARK, board_line, load_trace, replay

ASSETS = Path(__file__).with_name("viewer_assets")
TRACE_NAME = "trace.jsonl"
OUTCOME_NAME = "outcome.json"
EXPLAIN_NAME = "explain.json"  # `asppomdp explain RUN_DIR --viewer` writes it (bt.explain)
VIEWER_NAME = "viewer.html"
_FRAME_TYPES = {".jpg": "image/jpeg", ".jpeg": "image/jpeg", ".png": "image/png"}


@dataclass
class ViewerPage:
    """A page written: where, and what went into it."""

    path: Path
    trace: Path
    ticks: int
    frames: int
    warnings: list[str] = field(default_factory=list)


def locate(path: str | Path) -> Path:
    """The trace of ``path``: a run folder's ``trace.jsonl``, or ``path`` itself."""
    p = Path(path)
    if p.is_dir():
        trace = p / TRACE_NAME
        if not trace.is_file():
            raise AspPomdpError(f"{p}: no {TRACE_NAME} in this folder (not a run folder)")
        return trace
    if not p.exists():
        raise AspPomdpError(f"{p}: no such file or folder")
    return p


def default_page_path(trace: Path) -> Path:
    """``viewer.html`` beside a run's ``trace.jsonl``; ``<name>.html`` beside another trace."""
    return trace.with_name(VIEWER_NAME) if trace.name == TRACE_NAME else trace.with_suffix(".html")


def read_outcome(trace: Path) -> dict[str, Any] | None:
    """The ``outcome.json`` beside ``trace``, if there is one (errors name the file)."""
    p = trace.with_name(OUTCOME_NAME)
    if not p.is_file():
        return None
    try:
        doc = json.loads(p.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError) as exc:
        raise AspPomdpError(f"{p}: cannot read outcome: {exc}") from None
    except json.JSONDecodeError as exc:
        raise AspPomdpError(f"{p}: not JSON: {exc.msg} (line {exc.lineno})") from None
    if not isinstance(doc, dict):
        raise AspPomdpError(f"{p}: not an outcome document (a JSON object)")
    return doc


def viewer_data(
    trace_path: Path, outcome: dict[str, Any] | None = None
) -> tuple[dict[str, Any], list[str]]:
    """The page's data and the warnings met building it (frames that are missing)."""
    trace = load_trace(trace_path)
    if not trace.ticks:
        raise AspPomdpError(f"{trace_path}: the trace holds no tick")
    check_trace(trace_path, trace.nodes, trace.ticks, trace.world)
    nodes = [{"name": n["name"], "depth": n["depth"]} for n in trace.nodes]
    ids = [n["id"] for n in trace.nodes]
    status_names: list[str] = []
    statuses: list[str] = []
    board: list[dict[str, str]] = []
    entropy: list[float | None] = []
    p_absent: list[float | None] = []
    time_units: list[float | None] = []
    last_lines: dict[str, str] = {}
    for state in replay(trace.nodes, trace.ticks):
        codes = []
        for i in ids:
            s = state.statuses.get(i)
            if s is None:
                codes.append(".")
                continue
            if s not in status_names:
                status_names.append(s)
            codes.append(chr(65 + status_names.index(s)))
        statuses.append("".join(codes))
        lines = {k: board_line(k, v) for k, v in state.blackboard.items()}
        board.append({k: v for k, v in lines.items() if last_lines.get(k) != v})
        last_lines = lines
        bb = state.blackboard
        belief = bb.get("belief")
        entropy.append(_number(belief.get("entropy")) if isinstance(belief, dict) else None)
        p_absent.append(_number(bb.get("p_absent")))
        time_units.append(_number(bb.get("time_units")))
    viewer = [t.get("viewer") for t in trace.ticks]
    frames, warnings = _frames(trace_path, viewer)
    data = {
        "trace": trace_path.name,
        "ticks": [t["tick"] for t in trace.ticks],
        "nodes": nodes,
        "status_names": status_names,
        "marks": {s: _STATUS_MARK.get(s, "?") for s in status_names},
        "statuses": statuses,
        "board": board,
        "curves": {"entropy": entropy, "p_absent": p_absent, "time_units": time_units},
        "world": trace.world,
        "viewer": viewer,
        "frames": frames,
        "outcome": _outcome_summary(outcome),
        "warnings": warnings,
    }
    explanation = read_explanation(trace_path)
    if explanation is not None:
        data["explain"] = explanation
    return data, warnings


def read_explanation(trace: Path) -> dict[str, Any] | None:
    """What the page shows of the ``explain.json`` beside ``trace``, if there is one: each
    tick's sentence and the prior's reasons of each room (errors name the file)."""
    p = trace.with_name(EXPLAIN_NAME)
    if not p.is_file():
        return None
    try:
        doc = json.loads(p.read_text(encoding="utf-8"))
        prior = doc.get("prior") or {}
        rooms = [
            {
                "room": str(r["room"]),
                "weight": float(r["weight"]),
                "alpha": float(r["alpha"]),
                "beta": float(r["beta"]),
                "reasons": [str(x["text"]) for x in r["reasons"]],
            }
            for r in prior.get("rooms", [])
        ]
        sentences = {str(int(k)): str(v) for k, v in (doc.get("sentences") or {}).items()}
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise AspPomdpError(f"{p}: cannot read the explanation: {exc}") from None
    except (AttributeError, KeyError, TypeError, ValueError) as exc:
        raise AspPomdpError(f"{p}: not an explanation document ({exc!r})") from None
    return {"sentences": sentences, "rooms": rooms, "prior_tick": prior.get("tick")}


def check_trace(
    path: Path, nodes: Any, ticks: list[dict[str, Any]], world: dict[str, Any] | None
) -> None:
    """Raise an error naming the record and key of a trace the page cannot be built from: the
    tree's ``nodes``, each tick's ``tick``, ``statuses`` and ``changed`` (DESIGN 11), the
    ``world``'s plan."""

    def bad(where: str, what: str) -> AspPomdpError:
        return AspPomdpError(f"{path}: {where}: {what} (not a trace asppomdp wrote?)")

    if not isinstance(nodes, list) or not nodes:
        raise bad("the tree record", "'nodes' is not a list of nodes")
    for i, n in enumerate(nodes):
        typed = isinstance(n, dict) and isinstance(n.get("name"), str)
        if not (typed and isinstance(n.get("id"), int) and isinstance(n.get("depth"), int)):
            raise bad(f"the tree record's node {i}", "needs an int 'id', 'name' and 'depth'")
    for k, t in enumerate(ticks, start=1):
        where = f"tick record {k}"
        if not isinstance(t.get("tick"), int) or isinstance(t.get("tick"), bool):
            raise bad(where, "'tick' is not a whole number")
        statuses, changed = t.get("statuses"), t.get("changed")
        if not isinstance(statuses, dict) or not all(
            isinstance(v, str) and str(key).lstrip("-").isdigit() for key, v in statuses.items()
        ):
            raise bad(where, "'statuses' is not an object of node ids to status names")
        if not isinstance(changed, dict):
            raise bad(where, "'changed' is not an object of blackboard keys")
        if t.get("viewer") is not None and not isinstance(t["viewer"], dict):
            raise bad(where, "'viewer' is not an object")
    if world is None:
        return
    plan = world.get("plan") if isinstance(world, dict) else None
    if not isinstance(world, dict) or not isinstance(plan, dict):
        raise bad("the tree record's world", "'plan' is not an object")
    rows = plan.get("rows")
    if not (isinstance(rows, list) and rows and all(isinstance(r, str) for r in rows)):
        raise bad("the world's plan", "'rows' is not a list of text rows")
    if not isinstance(plan.get("legend"), dict):
        raise bad("the world's plan", "'legend' is not an object of letters to rooms")
    size = plan.get("cell_size_m")
    if isinstance(size, bool) or not isinstance(size, (int, float)) or not size > 0:
        raise bad("the world's plan", "'cell_size_m' is not a positive number")


def _number(v: Any) -> float | None:
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        return None
    return float(v) if math.isfinite(v) else None


def _frames(trace_path: Path, viewer: list[Any]) -> tuple[dict[str, str], list[str]]:
    """The camera frames the trace names, as ``data:`` URIs (relative to the trace's folder)."""
    frames: dict[str, str] = {}
    warnings: list[str] = []
    base = trace_path.parent
    for rec in viewer:
        scene = rec.get("scene") if isinstance(rec, dict) else None
        name = scene.get("frame") if isinstance(scene, dict) else None
        if not isinstance(name, str) or name in frames:
            continue
        p = base / name
        kind = _FRAME_TYPES.get(p.suffix.lower())
        if kind is None or not p.is_file():
            warnings.append(f"{p}: camera frame missing; the page shows the scene without it")
            frames[name] = ""
            continue
        frames[name] = f"data:{kind};base64,{base64.b64encode(p.read_bytes()).decode('ascii')}"
    return frames, warnings


_OUTCOME_KEYS = (
    "scenario", "sim", "seed", "target", "outcome", "claimed_cell", "true_cell", "error_cells",
    "success", "time_units", "path_length_m", "human_queries", "kb_revisions", "ticks",
)  # fmt: skip


def _outcome_summary(outcome: dict[str, Any] | None) -> dict[str, Any] | None:
    if outcome is None:
        return None
    return {k: outcome[k] for k in _OUTCOME_KEYS if k in outcome}


def _embed_json(data: dict[str, Any]) -> str:
    """JSON safe inside ``<script>``: no ``<`` (so no ``</script>`` or ``<!--``) and no
    ``://`` (so no address of any kind) outside escapes; both only occur inside strings."""
    try:
        text = json.dumps(data, separators=(",", ":"), ensure_ascii=False, allow_nan=False)
    except ValueError as exc:  # a NaN or infinity the trace should have summarised as text
        raise AspPomdpError(f"{data['trace']}: cannot embed the trace: {exc}") from None
    return text.replace("<", "\\u003c").replace("://", ":\\/\\/")


def render_page(data: dict[str, Any]) -> str:
    """The page's HTML, with its style, script and data inlined."""
    template = (ASSETS / "viewer.html").read_text(encoding="utf-8")
    style = (ASSETS / "viewer.css").read_text(encoding="utf-8")
    script = (ASSETS / "viewer.js").read_text(encoding="utf-8")
    world = data.get("world") or {}
    title = f"asppomdp viewer: {world.get('scenario', data['trace'])}"
    if world.get("target"):
        title += f", {world['target']}"
    parts = {
        "title": html.escape(title),
        "style": style,
        "data": _embed_json(data),
        "script": script,
    }
    # one pass, so a part's text is never searched for the next placeholder
    return re.sub(r"\{\{(title|style|data|script)\}\}", lambda m: parts[m.group(1)], template)


def write_viewer(
    trace_path: str | Path,
    out_path: str | Path | None = None,
    outcome: dict[str, Any] | None = None,
) -> ViewerPage:
    """Write the viewer of ``trace_path`` (default :func:`default_page_path`); ``outcome``
    defaults to the ``outcome.json`` beside the trace. Nothing is written on an error."""
    trace = Path(trace_path)
    out = default_page_path(trace) if out_path is None else Path(out_path)
    if out.is_dir():
        raise AspPomdpError(f"{out}: a folder; name the page's file")
    if out.parent.exists() and not out.parent.is_dir():
        raise AspPomdpError(f"{out}: {out.parent} is a file, not a folder")
    if not out.parent.is_dir():
        raise AspPomdpError(f"{out}: folder {out.parent} does not exist")
    if outcome is None:
        outcome = read_outcome(trace)
    data, warnings = viewer_data(trace, outcome)
    page = render_page(data)
    try:
        out.write_text(page, encoding="utf-8")
    except OSError as exc:
        raise AspPomdpError(f"{out}: cannot write the viewer: {exc.strerror}") from None
    n_frames = sum(1 for v in data["frames"].values() if v)
    return ViewerPage(out, trace, len(data["ticks"]), n_frames, warnings)


__all__ = ["ViewerPage", "default_page_path", "locate", "viewer_data", "write_viewer"]
