"""The object-class hierarchy (paper section 3.1, Fig. 2): a tree of classes.

``children`` maps a class to its subclasses; a class with no children is a *primary* class
(the paper's leaves' parents: object instances hang below primary classes). The hierarchy is
validated on construction: no class is its own ancestor, no class has two parents, and every
class named appears once as a child at most.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from functools import cached_property


class HierarchyError(ValueError):
    """A class hierarchy that is not a tree; ``key`` names the offending class."""

    def __init__(self, key: str, message: str) -> None:
        self.key = key
        super().__init__(message)


@dataclass(frozen=True)
class ClassHierarchy:
    """A validated class tree (possibly a forest). Build with :meth:`from_mapping`."""

    children: Mapping[str, tuple[str, ...]] = field(hash=False)

    @classmethod
    def from_mapping(cls, mapping: Mapping[str, Sequence[str]]) -> ClassHierarchy:
        parent: dict[str, str] = {}
        for p, subs in mapping.items():
            seen: set[str] = set()
            for s in subs:
                if s in seen:
                    raise HierarchyError(p, f"subclass {s!r} listed twice under {p!r}")
                seen.add(s)
                if s == p:
                    raise HierarchyError(p, f"class {p!r} is its own subclass")
                if s in parent:
                    raise HierarchyError(s, f"class {s!r} has two parents: {parent[s]!r} and {p!r}")
                parent[s] = p
        for start in parent:
            node, steps = start, 0
            while node in parent:
                node = parent[node]
                steps += 1
                if node == start or steps > len(parent):
                    raise HierarchyError(start, f"class {start!r} is part of a cycle")
        full: dict[str, tuple[str, ...]] = {p: tuple(s) for p, s in mapping.items()}
        for s in parent:
            full.setdefault(s, ())
        return cls(full)

    @cached_property
    def parent(self) -> dict[str, str]:
        return {s: p for p, subs in self.children.items() for s in subs}

    @property
    def classes(self) -> tuple[str, ...]:
        return tuple(self.children)

    @cached_property
    def primary(self) -> tuple[str, ...]:
        """Primary classes (leaves of the class tree), in declaration order."""
        return tuple(c for c, subs in self.children.items() if not subs)

    def ancestors(self, cls_name: str) -> list[str]:
        """``cls_name`` followed by its ancestors up to the root."""
        out = [cls_name]
        while out[-1] in self.parent:
            out.append(self.parent[out[-1]])
        return out

    def subclass_pairs(self) -> list[tuple[str, str]]:
        """``(child, parent)`` pairs, i.e. the ASP facts ``subclass(child, parent)``."""
        return [(s, p) for p, subs in self.children.items() for s in subs]

    def path_to_lca(self, n: str, target: str) -> list[str] | None:
        """Classes from ``n`` up to (excluding) the lowest common ancestor with ``target``.

        Returns ``[]`` when ``n == target``; ``None`` when they share no ancestor.
        The path's length is ``H_n - 1`` in DESIGN 5's reading of Postulate 2.
        """
        anc_t = set(self.ancestors(target))
        path: list[str] = []
        for node in self.ancestors(n):
            if node in anc_t:
                return path
            path.append(node)
        return None
