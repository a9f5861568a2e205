"""``asppomdp kb SCENARIO [--tell ATOM ...] [--step N] [--kb FILE] [--explain ATOM]``: the KB's
answer set, or why one atom is in it or not (:mod:`reasoning.explain`).

Prints every atom of the answer set up to step N in clingo's syntax (statics, fluents, and the
atoms of the scenario's rule files) and the conflicts telling the atoms caused (DESIGN 9). Told
atoms are parsed with :func:`reasoning.facts.parse_atom`, which refuses anything but one atom
``[-]holds(F, I)``: a refused atom is exit status 2, before the KB (or its journal) is touched.
"""

from __future__ import annotations

import argparse

from asppomdp.errors import KBError
from bt.cli._common import add_json_flag, print_json


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("kb", help="the KB's answer set, after telling it facts")
    p.add_argument("scenario", help="scenario file or bundled name")
    p.add_argument(
        "--tell",
        metavar="ATOM",
        action="append",
        default=[],
        help="a fact to tell, e.g. 'holds(in(printer1,office),2)' (repeatable)",
    )
    p.add_argument("--step", type=int, help="show the answer set up to this step")
    p.add_argument("--kb", metavar="FILE", help="SQLite KB journal to read and extend")
    p.add_argument("--seed", type=int, help="RNG seed of the world (default: the scenario's)")
    p.add_argument(
        "--explain",
        metavar="ATOM",
        help="why ATOM is in the answer set or not, e.g. '-clmbstair(peoplebot)'",
    )
    p.add_argument(
        "--depth", type=int, default=3, help="levels of reasons under --explain (default 3)"
    )
    add_json_flag(p)
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from bt.knowledge import build_kb
    from bt.streams import RandomStreams
    from reasoning.explain import explain_atom, parse_explained_atom
    from reasoning.facts import parse_atom
    from robot.scenario.load import load_scenario
    from robot.scenario.worlds import build_world

    told = [parse_atom(text) for text in args.tell]
    explained = parse_explained_atom(args.explain) if args.explain is not None else None
    if args.depth < 0:
        raise KBError(f"--depth {args.depth}: not a number of levels >= 0")
    if args.step is not None and args.step < 1:
        raise KBError(f"--step {args.step}: steps count from 1")
    scenario = load_scenario(args.scenario)
    seed = scenario.seed if args.seed is None else args.seed
    world = build_world(scenario, RandomStreams.from_seed(seed).world)
    kb = build_kb(scenario, world, args.kb)
    try:
        conflicts = kb.tell(*told, source="user") if told else []
        step = args.step or max([kb.current_step, 1, *(a.arguments[1].number for a in told)])
        atoms = sorted(kb.answer_set(step))
        explanation = None
        if explained is not None:
            explanation = explain_atom(kb.model(), kb.rule_files, explained, kb.facts, args.depth)
    finally:
        kb.close()
    if explanation is not None:
        if args.json:
            print_json({"explain": explanation.to_json(), "step": step})
        else:
            print("\n".join(explanation.lines()))
        return 0
    doc = {"atoms": atoms, "conflicts": [c.to_json() for c in conflicts], "step": step}
    if args.json:
        print_json(doc)
        return 0
    for atom in atoms:
        print(atom)
    for c in conflicts:
        print(f"% conflict at step {c.step}: {c.reason}")
    return 0
