"""Asking a human during a mission (paper section 3.5, DESIGN 6 human feedback and asking again).

:class:`Asking` holds what the mission's questions depend on from one step to the next: whether
a human is near this step (the simulation's draw, made once a step by "Look for a human"), the
rooms a human has answered for, and the room belief once the last "where" answer was taken in
(the re-ask rule: a "where" question already answered is asked again only once the room belief
has moved by more than ``reask_tv``, total variation, from it; a room found closed may still be
asked about, once). It chooses the question (:func:`pomdp.human.choose_question`) and tells the
KB the answer; the mission supplies the truth the simulated human knows and charges the time.
"""

from __future__ import annotations

import math
from collections.abc import Set
from typing import Any

import numpy as np

from bt.knowledge import MissionKB
from pomdp.grid_model import FloatArray, SearchGrid
from pomdp.human import Answer, Question, SimulatedHuman, choose_question, normalized_entropy


class Asking:
    """The mission's questions to ``human``, a simulated human."""

    def __init__(self, human: SimulatedHuman, answered_access: set[str] | None = None) -> None:
        self.human = human
        self.near = False
        self.reason = ""  # why the last trigger asked or did not
        # rooms a human has answered "accessible?" for: a mission's targets share one set
        self.answered_access: set[str] = set() if answered_access is None else answered_access
        # the room belief once the last "where" answer was taken in (None: none heard yet), and
        # whether the next merge is that answer's
        self._heard_rooms: FloatArray | None = None
        self._heard_pending = False
        # every trigger so far: (the step's presence draw, H, a human near) (decides_as); the
        # last draw and the settings the triggers were decided with
        self.triggers: list[tuple[float, float, bool]] = []
        self._draw = math.inf
        self._presence_prob = 0.0
        self._threshold = 1.0
        self._reask_tv: float | None = None

    def look(self, rng: np.random.Generator, presence_prob: float) -> bool:
        """Draw whether a human is near for this step (the human stream)."""
        self._draw, self._presence_prob = float(rng.random()), presence_prob
        self.near = self._draw < presence_prob
        return self.near

    def heard_look(self, other: Asking) -> None:
        """Take ``other``'s draw for this step as this one's (a mission asks for one of its
        targets; the human is near or away for all of them)."""
        self._draw, self._presence_prob, self.near = other._draw, other._presence_prob, other.near

    def belief_moved(self, rooms_now: FloatArray) -> float | None:
        """Total variation between the room belief ``rooms_now`` and the one once the last
        "where" answer was taken in (None if no such answer was heard)."""
        if self._heard_rooms is None or self._heard_pending:
            return None
        return 0.5 * float(np.abs(rooms_now - self._heard_rooms).sum())

    def need(
        self,
        present: bool,
        belief: FloatArray,
        rooms_now: FloatArray,
        closed_rooms_seen: Set[str],
        entropy_threshold: float,
        reask_tv: float | None,
    ) -> bool:
        """The entropy trigger with the re-ask rule (module docstring); draws nothing."""
        h = normalized_entropy(belief)
        need = present and h > entropy_threshold
        self.triggers.append((self._draw, h, present))
        self._threshold, self._reask_tv = entropy_threshold, reask_tv
        reason = (
            f"human {'near' if present else 'away'}, H/lnN={h:.2f} "
            f"(threshold {entropy_threshold:.2f})"
        )
        tv, limit = self.belief_moved(rooms_now), reask_tv
        if need and limit is not None and tv is not None and tv <= limit:
            if not closed_rooms_seen - self.answered_access:
                need = False
                reason += f", answered and belief moved {tv:.2f} <= {limit:.2f}"
        self.reason = reason
        return need

    def decides_as(
        self, presence_prob: float, entropy_threshold: float, reask_tv: float | None
    ) -> bool:
        """Whether a mission with these human settings, the same seed and all else the same,
        would have decided every trigger so far as this one did, and so is this mission, draw
        for draw (the settings are read nowhere else, and the presence draw is made whatever
        they are): the same "a human near and ``H`` above the threshold" at each trigger (the
        step's presence draw below the presence probability), and the same re-ask bound if any
        trigger got that far."""
        p, t = self._presence_prob, self._threshold
        got_far = False
        for draw, h, present in self.triggers:
            if present != (draw < p):
                return False  # told of a human the draw did not make: nothing to go on
            here = present and h > t
            if here != (draw < presence_prob and h > entropy_threshold):
                return False
            got_far = got_far or here
        return not got_far or reask_tv == self._reask_tv

    def threshold_range(self) -> tuple[float, float]:
        """``(lo, hi)``: every entropy threshold ``t`` with ``lo <= t < hi`` would have made each
        trigger so far decide as it did (:meth:`decides_as` at this presence probability: no
        ``H`` of a trigger with a human near lies between ``t`` and this mission's threshold).
        Infinite bounds: no trigger on that side."""
        t = self._threshold
        near = [h for _, h, present in self.triggers if present]
        return max((h for h in near if h <= t), default=-math.inf), min(
            (h for h in near if h > t), default=math.inf
        )

    def question(
        self,
        belief: FloatArray,
        grid: SearchGrid,
        closed_rooms_seen: Set[str],
        room_prior: FloatArray | None,
    ) -> Question:
        # a room found closed is doubtful until a human has answered for it once
        doubtful = sorted(closed_rooms_seen - self.answered_access)
        return choose_question(belief, grid, doubtful, room_prior)

    def take_in(
        self,
        kb: MissionKB,
        a: Answer,
        rooms_now: FloatArray,
        confidence: float,
        fixed_kb: bool,
        target: str | None = None,
    ) -> tuple[bool, dict[str, Any]]:
        """Tell ``kb`` the answer ``a`` about ``target`` (by default the KB's) (a fixed KB
        learns no location); whether a fact was told (a revision is due) and the question's
        event for the mission's log."""
        q = a.question
        told = False
        about = kb.target if target is None else target
        if not a.unknown:
            if q.kind == "where" and a.room is not None and not fixed_kb:
                # an answer the KB already holds is the same source heard again: no new fact,
                # and no revision (a re-merge would pull the belief back toward the prior)
                told = kb.tell_location(about, a.room, "human", confidence)
            elif q.kind == "accessible" and q.room is not None and a.accessible is not None:
                kb.tell_accessible(q.room, a.accessible, "human", confidence)
                self.answered_access.add(q.room)
                told = True
        if q.kind == "where":
            # the belief to compare with is the one once this answer is merged (now, when it
            # tells the KB nothing new)
            self._heard_pending = told
            if not told:
                self._heard_rooms = rooms_now
        repeat = q.kind == "where" and not a.unknown and not told and not fixed_kb
        event = {
            "step": kb.step, "event": "question", "kind": q.kind, "room": q.room,
            "unknown": a.unknown, "answer_room": a.room, "accessible": a.accessible,
            "correct": a.correct, "repeat": repeat,
        }  # fmt: skip
        if target is not None:
            event["target"] = target
        return told, event

    def merged(self, rooms_now: FloatArray) -> None:
        """A prior was merged: if it held the last "where" answer, the room belief now is the
        one that answer left."""
        if self._heard_pending:
            self._heard_rooms, self._heard_pending = rooms_now, False
