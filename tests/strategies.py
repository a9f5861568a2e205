"""Hypothesis strategies shared by the suite."""

from __future__ import annotations

from hypothesis import strategies as st

from reasoning.hierarchy import ClassHierarchy

OFFICE_CLASSES = {
    "electronics": ["computing", "imaging", "telecom"],
    "computing": ["laptop", "desktop", "monitor", "keyboard"],
    "imaging": ["printer", "scanner", "projector", "camera"],
    "telecom": ["phone", "router"],
}
OFFICE_HIERARCHY = ClassHierarchy.from_mapping(OFFICE_CLASSES)
OFFICE_ROOMS = ("lab", "office", "kitchen", "conference")


@st.composite
def known_objects(draw, max_objects: int = 40):
    """A mapping object -> (primary class, room) over the office hierarchy and rooms."""
    n = draw(st.integers(0, max_objects))
    out = {}
    for i in range(n):
        cls = draw(st.sampled_from(OFFICE_HIERARCHY.primary))
        room = draw(st.sampled_from(OFFICE_ROOMS))
        out[f"{cls}_{i}"] = (cls, room)
    return out
