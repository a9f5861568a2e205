"""The mission's behaviour tree (DESIGN 8) and its offline renderings.

::

    Mission (sequence)
      Query KB → Generate prior → Merge prior
      Search until decided (repeat)
        Search step (sequence)
          Refresh prior if KB revised (selector): KB unchanged? | re-query, regenerate, re-merge
          Ask human if needed (selector): No need to ask? | Ask human
          [Plan rooms, with --planner asp] → Select VS action → Navigate → Process scene (SP-POMDP)
          → Update beliefs, existence and KB → Check termination
"""

from __future__ import annotations

import shutil
import subprocess
from collections.abc import Callable
from typing import Any

import py_trees

from asppomdp.errors import AspPomdpError
from bt import behaviours as b


class MissionTree(py_trees.trees.BehaviourTree):
    """py_trees' tree, ticked as py_trees ticks it, but without the walk over every node that
    py_trees 2.x makes after each tick for its visitors when there are none (a mission ticks
    about 80 times, the trace adds its visitor when it is written)."""

    def tick(
        self,
        pre_tick_handler: Callable[[py_trees.trees.BehaviourTree], None] | None = None,
        post_tick_handler: Callable[[py_trees.trees.BehaviourTree], None] | None = None,
    ) -> None:
        if self.visitors:
            super().tick(pre_tick_handler, post_tick_handler)
            return
        if pre_tick_handler is not None:
            pre_tick_handler(self)
        for handler in self.pre_tick_handlers:
            handler(self)
        for _ in self.root.tick():
            pass
        for handler in self.post_tick_handlers:
            handler(self)
        if post_tick_handler is not None:
            post_tick_handler(self)
        self.count += 1


def build_tree(planner: str = "none") -> py_trees.behaviour.Behaviour:
    """The mission tree; renders offline (no mission needed until ``setup``). With
    ``planner="asp"``, "Plan rooms" comes before "Select VS action", which searches the plan's
    current room."""
    refresh = py_trees.composites.Selector(
        "Refresh prior if KB revised",
        memory=False,
        children=[
            b.KBUnchanged("KB unchanged?"),
            py_trees.composites.Sequence(
                "Re-query after revision",
                memory=True,
                children=[
                    b.QueryKB("Query KB again"),
                    b.GeneratePrior("Regenerate prior"),
                    b.MergePrior("Re-merge prior"),
                ],
            ),
        ],
    )
    ask = py_trees.composites.Selector(
        "Ask human if needed",
        memory=False,
        children=[b.NoNeedToAsk("No need to ask?"), b.AskHuman("Ask human")],
    )
    step = py_trees.composites.Sequence(
        "Search step",
        memory=True,
        children=[
            refresh,
            b.LookForHuman("Look for a human"),
            ask,
            *([b.PlanRooms("Plan rooms")] if planner == "asp" else []),
            (
                b.SelectPlannedVSAction("Select VS action")
                if planner == "asp"
                else b.SelectVSAction("Select VS action")
            ),
            b.Navigate("Navigate"),
            b.ProcessScene("Process scene (SP-POMDP)"),
            b.UpdateBeliefs("Update beliefs, existence and KB"),
            b.CheckTermination("Check termination"),
        ],
    )
    return py_trees.composites.Sequence(
        "Mission",
        memory=True,
        children=[
            b.QueryKB("Query KB"),
            b.GeneratePrior("Generate prior"),
            b.MergePrior("Merge prior"),
            b.SearchUntilDecided(
                "Search until decided",
                child=py_trees.composites.Selector(
                    "Search step, or record its failure",
                    memory=False,
                    children=[step, b.RecordFailedStep("Record failed step")],
                ),
            ),
        ],
    )


def blackboard_keys(root: py_trees.behaviour.Behaviour) -> list[dict[str, Any]]:
    """Every blackboard key the tree's behaviours declare, with the behaviours that WRITE it
    and those that READ it (tree order)."""
    keys: dict[str, dict[str, list[str]]] = {}
    for node in root.iterate():
        for client in node.blackboards:
            for access, names in (("writers", client.write), ("readers", client.read)):
                for name in names:
                    entry = keys.setdefault(name.lstrip("/"), {"writers": [], "readers": []})
                    if node.name not in entry[access]:
                        entry[access].append(node.name)
    return [{"key": k, **v} for k, v in sorted(keys.items())]


def _blackboard_text(root: py_trees.behaviour.Behaviour) -> str:
    lines = ["", "Blackboard (key: written by -> read by)"]
    for entry in blackboard_keys(root):
        readers = ", ".join(entry["readers"]) or "(the trace)"
        lines.append(f"  {entry['key']}: {', '.join(entry['writers'])} -> {readers}")
    return "\n".join(lines) + "\n"


def render(root: py_trees.behaviour.Behaviour, fmt: str, blackboard: bool = False) -> str | bytes:
    """The tree as ``ascii``, ``unicode``, ``dot`` text, or ``svg`` (needs graphviz's dot); with
    ``blackboard``, the keys with their writers and readers too (as a list after the text
    trees, as nodes and edges in dot and svg)."""
    if fmt == "ascii":
        text = py_trees.display.ascii_tree(root)
        return text + _blackboard_text(root) if blackboard else text
    if fmt == "unicode":
        text = py_trees.display.unicode_tree(root)
        return text + _blackboard_text(root) if blackboard else text
    dot = py_trees.display.dot_tree(root, with_blackboard_variables=blackboard).to_string()
    if fmt == "dot":
        return dot
    if fmt == "svg":
        exe = shutil.which("dot")
        if exe is None:
            raise AspPomdpError(
                "--format svg needs graphviz's `dot` on PATH (e.g. apt-get install graphviz); "
                "use --format dot and render it elsewhere"
            )
        done = subprocess.run([exe, "-Tsvg"], input=dot.encode(), capture_output=True, check=False)
        if done.returncode != 0:
            raise AspPomdpError(f"dot failed: {done.stderr.decode(errors='replace').strip()}")
        return done.stdout
    raise AspPomdpError(f"--format: unknown format {fmt!r} (ascii, unicode, dot, svg)")
