"""Told facts, their conflicts, and how a conflict is resolved (DESIGN 5, Revision).

:func:`resolve` is the KB's policy as a pure function over a check callable: it retracts told
facts until the rest has an answer set, one :class:`Conflict` each. A check answers "has the
program an answer set with exactly these told atoms assumed true (the other told atoms
false)?" with None, or with the atoms of an unsatisfiable core; :mod:`reasoning.kb` supplies
one that solves with clingo, tests supply small tables.
"""

from __future__ import annotations

from collections.abc import Callable, Collection, Hashable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import clingo

from asppomdp.errors import KBError

#: ``check(atoms)``: None when the told ``atoms`` (the others false) have an answer set, else the
#: told atoms of an unsatisfiable core (possibly not minimal, possibly empty).
Check = Callable[[Sequence[Hashable]], Collection[Hashable] | None]


@dataclass(frozen=True)
class ToldFact:
    """One told fact and its provenance. ``seq`` orders facts by when they were told."""

    atom: clingo.Symbol
    source: str
    confidence: float
    seq: int
    added_at: str

    @property
    def text(self) -> str:
        return str(self.atom)

    @property
    def step(self) -> int:
        return self.atom.arguments[1].number

    def to_json(self) -> dict[str, Any]:
        return {
            "atom": self.text,
            "step": self.step,
            "source": self.source,
            "confidence": self.confidence,
            "added_at": self.added_at,
        }


@dataclass(frozen=True)
class Conflict:
    """Told facts with no answer set together: ``retracted`` lost to ``kept``, for ``reason``."""

    step: int
    kept: tuple[ToldFact, ...]
    retracted: ToldFact
    reason: str

    def to_json(self) -> dict[str, Any]:
        return {
            "step": self.step,
            "kept": [f.to_json() for f in self.kept],
            "retracted": self.retracted.to_json(),
            "reason": self.reason,
        }


def _describe(f: ToldFact) -> str:
    return f"{f.text} ({f.source}, confidence {f.confidence:g})"


def _conflict_reason(kept: Sequence[ToldFact], loser: ToldFact) -> str:
    if not kept:
        return f"{_describe(loser)} has no answer set with the rules; retracted it"
    if all(k.confidence > loser.confidence for k in kept):
        why = "lower confidence"
    elif all(k.confidence == loser.confidence for k in kept):
        why = "equal confidence, older"
    else:
        why = "lowest confidence, then oldest"
    others = ", ".join(_describe(k) for k in kept)
    return f"{_describe(loser)} contradicts {others}; retracted it ({why})"


class NoAnswerSetError(KBError):
    """The program has no answer set even with no told fact in the way (the rules themselves)."""


def strongest(reports: Sequence[ToldFact]) -> ToldFact:
    """The report that speaks for an atom in a conflict: most confident, then newest."""
    return max(reports, key=lambda f: (f.confidence, f.seq))


def resolve(
    told: Mapping[Any, Sequence[ToldFact]], check: Check, core: Check | None = None
) -> list[Conflict]:
    """Retract told atoms until the rest has an answer set: one :class:`Conflict` each.

    ``told`` maps each told atom to its reports in force (oldest first). ``check`` is asked
    first with every told atom, then again after each retraction; ``core`` (default ``check``)
    shrinks each core to a minimal one by deletion. The loser is the minimal core's fact of
    lowest confidence, then the oldest; what it contradicted is kept. Raises
    :class:`NoAnswerSetError` when a core holds no told atom."""
    shrink = core or check
    active = dict(told)
    conflicts: list[Conflict] = []
    while True:
        found = check(list(active))
        if found is None:
            return conflicts
        in_core = [atom for atom in active if atom in found]
        if not in_core:
            raise NoAnswerSetError("the KB has no answer set even without told facts")
        minimal = list(in_core)
        for atom in in_core:  # deletion-based minimisation of the core
            rest = [other for other in minimal if other != atom]
            if rest and shrink(rest) is not None:
                minimal = rest
        speakers = sorted((strongest(active[a]) for a in minimal), key=lambda f: f.seq)
        loser = min(speakers, key=lambda f: (f.confidence, f.seq))
        kept = tuple(f for f in speakers if f is not loser)
        step = max(f.step for f in speakers)
        conflicts.append(Conflict(step, kept, loser, _conflict_reason(kept, loser)))
        del active[loser.atom]
