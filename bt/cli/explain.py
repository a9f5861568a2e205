"""``asppomdp explain RUN_DIR [--tick N] [--target T] [--why W] [--why-not ROOM_OR_CELL]``.

Why the mission of a run folder acted as it did: the prior's reasons, each VS decision's
candidates, each question, the ending (:mod:`bt.explain`). The mission is re-run from
``outcome.json`` on demand; a run is never slowed to explain it. A run from a KB journal is
re-run from a copy of it cut back to the run's start; the journal is only read. A folder that
is not a run's, a tick out of range, a target not the run's, an unknown room or cell, a journal
that cannot be cut back: exit status 2.
"""

from __future__ import annotations

import argparse
import re
from pathlib import Path
from typing import Any

from asppomdp.jsonio import plain
from bt.cli._common import add_json_flag, print_json

_CELL = re.compile(r"^\s*(\d+)\s*,\s*(\d+)\s*$")


def add_parser(sub: argparse._SubParsersAction) -> None:
    from bt.explain.document import WHY

    p = sub.add_parser("explain", help="why a run acted as it did: prior, actions, ending")
    p.add_argument("run_dir", help="a run folder (outcome.json, trace.jsonl)")
    p.add_argument("--tick", type=int, help="the decisions and questions of this tick only")
    p.add_argument("--target", help="the run's target (a run folder holds one)")
    p.add_argument("--why", choices=WHY, help="one part of the explanation only")
    p.add_argument(
        "--why-not", metavar="ROOM_OR_CELL", help="why ROOM not first, or why not CELL (ROW,COL)"
    )
    p.add_argument("--scenario", help="the run's scenario file, if not a bundled one")
    p.add_argument(
        "--kb",
        metavar="FILE",
        help="the KB journal a --kb run started from, if not where its outcome says (only read)",
    )
    p.add_argument(
        "--viewer",
        action="store_true",
        help="also write explain.json in the run folder and its viewer.html with the sentences",
    )
    add_json_flag(p)
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from bt.explain.document import build_document, select, text_lines, why_not_cell, why_not_room
    from bt.explain.rerun import ExplainError, open_run, rerun

    rf = open_run(args.run_dir, args.scenario)
    target = rf.outcome["target"]
    several = [t["target"] for t in rf.outcome.get("targets", ())]
    if len(several) > 1:  # the explanations' priors, scores and endings are one target's
        raise ExplainError(
            f"{args.run_dir}: explain takes a mission of one target; this one searched "
            f"{', '.join(several)}"
        )
    if args.target is not None and args.target != target:
        raise ExplainError(f"--target {args.target!r}: the run's target is {target!r}")
    n = len(rf.trace_ticks)
    if args.tick is not None and not 1 <= args.tick <= n:
        raise ExplainError(f"--tick {args.tick}: the run has ticks 1 to {n}")
    plan = rf.scenario.floorplan
    cell = room = None
    if args.why_not is not None:
        m = _CELL.match(args.why_not)
        rows, cols = plan.room_index.shape
        if m is not None:
            cell = (int(m[1]), int(m[2]))
            if not (cell[0] < rows and cell[1] < cols):
                raise ExplainError(f"--why-not {args.why_not}: no such cell ({rows}x{cols} map)")
        elif args.why_not in plan.rooms:
            room = args.why_not
        else:
            raise ExplainError(
                f"--why-not {args.why_not!r}: not a room ({', '.join(plan.rooms)}) or ROW,COL"
            )
    r = rerun(rf, journal=args.kb)
    doc = build_document(r, args.tick)
    if cell is not None:
        doc["why_not_cell"] = why_not_cell(r, cell)
    if room is not None:
        doc["why_not_room"] = why_not_room(r, doc, room)
    if args.viewer:
        _write_viewer(rf.folder, doc)
    doc = select(doc, args.tick, args.why)
    if args.json:
        print_json(doc)
    else:
        print("\n".join(text_lines(doc)))
    return 0


def _write_viewer(folder: Path, doc: dict[str, Any]) -> None:
    """explain.json (the whole explanation) and the folder's viewer page, which shows it."""
    import json

    from asppomdp.errors import AspPomdpError
    from bt.record.viewer import EXPLAIN_NAME, TRACE_NAME, write_viewer

    path = folder / EXPLAIN_NAME
    try:
        path.write_text(json.dumps(doc, indent=2, default=plain) + "\n", encoding="utf-8")
    except OSError as exc:
        raise AspPomdpError(f"{path}: cannot write the explanation: {exc.strerror}") from None
    write_viewer(folder / TRACE_NAME)
