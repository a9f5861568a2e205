"""The explanation of a re-run mission (:mod:`bt.explain.rerun`): one JSON document, and text.

Keys (DESIGN 9, ``asppomdp explain``): ``run`` (what was re-run), ``prior`` (the prior in force
at the tick asked about: each room's weight with its necessary reasons,
:func:`reasoning.reasons.prior_reasons`), ``actions`` (each VS decision: ``tick``, ``chosen``,
``candidates`` with expected information gain, travel and look time and the policy's score,
and ``sp``: the scene processor's choices against the next best), ``questions`` (each trigger:
asked or not, and why), ``ending`` and ``sentences`` (tick -> the one sentence of that tick's
action or question). Sentences are templates filled with numbers from the run.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from bt.explain.rerun import Decision, ExplainError, Rerun
from bt.knowledge import build_kb, world_objects
from reasoning.kb import KnowledgeBase, Report
from reasoning.reasons import prior_reasons

WHY = ("prior", "action", "question", "ending")


def _cell(c: Sequence[int]) -> str:
    return f"({int(c[0])},{int(c[1])})"


def mission_kb(r: Rerun) -> KnowledgeBase:
    """The mission's KB rebuilt from the scenario and what the mission told it (the KB's
    tells, in their steps' order), for the reasons of its priors."""
    run = r.run
    kb = build_kb(run.scenario, run.world, None)
    initial = {f.atom for f in kb.facts}
    later = [f for f in run.mission.kb.facts if f.atom not in initial]
    for step in sorted({f.step for f in later}):
        kb.tell(*[Report(f.atom, f.source, f.confidence) for f in later if f.step == step])
    return kb


def prior_section(r: Rerun, tick: int | None) -> dict[str, Any]:
    """The prior in force at ``tick`` (default the first) with each room's reasons."""
    priors = r.recording.priors
    if not priors:
        return {"tick": None, "kb_step": None, "rooms": [], "text": "No prior was generated."}
    chosen = priors[0]
    if tick is not None:
        before = [p for p in priors if p["tick"] <= tick]
        chosen = before[-1] if before else priors[0]
    run = r.run
    t, world = run.world.target, run.world
    kb = mission_kb(r)
    try:
        prior, rows = prior_reasons(
            kb, t.name, t.cls, world.hierarchy, world.floorplan.rooms, world_objects(world),
            chosen["kb_step"],
        )  # fmt: skip
    finally:
        kb.close()
    best = int(np.argmax(prior.dirichlet))
    text = (
        f"At tick {chosen['tick']} (KB step {chosen['kb_step']}) the prior put {t.name} most "
        f"likely in {prior.rooms[best]} (p(E_k|D) = {prior.dirichlet[best]:.3f}); "
        f"p(absent) = {prior.p_absent:.3f}."
    )
    return {
        "tick": chosen["tick"],
        "kb_step": chosen["kb_step"],
        "p_absent": prior.p_absent,
        "rooms": [row.to_json() for row in rows],
        "text": text,
    }


def _action_text(d: Decision) -> str:
    chosen = next((c for c in d.candidates if c["index"] == d.chosen), None)
    if chosen is None:
        return f"Tick {d.tick}: no reachable view was left."
    room = chosen["room"] or "the hallway"
    text = (
        f"Tick {d.tick}: look at {_cell(chosen['look_at'])} in {room} from "
        f"{_cell(chosen['viewpoint'])}: expected information gain {chosen['info_gain']:.3f} "
        f"nats over {chosen['time_units']:.2f} time units (travel {chosen['travel_units']:.2f}, "
        f"look {chosen['look_units']:.2f}), {d.score_name} = {chosen['score']:.4f}"
    )
    rivals = [c for c in d.candidates if c["index"] != d.chosen]
    if rivals:
        nxt = min(rivals, key=lambda c: c["rank"])
        text += (
            f", ranked {chosen['rank']} against {_cell(nxt['look_at'])} in "
            f"{nxt['room'] or 'the hallway'} at {nxt['score']:.4f}"
        )
    return text + "."


def _sp_text(step: Any) -> str:
    def name(a: dict[str, Any]) -> str:
        if a["kind"] == "apply":
            return f"apply {a['operator']} to region {a['region']}"
        if a["kind"] == "declare":
            return f"declare the target in region {a['region']}"
        return "declare the target not here"

    def cost(a: dict[str, Any]) -> str:
        return f", cost {a['cost_units']:.2f}" if a["kind"] == "apply" else ""

    text = f"Tick {step.tick}: the scene processor chose to {name(step.chosen)} (value "
    text += f"{step.chosen['value']:.3f}{cost(step.chosen)})"
    if step.next_best is not None:
        nb = step.next_best
        text += f" over {name(nb)} ({nb['value']:.3f}{cost(nb)})"
    return text + "."


def _question_text(q: dict[str, Any]) -> str:
    h, th = q["entropy"], q["threshold"]
    if q["asked"]:
        return (
            f"Tick {q['tick']}: asked a human, who was near, because the belief's normalised "
            f"entropy {h:.3f} was above the threshold {th:.3f}."
        )
    if not q["human_near"]:
        return f"Tick {q['tick']}: no question: no human was near (entropy {h:.3f})."
    if h <= th:
        return (
            f"Tick {q['tick']}: no question: the belief's normalised entropy {h:.3f} was not "
            f"above the threshold {th:.3f}."
        )
    return (
        f"Tick {q['tick']}: no question: answered already, and the room belief had moved only "
        f"{q['belief_moved']:.3f} (total variation) since, not more than {q['reask_tv']:.3f} "
        "(the re-ask rule)."
    )


def actions_section(r: Rerun) -> list[dict[str, Any]]:
    out = []
    sp_by_look: dict[int, list[Any]] = {}
    for s in r.recording.sp_steps:
        sp_by_look.setdefault(s.look, []).append(s)
    for n, d in enumerate(r.recording.decisions):
        chosen = next((c for c in d.candidates if c["index"] == d.chosen), None)
        out.append(
            {
                "tick": d.tick,
                "robot_cell": list(d.robot_cell),
                "score": d.score_name,
                "chosen": chosen,
                "candidates": d.candidates,
                "room_best": d.room_best,
                "belief_entropy": d.belief_entropy,
                "text": _action_text(d),
                "sp": [
                    {
                        "tick": s.tick,
                        "chosen": s.chosen,
                        "next_best": s.next_best,
                        "text": _sp_text(s),
                    }
                    for s in sp_by_look.get(n, [])
                ],
            }
        )
    return out


def questions_section(r: Rerun) -> list[dict[str, Any]]:
    asked = [e for e in r.outcome.get("events", []) if e.get("event") == "question"]
    out = []
    for q in r.recording.triggers:
        item = dict(q, text=_question_text(q))
        if q["asked"] and asked:
            item["answer"] = asked.pop(0)
        out.append(item)
    return out


def ending_section(r: Rerun) -> dict[str, Any]:
    doc, m, rec = r.outcome, r.run.mission, r.recording
    c = m.config
    outcome = doc["outcome"]
    out: dict[str, Any] = {"outcome": outcome, "time_units": doc.get("time_units")}
    path = [{"tick": i + 1, "p_absent": p} for i, p in enumerate(rec.p_absent)]
    moved = sorted(
        rec.looks, key=lambda look: -abs(look["p_absent_after"] - look["p_absent_before"])
    )
    if outcome == "found":
        cell = doc.get("claimed_cell")
        room = m.plan.room_of(tuple(cell)) if cell else None
        # the look that raised the belief's peak most: the scene whose answers made the find
        last = max(
            rec.looks, key=lambda look: look["belief_max_after"] - look["belief_max_before"],
            default=None,
        )  # fmt: skip
        out.update(
            claimed_cell=cell,
            room=room,
            belief=doc.get("belief_max"),
            found_threshold=c.found_threshold,
            operators=last["operators"] if last else [],
            deciding_look_tick=last["tick"] if last else None,
        )
        answers = ", ".join(
            f"{o['operator']} on region {o['region']} {'fired' if o['detected'] else 'did not'}"
            for o in out["operators"]
        )
        out["text"] = (
            f"Found in {room} at {_cell(cell) if cell else '?'}: the belief there reached "
            f"{doc.get('belief_max', 0.0):.3f}, above the bound {c.found_threshold:.3f}"
            + (
                f"; the look of tick {last['tick']} raised it from {last['belief_max_before']:.3f} "
                f"to {last['belief_max_after']:.3f}, its operators: {answers}."
                if last is not None and answers
                else "."
            )
        )
    elif outcome == "absent":
        out.update(
            p_absent=doc.get("p_absent"),
            absent_threshold=c.absent_threshold,
            p_absent_path=path,
            moved_most=moved[:3],
        )
        top = "; ".join(
            f"the look at tick {look['tick']} took it from {look['p_absent_before']:.3f} to "
            f"{look['p_absent_after']:.3f}"
            for look in moved[:3]
        )
        out["text"] = (
            f"Judged absent: p(absent) reached {doc.get('p_absent', 0.0):.3f} (bound "
            f"{c.absent_threshold:.3f})" + (f"; {top}." if top else ".")
        )
    else:
        out.update(
            time_limit_units=c.time_limit_units,
            belief_max=doc.get("belief_max"),
            p_absent=doc.get("p_absent"),
            best_cell=doc.get("claimed_cell"),
        )
        out["text"] = (
            f"Timed out at {doc.get('time_units', 0.0):.2f} time units (limit "
            f"{c.time_limit_units}): the best cell held {doc.get('belief_max', 0.0):.3f} of the "
            f"belief (bound {c.found_threshold:.3f}) and p(absent) was "
            f"{doc.get('p_absent', 0.0):.3f} (bound {c.absent_threshold:.3f})."
        )
    return out


def sentences(actions: list[dict[str, Any]], questions: list[dict[str, Any]]) -> dict[int, str]:
    """Tick -> the one sentence of its action, else of its question (the viewer's line)."""
    out: dict[int, str] = {}
    for q in questions:
        out.setdefault(q["tick"], q["text"])
    for a in actions:
        out[a["tick"]] = a["text"]
        for s in a["sp"]:
            out.setdefault(s["tick"], s["text"])
    return dict(sorted(out.items()))


def why_not_room(r: Rerun, doc: dict[str, Any], room: str) -> dict[str, Any]:
    """Why ``room`` was searched when it was and not first: its prior, what lowered it, and
    what going there at the first decision would have cost."""
    rows = {row["room"]: row for row in doc["prior"]["rooms"]}
    row = rows[room]
    lowered = [x for x in row["reasons"] if x["weight_without"] > row["weight"]]
    actions = doc["actions"]
    first = next(
        (a for a in actions if a["chosen"] is not None and a["chosen"]["room"] == room), None
    )
    ranked = sorted(rows.values(), key=lambda x: -x["dirichlet"])
    rank = [x["room"] for x in ranked].index(room) + 1
    parts = [
        f"{room}'s prior was p(E|D) = {row['dirichlet']:.3f} (rank {rank} of {len(ranked)}), "
        f"p(E_{room}|B) = {row['weight']:.3f}"
    ]
    if lowered:
        parts.append("lowered by: " + " ".join(x["text"] for x in lowered))
    cost = None
    if actions and actions[0]["room_best"].get(room) is not None:
        best, chosen = actions[0]["room_best"][room], actions[0]["chosen"]
        cost = {"first_decision": best, "chosen": chosen}
        if chosen is not None and chosen["room"] != room:
            parts.append(
                f"at the first decision (tick {actions[0]['tick']}) its best look, "
                f"{_cell(best['look_at'])}, would have taken {best['time_units']:.2f} time units "
                f"for {best['info_gain']:.3f} nats ({best['score']:.4f}, rank {best['rank']}), "
                f"against {chosen['score']:.4f} for {_cell(chosen['look_at'])} in "
                f"{chosen['room'] or 'the hallway'}"
            )
    closed = [e for e in r.outcome.get("events", []) if e.get("room") == room]
    if closed:
        parts.append(f"events about it: {', '.join(e['event'] for e in closed)}")
    if first is not None:
        parts.append(f"it was first searched at tick {first['tick']}")
    else:
        parts.append("it was never searched")
    return {
        "room": room,
        "prior": row,
        "lowered_by": lowered,
        "first_searched_tick": first["tick"] if first else None,
        "cost": cost,
        "text": "; ".join(parts) + ".",
    }


def why_not_cell(r: Rerun, cell: tuple[int, int]) -> dict[str, Any]:
    """Why the target was not claimed at ``cell``: its belief at the end against the bound,
    and the looks that saw it."""
    m = r.run.mission
    grid = m.search.grid
    belief = m.belief_map()
    p = float(belief[cell])
    looks = []
    for t in r.trace_ticks:
        action = (t.get("viewer") or {}).get("action")
        if action and [cell[0], cell[1]] in action.get("visible", []):
            looks.append(t["tick"])
    room = m.plan.room_of(cell)
    if not grid.state_mask[cell]:
        text = f"{_cell(cell)} is not a cell the target could be in (a wall, door or hallway "
        text += "cell, or a room found closed)."
    else:
        c = m.config
        text = (
            f"{_cell(cell)} in {room} held {p:.3f} of the belief at the end, not above the "
            f"bound {c.found_threshold:.3f}"
        )
        text += (
            f"; looks that saw it: ticks {', '.join(map(str, looks))}."
            if looks
            else ("; no look saw it.")
        )
    claimed = r.outcome.get("claimed_cell")
    if claimed is not None and list(claimed) == [cell[0], cell[1]]:
        text = f"{_cell(cell)} was claimed ({r.outcome['outcome']})."
    return {"cell": list(cell), "room": room, "belief": p, "seen_at_ticks": looks, "text": text}


def build_document(r: Rerun, tick: int | None = None) -> dict[str, Any]:
    """The whole explanation of the re-run mission (module docstring)."""
    n = len(r.trace_ticks)
    if tick is not None and not 1 <= tick <= n:
        raise ExplainError(f"--tick {tick}: the run has ticks 1 to {n}")
    actions = actions_section(r)
    questions = questions_section(r)
    doc = {
        "run": {
            "folder": str(r.folder),
            **{k: r.outcome.get(k) for k in ("scenario", "sim", "seed", "target", "outcome")},
            "ticks": n,
        },
        "prior": prior_section(r, tick),
        "actions": actions,
        "questions": questions,
        "ending": ending_section(r),
        "sentences": {str(k): v for k, v in sentences(actions, questions).items()},
    }
    return doc


def select(doc: dict[str, Any], tick: int | None, why: str | None) -> dict[str, Any]:
    """``doc`` restricted to ``tick`` (the decisions and questions of that tick) and ``why``."""
    out = dict(doc)
    if tick is not None:
        out["actions"] = [a for a in doc["actions"] if a["tick"] == tick]
        out["questions"] = [q for q in doc["questions"] if q["tick"] == tick]
        out["sentences"] = {k: v for k, v in doc["sentences"].items() if int(k) == tick}
    keep = {"prior": "prior", "action": "actions", "question": "questions", "ending": "ending"}
    if why is not None:
        for w, key in keep.items():
            if w != why:
                out.pop(key, None)
    return out


def text_lines(doc: dict[str, Any]) -> list[str]:
    """The plain-text explanation: a sentence a line, under a heading a section."""
    run = doc["run"]
    lines = [
        f"{run['scenario']} / {run['sim']} seed {run['seed']}: {run['target']} "
        f"{run['outcome']} in {run['ticks']} ticks"
    ]
    if "prior" in doc:
        lines += ["", "Prior", "  " + doc["prior"]["text"]]
        for row in doc["prior"]["rooms"]:
            lines.append(
                f"  {row['room']}: p(E|B) = {row['weight']:.3f}, alpha = {row['alpha']:.3f}, "
                f"beta = {row['beta']:.3f}, {len(row['reasons'])} reason(s)"
            )
            lines += [f"    - {x['text']}" for x in row["reasons"]]
    if "actions" in doc:
        lines += ["", "Actions"]
        for a in doc["actions"]:
            lines.append("  " + a["text"])
            lines += ["    " + s["text"] for s in a["sp"]]
    if "questions" in doc:
        lines += ["", "Questions"] + ["  " + q["text"] for q in doc["questions"]]
    if "ending" in doc:
        lines += ["", "Ending", "  " + doc["ending"]["text"]]
    for key in ("why_not_room", "why_not_cell"):
        if key in doc:
            lines += ["", "Why not", "  " + doc[key]["text"]]
    return lines
