"""What an experiment adds to a mission: hooks the mission calls after each look
(:class:`bt.mission.MissionHook`). :func:`bt.runner.mission_hooks` builds them from the
mission's config."""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from bt.mission import Mission


@dataclass(frozen=True)
class KnowledgeAdditions:
    """The merging experiment's periodic additions (paper §4, knowledge learned elsewhere): a
    mission hook (:class:`bt.mission.MissionHook`) that, after every ``every``-th look, tells
    the KB the true rooms of ``count`` objects it does not know yet (source ``external``),
    drawn uniformly with the world's stream."""

    every: int
    count: int = 2

    def after_look(self, mission: Mission) -> None:
        if self.every <= 0 or mission.steps % self.every != 0:
            return
        kb = mission.kb
        targets = {t.name for t in mission.world.targets}  # never told where a target is
        unknown = [
            o
            for o in mission.world.objects
            if kb.believed_location(o.name) is None and o.name not in targets
        ]
        if not unknown or self.count <= 0:
            return
        picks = mission.streams.world.choice(
            len(unknown), size=min(self.count, len(unknown)), replace=False
        )
        for i in sorted(int(i) for i in picks):
            o = unknown[i]
            if kb.tell_location(o.name, o.room, "external", 1.0):
                mission.kb_dirty = True
        mission.events.append({"step": kb.step, "event": "knowledge-added", "count": len(picks)})
